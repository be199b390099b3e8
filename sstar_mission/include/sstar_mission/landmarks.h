// The panorama mission of the thesis's section 3.1.5 (missions/
// panorama_3_1_5_fixed.sstar): landmarks A and B, the panorama, the rover's
// pose in the map, and the behaviours that take snapshots, find, track and
// approach landmarks and localise the rover from them. ROS-free; the
// executive adds the representations and registers the behaviours
// (docs/executive.md, "Landmarks and the panorama").
//
// Units are SI, axes REP 103 (x forward, y left; angles counter-clockwise),
// frames REP 105: `map` is the world the landmarks' positions are given in,
// `odom` is the frame of the Pose representation (odometry). A bare number
// in a mission is in the parameter's unit below (metres, m/s).
//
// Representations (addLandmarkRepresentations):
//   A, B, ...          type Landmark: one per LandmarkSpec, named as the
//                      landmark. Its map position and looks (the spec), and
//                      the last measurement of it: `found`, `bearing` (rad,
//                      from the rover's heading, REP 103) and `range` (m,
//                      horizontal), both from the rover's origin
//                      (base_footprint), and the odometry pose they were
//                      taken from, so that measurements taken at different
//                      places can be combined (Localize).
//   LandmarkSightings  what the last stereo frame showed of every landmark
//                      (written by LookForLandmarks), the landmarks it looks
//                      for (the specs) and the camera's mount on the rover,
//                      and per landmark how many behaviours want it seen
//                      (LookForLandmarks' gate).
//   Panorama           the snapshots taken so far (the left images, shared,
//                      with the odometry heading plus the mast's measured
//                      yaw they were taken at) and the panorama assembled
//                      from them with sstar::vision::buildPanorama; its
//                      pixels are held by shared_ptr: mirrors carry the
//                      metadata only, as for StereoFrame.
//   Localization       the rover's pose in the map from the landmarks, and
//                      the correction from odometry to the map.
//
// Vision runs once per stereo frame, in one supporting behaviour: the
// thesis's find landmark / track / goto read "the stereo images" each; here
// LookForLandmarks (reactive, triggered by StereoCameraImage, added by the
// network's completion, 5.3) runs sstar_vision's StereoPipeline over every
// landmark of the list and writes LandmarkSightings, which the others read.
// It does no work on a frame unless some FindLandmark, TrackLandmark or
// GotoLandmark runs (each counts itself in LandmarkSightings while it runs),
// so a mission without landmarks pays nothing.
//
// How a sighting becomes a bearing and range from the rover: sstar_vision
// gives the landmark's bearing in the image (b, from the box's angular
// middle) and its range along the line of sight from the left camera (r,
// stereo when valid, else from the apparent height or width), assuming a
// level camera. The horizontal range is r cos(elevation); with the mast's
// measured yaw psi and the camera's mount (CameraMount: the mast's yaw axis
// at (mast_x, mast_y) in base_footprint, the left camera's optical centre
// camera_forward ahead of and camera_left to the left of that axis; the S*
// rover's URDF gives 0.05, 0, 0.08 and 0.06 m) the point on the landmark's
// axis is, in base_footprint,
//   p = axis + R(psi) (camera_forward, camera_left) + r_h (cos(psi + b), sin(psi + b)),
// and bearing = atan2(p.y, p.x), range = |p|. Its odometry position is the
// pose at the frame composed with p.
//
// Behaviours (registerLandmarkBehaviours; manifest name, mission name):
//
//   TakeSnapshot ("take snapshot()"), no parameters. Waits for a stereo
//     frame captured after the behaviour started and after the mast was last
//     seen moving, with the mast still; stores its left image with the
//     mast's measured yaw and the odometry heading (snapshot yaw = heading +
//     mast yaw, so yaws are in the odometry frame) and rebuilds the panorama
//     from every snapshot (buildPanorama, nearest blending, the camera's
//     fx as focal). A snapshot within 2 degrees of an earlier one's yaw
//     replaces it; one taken more than 0.25 m from the first snapshot's
//     place, or with another image size, starts a new panorama (`sequence`
//     counts them); at most 64 snapshots (the oldest go). Fails after 5 s
//     without such a frame, or when the panorama cannot be built.
//     Terminating, estimate 1 s.
//
//   FindLandmark ("find landmark (A)"): landmark (a Landmark
//     representation, no default). Turns the mast to look for it: where
//     the last measurement puts it (if any), where the mast looks now, then
//     0, 45, 90, -45, -90 degrees (mast yaw from the heading), two still
//     frames at each; once seen and ranged (not cut by the image's side) it
//     centres it (at most 3 times; within 2.5 degrees; the mast turns up to
//     160 degrees, short of the pan joint's stop at 170), records the
//     bearing, range and odometry pose in the landmark (found = true) and
//     succeeds. Only frames taken after its last mast command, processed
//     with a mast state from after it and with the mast still, count.
//     Fails with a runtime-error record saying why: not seen turning the
//     mast 90 degrees either side, seen but not ranged for 5 frames (with
//     the vision's reason), no such frame for 10 s, or not a landmark the
//     camera looks for. Terminating, period 0.2 s, estimate 10 s.
//
//   Localize ("localize()"): first, second (Landmark representations,
//     defaults A and B). Computes the rover's pose in the map from the two
//     landmarks' measurements; fails (runtime-error record naming them) when
//     either is not found, both are the same, or their measured positions
//     are further apart or closer together than their map positions by more
//     than max(0.5 m, 15 % of the map distance) (a wrong identification).
//     Terminating, estimate 0.1 s. The method, with T the unknown rigid
//     transform map <- odom (rotation phi, translation t):
//       1. each measurement (range r_i and bearing b_i from the odometry pose
//          q_i) puts landmark i at o_i = q_i (+) (r_i, b_i) in the odometry
//          frame; the least-squares rigid alignment of the o_i onto the map
//          positions m_i (2-D Procrustes: phi = atan2(sum o'_i x m'_i,
//          sum o'_i . m'_i) over the centred points, t = mean(m) - R(phi)
//          mean(o)) is the first estimate. With two landmarks the heading
//          comes from the line between them and the position from the two
//          points, the disagreement in their distance shared equally;
//       2. Gauss-Newton refines T by weighted least squares on the
//          measurements themselves: for each landmark the range residual
//          (weight 1/sigma_r^2, sigma_r = the range's expected error: a
//          quarter pixel of disparity, r^2 / (4 f B), plus 5 cm for stereo;
//          two pixels of the apparent height or width plus 5 cm otherwise)
//          and the bearing residual (sigma_b = 1.5 px / fx + 2 mrad for the
//          mast's yaw). Bearings are far more precise than stereo ranges, so
//          this leans on them; 10 iterations at most. (A measurement
//          without sigmas, made by hand, gets 0.05 m + 0.004 r^2 and 5 mrad.)
//     localizeFromLandmarks() does this for any number of landmarks (two
//     or more); the behaviour takes two.
//     The pose is T composed with the current odometry pose; `correction`
//     is T itself (REP 105's map -> odom transform: map = R(correction_theta)
//     odom + (correction_x, correction_y)), `residual` the RMS distance
//     between the map positions and the measurements' points.
//
//   GotoLandmark ("goto landmark (A)"): landmark; distance (m, default 1.5,
//     from the left camera to the landmark's axis, horizontally); speed
//     (m/s, default 0.3). Drives towards the landmark's position in the
//     odometry frame, from its last measurement and updated by every fresh
//     sighting (so it steers by its bearing and range while it is in view,
//     and by odometry while not): turn rate 1.2 x bearing error (at most 0.6
//     rad/s), forward only within 35 degrees of it, at speed x cos(error),
//     slowed over the last 0.5 m (to 15 % at least). Ends (succeeds) within
//     `distance`; stands still while it knows nothing of the landmark and
//     fails after 10 s of that. Contributes to the fusing Locomotor (zero
//     in its last cycle: the runtime takes a contribution back only after
//     the end is published, and a `while ... ensure (speed == 0)` starting
//     on that end would see the last drive); inhibits Wander; Collide and
//     AvoidObstacles inhibit it. Records its sightings in the landmark.
//     Terminating, period 0.1 s, estimate 60 s.
//
//   TrackLandmark ("track landmark (A)"): landmark. Keeps the landmark
//     centred with the mast while the rover moves: it points the camera
//     (mount included) at the landmark's estimated position from the current
//     odometry pose, led by 0.25 s of the rover's measured turn rate (the
//     mast takes that long to get going), whenever that is more than 1.5
//     degrees from the last command, the estimate updated by every fresh
//     sighting (without an estimate yet: where the image shows it). Lost
//     for more than 1 s, it swings the mast 15, 30, 45 degrees either side
//     of where it should be. Mast yaws within +-160 degrees. Records its
//     sightings in the landmark. Continuous (`goto landmark (A) within
//     track landmark (A)` stops it when GotoLandmark ends), period 0.2 s.
//
//   LookForLandmarks: supporting, reactive, triggered by StereoCameraImage,
//     continuous. See above; a frame it cannot take (encoding, size) is
//     reported once per kind of problem as a runtime-error record.
//
// Every sighting a behaviour records is one taken with the mast still (at
// the frame's processing), seen, ranged and not cut by the image's side.
// The landmark argument binds an input slot (mission parameters bind
// inputs); FindLandmark, TrackLandmark and GotoLandmark record their
// measurements in it through that slot, so graph exports show it as read.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sstar_core/network.h"
#include "sstar_core/registry.h"
#include "sstar_mission/catalog.h"
#include "sstar_mission/robot.h"

namespace sstar::robot {

/// A paint in linear RGB, each component in [0, 1] (a world file's `colour`).
struct Paint {
  double r = 1, g = 1, b = 1;
};

/// A landmark: an upright pillar painted in a two-colour pattern, at a known
/// place of the map. The vision descriptor is made from it: the key colour
/// is the more saturated of the two paints (ColourRange::around with the
/// lighting bounds below), the shape an upright cylinder of 2 radius x
/// height.
struct LandmarkSpec {
  std::string name;     ///< "A": also its representation's name
  double x = 0, y = 0;  ///< m, its axis in the map frame
  double radius = 0.3;  ///< m
  double height = 1.5;  ///< m
  Paint colour;         ///< the body's paint (world file `colour`)
  Paint pattern;        ///< the pattern's paint (world file `texture_colour`)
  /// The lighting factor a vertical surface of the landmark can have: the
  /// darkest (shadowed side) to the brightest (facing the light). For a
  /// world with ambient a and lights of intensity I_k and direction d_k:
  /// a / 2 to a + sum I_k |horizontal part of d_k|.
  double min_light = 0.15;
  double max_light = 0.66;
};

/// Where the left camera sits on the rover (level camera): the mast's yaw
/// axis in base_footprint, and the left camera's optical centre relative to
/// that axis in the mast head's frame (at yaw 0: forward and to the left).
/// Defaults: the S* rover's URDF (mast_base_joint 0.05 m ahead of
/// base_link; pitch, roll, bar and camera joints 0.045 + 0.03 + 0.025 +
/// 0.025 = 0.08 m ahead, 0.06 m to the left).
struct CameraMount {
  double mast_x = 0.05, mast_y = 0.0;                ///< m
  double camera_forward = 0.08, camera_left = 0.06;  ///< m

  /// The left camera's optical centre in base_footprint at mast yaw `yaw`.
  void cameraAt(double yaw, double& x, double& y) const;
};

/// One landmark as the last processed frame showed it.
struct LandmarkSighting {
  std::string name;
  int wanted = 0;  ///< behaviours working with it now (LookForLandmarks' gate)
  bool seen = false;
  bool cut = false;           ///< its box touches the image's left or right edge
  double camera_bearing = 0;  ///< rad, in the image (0 = centred, positive = left)
  /// rad, from the rover's heading, seen from the rover's origin (base_footprint).
  double bearing = 0;
  bool ranged = false;
  double range = std::numeric_limits<double>::quiet_NaN();  ///< m, horizontal, from the origin
  /// m, sstar_vision's: from the left camera along the line of sight.
  double camera_range = std::numeric_limits<double>::quiet_NaN();
  double range_sigma = std::numeric_limits<double>::quiet_NaN();    ///< m, expected error
  double bearing_sigma = std::numeric_limits<double>::quiet_NaN();  ///< rad, expected error
  std::string range_source;  ///< "stereo", "apparent size" or "" (not ranged)
  std::string reason;        ///< why it is not ranged ("" when ranged or not seen)
  /// Its axis in the odometry frame (valid when ranged).
  double x = std::numeric_limits<double>::quiet_NaN();
  double y = std::numeric_limits<double>::quiet_NaN();
};

/// What LookForLandmarks saw in the last frame it processed, what it looks
/// for, and who wants it to look.
struct LandmarkSightings {
  std::vector<LandmarkSpec> specs;  ///< the landmarks looked for (fixed at creation)
  CameraMount mount;                ///< the camera on the rover (fixed at creation)
  int64_t frame = 0;                ///< the StereoFrame::frame processed last (0 = none yet)
  double stamp = 0;                 ///< s, its capture time
  double mast_yaw = 0;              ///< rad, the mast's measured yaw when it was processed
  bool mast_busy = false;           ///< the mast was moving then: bearings are not to be trusted
  double mast_stamp = 0;            ///< s, when that mast state was written
  Pose2D pose;                      ///< odometry when it was processed
  /// One per spec, in the specs' order.
  std::vector<LandmarkSighting> landmarks;
  const LandmarkSighting* find(const std::string& name) const;
  LandmarkSighting* find(const std::string& name);
  /// Whether any landmark is wanted.
  bool anyWanted() const;
};

/// A landmark representation's value (A, B): the spec and its last
/// measurement.
struct Landmark {
  LandmarkSpec spec;
  bool found = false;  ///< measured (bearing and range) at least once
  /// rad, from the rover's heading at the measurement, from its origin.
  double bearing = std::numeric_limits<double>::quiet_NaN();
  double range = std::numeric_limits<double>::quiet_NaN();  ///< m, horizontal, from its origin
  double range_sigma = std::numeric_limits<double>::quiet_NaN();    ///< m
  double bearing_sigma = std::numeric_limits<double>::quiet_NaN();  ///< rad
  Pose2D pose;  ///< odometry when it was measured
  /// Its axis in the odometry frame as measured (pose composed with bearing and range).
  double odom_x = std::numeric_limits<double>::quiet_NaN();
  double odom_y = std::numeric_limits<double>::quiet_NaN();
  double stamp = 0;           ///< s, the frame's capture time
  int64_t frame = 0;          ///< the StereoFrame::frame
  uint64_t measurements = 0;  ///< recorded so far (FindLandmark, TrackLandmark, GotoLandmark)
};

/// One snapshot of the panorama.
struct PanoramaSnapshot {
  std::shared_ptr<const Image> image;  ///< the left image (shared with the StereoFrame)
  double mast_yaw = 0;                 ///< rad, the mast's measured yaw
  double heading = 0;                  ///< rad, the odometry heading
  double yaw = 0;       ///< rad, heading + mast_yaw: the optical axis in the odometry frame
  double x = 0, y = 0;  ///< m, odometry position
  double stamp = 0;     ///< s, capture time
  int64_t frame = 0;
};

/// The panorama (representation "Panorama"): the snapshots so far and the
/// cylindrical panorama assembled from them. Column u's centre looks along
/// yaw_left - (u + 0.5) / focal, in the odometry frame (sstar_vision's
/// Panorama). Mirrored by its metadata, never its pixels.
struct Panorama {
  std::vector<PanoramaSnapshot> snapshots;
  std::shared_ptr<const Image> image;  ///< RGB8; null before the first snapshot
  uint32_t width = 0, height = 0;
  double yaw_left = 0, yaw_right = 0;  ///< rad, the span, odometry frame
  double focal = 0;                    ///< px per radian
  double cy = 0;                       ///< px, the horizon's row
  double x = 0, y = 0;                 ///< m, where (odometry) the first snapshot was taken
  int64_t sequence = 0;                ///< panoramas started so far
  double stamp = 0;                    ///< s, the newest snapshot's capture time

  double yawOfColumn(double u) const { return yaw_left - (u + 0.5) / focal; }
  /// The column whose centre looks along `yaw` (taken within pi of the middle).
  double columnOfYaw(double yaw) const;
};

/// The rover in the map, from the landmarks (representation "Localization").
struct Localization {
  bool valid = false;
  double x = 0, y = 0, theta = 0;  ///< m, rad: the rover in the map frame
  /// The odometry pose it corresponds to.
  double odom_x = 0, odom_y = 0, odom_theta = 0;
  /// map <- odom (REP 105's map -> odom transform): a point p of the
  /// odometry frame is R(correction_theta) p + (correction_x, correction_y)
  /// in the map.
  double correction_x = 0, correction_y = 0, correction_theta = 0;
  double residual = 0;    ///< m, RMS distance between map positions and measured points
  int64_t landmarks = 0;  ///< used
  std::string used;       ///< their names, comma-separated
  double stamp = 0;       ///< s, when it was computed
};

inline constexpr const char* kLandmarkSightings = "LandmarkSightings";
inline constexpr const char* kPanorama = "Panorama";
inline constexpr const char* kLocalization = "Localization";

struct LandmarkRepresentations {
  std::vector<std::shared_ptr<TypedRepresentation<Landmark>>> landmarks;  ///< in the specs' order
  std::shared_ptr<TypedRepresentation<LandmarkSightings>> sightings;
  std::shared_ptr<TypedRepresentation<Panorama>> panorama;
  std::shared_ptr<TypedRepresentation<Localization>> localization;
  /// The landmark of that name, or null.
  std::shared_ptr<TypedRepresentation<Landmark>> find(const std::string& name) const;
};

/// The landmarks of the simulator's target_field world: A, the yellow
/// pillar with a black checker at (1, 6), and B, the white pillar with
/// magenta stripes at (1, -6), both 0.3 m in radius and 1.5 m tall, lit by
/// that world's ambient 0.3 and its light of intensity 0.8 (min_light 0.15,
/// max_light 0.658). What `sstar_missionc --robot` should check missions
/// against.
std::vector<LandmarkSpec> targetFieldLandmarks();

/// Checks landmarks: names non-empty, unique, letters, digits and '_' not
/// starting with a digit; positions finite within 10 km; radius in (0, 10]
/// and height in (0, 100] m; paints in [0, 1], at least one of them
/// coloured (saturation >= 0.2: white, grey and black are shared with
/// walls, rocks, sky and shadows); 0 < min_light <= max_light <= 4. Throws
/// std::invalid_argument saying which landmark and what.
void validateLandmarks(const std::vector<LandmarkSpec>& landmarks);

/// Adds a Landmark representation per spec (named as the landmark),
/// LandmarkSightings (holding the specs and `mount`), Panorama and
/// Localization to `net`. Throws std::invalid_argument for invalid specs,
/// ConfigError if a name is taken.
LandmarkRepresentations addLandmarkRepresentations(Network& net,
                                                   const std::vector<LandmarkSpec>& landmarks,
                                                   const CameraMount& mount = {});

/// The same representations for the compiler's catalog (role internal, with
/// their fields), so that missions can name the landmarks as arguments.
void addLandmarksToCatalog(mission::Catalog& catalog, const std::vector<LandmarkSpec>& landmarks);

/// Localize's computation (above) on its own: the rover's pose in the map
/// for the odometry pose `odom`, from landmarks that are found (each with
/// its map position in `spec` and its measurement). Needs at least two, at
/// distinct map positions (0.5 m apart at least), whose measured positions
/// agree with the map (see Localize). Returns false, with `why` saying
/// what is wrong, when it cannot; `out` is then untouched.
bool localizeFromLandmarks(const std::vector<Landmark>& landmarks, const Pose2D& odom,
                           Localization& out, std::string& why);

/// Registers TakeSnapshot, FindLandmark, Localize, GotoLandmark,
/// TrackLandmark and LookForLandmarks (idempotent). A network that has
/// LookForLandmarks as a supporting behaviour needs the representations of
/// addLandmarkRepresentations.
void registerLandmarkBehaviours(BehaviourRegistry& registry);

}  // namespace sstar::robot

namespace sstar {
template <>
struct RepresentationTraits<robot::Landmark> {
  static const char* typeName() { return "Landmark"; }
  static FieldTable<robot::Landmark> fields();
};
template <>
struct RepresentationTraits<robot::LandmarkSightings> {
  static const char* typeName() { return "LandmarkSightings"; }
  static FieldTable<robot::LandmarkSightings> fields();
};
template <>
struct RepresentationTraits<robot::Panorama> {
  static const char* typeName() { return "Panorama"; }
  static FieldTable<robot::Panorama> fields();
};
template <>
struct RepresentationTraits<robot::Localization> {
  static const char* typeName() { return "Localization"; }
  static FieldTable<robot::Localization> fields();
};
}  // namespace sstar
