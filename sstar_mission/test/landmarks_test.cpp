// The panorama mission of thesis 3.1.5 (landmarks.h): its behaviours on a
// rover in the simulator's target field (landmark_rig.h: the S* URDF, its
// stereo pair rendered by sstar_sim, the network on a manual clock), the
// localisation on exact synthetic measurements, and the mission file
// compiled against the robot's and the landmarks' catalog.
//
// Tolerances, and why (the expected values are the simulator's geometry):
// - bearing from the rover: 1.5 px of the image (docs/vision.md's bearing
//   tolerance, 2.7 mrad) plus 1 mrad for the camera mount's model;
// - range from the rover: the vision library's stereo tolerance, a quarter
//   pixel of disparity plus 5 cm: 0.25 R^2 / (f B) + 0.05 (0.37 m at 9.2 m);
// - localised pose: 0.1 m and 0.5 degree. The stereo ranges are 0.2 m long
//   at 9 m, but Localize weighs the bearings (good to a milliradian) by
//   their precision, and the pose comes out within 2 cm and 0.07 degree of
//   the truth standing still (0.2 degree after the 9 m drive to A, with
//   odometry's drift between B's measurement at the start and A's there);
// - panorama columns: 1.5 px, against the yaw at which the snapshot that
//   supplied the column sees the landmark (docs/vision.md, "Panorama");
// - GotoLandmark: ends within its distance of the landmark (from the
//   camera; 5 cm for the estimate's error), and not more than 0.1 m short
//   of it (the last stretch is driven at 4.5 cm/s, 4.5 mm a control period;
//   the stereo range's error at 1.5 m is about 1 cm). Observed: 1.49 m.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "landmark_rig.h"
#include "sstar_vision/colour.h"
#include "sstar_vision/landmark.h"
#include "sstar_vision/panorama.h"

namespace sstar::robot {
namespace {

using test::SimRig;

constexpr double kDeg = M_PI / 180.0;

double bearingTolerance(const SimRig& rig) { return 1.5 / rig.camera().fx + 0.001; }
double rangeTolerance(const SimRig& rig, double range) {
  return 0.25 * range * range / (rig.camera().fx * rig.baseline()) + 0.05;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const LandmarkSpec& specOf(const std::string& name) {
  static const std::vector<LandmarkSpec> specs = targetFieldLandmarks();
  for (const auto& s : specs) {
    if (s.name == name) return s;
  }
  throw std::runtime_error("no landmark " + name);
}

// --- specs, manifests, catalog ------------------------------------------------------

// The target field's landmarks as targetFieldLandmarks() gives them are the
// world file's: positions, sizes, paints, and the lighting of its lights.
TEST(Landmarks, TheTargetFieldSpecsAreTheWorldFiles) {
  const sim::World world = test::targetField();
  double light = world.ambient;
  for (const auto& l : world.lights)
    light += l.intensity * std::hypot(l.direction.x, l.direction.y);
  for (const LandmarkSpec& s : targetFieldLandmarks()) {
    SCOPED_TRACE(s.name);
    const sim::Object* o = world.find(s.name);
    ASSERT_NE(o, nullptr);
    EXPECT_DOUBLE_EQ(s.x, o->x);
    EXPECT_DOUBLE_EQ(s.y, o->y);
    EXPECT_DOUBLE_EQ(s.radius, o->radius);
    EXPECT_DOUBLE_EQ(s.height, o->size.z);
    EXPECT_NEAR(s.colour.r, o->colour.r, 1e-9);
    EXPECT_NEAR(s.colour.g, o->colour.g, 1e-9);
    EXPECT_NEAR(s.colour.b, o->colour.b, 1e-9);
    EXPECT_NEAR(s.pattern.r, o->texture.colour2.r, 1e-9);
    EXPECT_NEAR(s.pattern.g, o->texture.colour2.g, 1e-9);
    EXPECT_NEAR(s.pattern.b, o->texture.colour2.b, 1e-9);
    EXPECT_NEAR(s.min_light, world.ambient / 2, 1e-9);
    EXPECT_NEAR(s.max_light, light, 1e-9);
  }
  EXPECT_NO_THROW(validateLandmarks(targetFieldLandmarks()));
}

TEST(Landmarks, BadSpecsAreRefusedSayingWhich) {
  auto message = [](std::vector<LandmarkSpec> specs) {
    try {
      validateLandmarks(specs);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const LandmarkSpec a = specOf("A");
  LandmarkSpec twice = a;
  EXPECT_NE(message({a, twice}).find("landmark 2 ('A'): the name is taken"), std::string::npos);
  LandmarkSpec digit = a;
  digit.name = "9A";
  EXPECT_NE(message({digit}).find("'9A'"), std::string::npos);
  LandmarkSpec grey = a;
  grey.colour = {1, 1, 1};
  grey.pattern = {0, 0, 0};
  EXPECT_NE(message({grey}).find("saturation"), std::string::npos);
  LandmarkSpec paint = a;
  paint.colour.g = 1.5;
  EXPECT_NE(message({paint}).find("[0, 1]"), std::string::npos);
  LandmarkSpec far = a;
  far.x = NAN;
  EXPECT_NE(message({far}).find("finite"), std::string::npos);
  LandmarkSpec thin = a;
  thin.radius = 0;
  EXPECT_NE(message({thin}).find("radius"), std::string::npos);
  LandmarkSpec dark = a;
  dark.min_light = 0.8;
  dark.max_light = 0.5;
  EXPECT_NE(message({dark}).find("lighting"), std::string::npos);
  Network net;
  EXPECT_THROW(addLandmarkRepresentations(net, {a, twice}), std::invalid_argument);
}

TEST(Landmarks, ManifestsHaveUnitsDefaultsAndTheThesisNames) {
  BehaviourRegistry registry;
  registerRobotBehaviours(registry);
  registerLandmarkBehaviours(registry);
  registerLandmarkBehaviours(registry);  // idempotent
  mission::Catalog catalog = mission::Catalog::fromRegistry(registry);
  // The multi-word names of 3.1.5 find them.
  EXPECT_EQ(catalog.findBehaviour("take snapshot")->name, "TakeSnapshot");
  EXPECT_EQ(catalog.findBehaviour("find landmark")->name, "FindLandmark");
  EXPECT_EQ(catalog.findBehaviour("localize")->name, "Localize");
  EXPECT_EQ(catalog.findBehaviour("goto landmark")->name, "GotoLandmark");
  EXPECT_EQ(catalog.findBehaviour("track landmark")->name, "TrackLandmark");
  const BehaviourManifest* go = catalog.findBehaviour("GotoLandmark");
  ASSERT_EQ(go->params.size(), 3u);
  EXPECT_EQ(go->params[0].kinds, kRepresentationArg);
  EXPECT_EQ(go->params[1].unit, "m");
  EXPECT_EQ(go->params[1].default_number, 1.5);
  EXPECT_EQ(go->params[2].unit, "m/s");
  EXPECT_EQ(go->params[2].default_number, 0.3);
  EXPECT_EQ(go->incompatible, std::vector<std::string>{"Wander"});
  EXPECT_TRUE(go->duration_estimate.has_value());
  // Collide names GotoLandmark among the behaviours it inhibits.
  const auto& collide = catalog.findBehaviour("Collide")->incompatible;
  EXPECT_NE(std::find(collide.begin(), collide.end(), "GotoLandmark"), collide.end());
  EXPECT_EQ(catalog.findBehaviour("TrackLandmark")->termination, Termination::Continuous);
  EXPECT_EQ(catalog.findBehaviour("FindLandmark")->params[0].kinds, kRepresentationArg);
  const BehaviourManifest* look = catalog.findBehaviour("LookForLandmarks");
  EXPECT_TRUE(look->reactive);
  EXPECT_EQ(look->inputs[0].default_rep, kStereoCameraImage);
  EXPECT_TRUE(look->inputs[0].trigger);
  for (const auto& m : catalog.behaviours()) EXPECT_TRUE(m.validate().empty()) << m.name;
}

// --- localisation on exact measurements -----------------------------------------------

/// The measurement of `spec` a perfect sensor makes from the map pose
/// (x, y, theta), while odometry says `odom`.
Landmark measured(const LandmarkSpec& spec, double x, double y, double theta, const Pose2D& odom) {
  Landmark l;
  l.spec = spec;
  l.found = true;
  l.range = std::hypot(spec.x - x, spec.y - y);
  l.bearing = std::remainder(std::atan2(spec.y - y, spec.x - x) - theta, 2 * M_PI);
  l.pose = odom;
  l.range_sigma = 0.1;
  l.bearing_sigma = 0.003;
  return l;
}

TEST(Landmarks, LocalizeFromExactMeasurementsRecoversThePose) {
  // odometry (1, 0.5, 0.2) is the map pose (-4, 2, 1.0): map <- odom is a
  // turn by 0.8 rad and the translation that makes them meet.
  const double phi = 0.8;
  Pose2D odom;
  odom.x = 1;
  odom.y = 0.5;
  odom.theta = 0.2;
  const double tx = -4 - (std::cos(phi) * 1 - std::sin(phi) * 0.5);
  const double ty = 2 - (std::sin(phi) * 1 + std::cos(phi) * 0.5);
  std::vector<Landmark> ls{measured(specOf("A"), -4, 2, 1.0, odom),
                           measured(specOf("B"), -4, 2, 1.0, odom)};
  Localization out;
  std::string why;
  ASSERT_TRUE(localizeFromLandmarks(ls, odom, out, why)) << why;
  EXPECT_TRUE(out.valid);
  EXPECT_NEAR(out.x, -4, 1e-6);
  EXPECT_NEAR(out.y, 2, 1e-6);
  EXPECT_NEAR(out.theta, 1.0, 1e-6);
  EXPECT_NEAR(out.correction_theta, phi, 1e-6);
  EXPECT_NEAR(out.correction_x, tx, 1e-6);
  EXPECT_NEAR(out.correction_y, ty, 1e-6);
  EXPECT_NEAR(out.residual, 0, 1e-6);
  EXPECT_EQ(out.used, "A,B");

  // B measured from elsewhere: the rover drove 2 m on (odometry and map
  // agree on the motion); then asked for the pose there.
  Pose2D later = odom;
  later.x += 2 * std::cos(odom.theta);
  later.y += 2 * std::sin(odom.theta);
  const double mx = -4 + 2 * std::cos(1.0), my = 2 + 2 * std::sin(1.0);
  ls[1] = measured(specOf("B"), mx, my, 1.0, later);
  ASSERT_TRUE(localizeFromLandmarks(ls, later, out, why)) << why;
  EXPECT_NEAR(out.x, mx, 1e-6);
  EXPECT_NEAR(out.y, my, 1e-6);
  EXPECT_NEAR(out.theta, 1.0, 1e-6);

  // A range 0.3 m long (three of its sigmas): the weighted fit keeps both
  // bearings (sigma 3 mrad) and takes the misfit in the ranges, sliding the
  // pose along the circle on which A and B are seen at those bearings.
  ls[0].range += 0.3;
  ASSERT_TRUE(localizeFromLandmarks(ls, later, out, why)) << why;
  EXPECT_GT(std::hypot(out.x - mx, out.y - my), 0.01);
  EXPECT_LT(std::hypot(out.x - mx, out.y - my), 0.3);
  EXPECT_GT(out.residual, 0.01);
  for (const Landmark& l : ls) {
    SCOPED_TRACE(l.spec.name);
    const double c = std::cos(out.correction_theta), s = std::sin(out.correction_theta);
    const double x = c * l.pose.x - s * l.pose.y + out.correction_x;
    const double y = s * l.pose.x + c * l.pose.y + out.correction_y;
    const double theta = l.pose.theta + out.correction_theta;
    EXPECT_NEAR(
        std::remainder(std::atan2(l.spec.y - y, l.spec.x - x) - theta - l.bearing, 2 * M_PI), 0,
        1e-3);
  }
}

TEST(Landmarks, LocalizeRefusesTooFewOrInconsistentLandmarks) {
  Pose2D odom;
  Localization out;
  out.x = 42;
  std::string why;
  std::vector<Landmark> one{measured(specOf("A"), 0, 0, 0, odom)};
  EXPECT_FALSE(localizeFromLandmarks(one, odom, out, why));
  EXPECT_NE(why.find("two landmarks"), std::string::npos) << why;
  // B taken for A: 2 m apart as measured where the map has 12 m.
  LandmarkSpec wrong = specOf("B");
  std::vector<Landmark> ls{measured(specOf("A"), 0, 0, 0, odom),
                           measured(specOf("B"), 0, 0, 0, odom)};
  ls[1].spec.x = specOf("A").x + 2;
  ls[1].spec.y = specOf("A").y;
  ls[1].range = std::hypot(ls[1].spec.x, ls[1].spec.y);
  ls[1].bearing = std::atan2(ls[1].spec.y, ls[1].spec.x);
  ls[1].spec = wrong;
  EXPECT_FALSE(localizeFromLandmarks(ls, odom, out, why));
  EXPECT_NE(why.find("apart as measured"), std::string::npos) << why;
  EXPECT_EQ(out.x, 42);  // untouched
}

// --- in the simulator ------------------------------------------------------------------

/// Raises the mast (0.35 m), then finds A and B; expects both found.
void findBoth(SimRig& rig) {
  ASSERT_EQ(rig.run("RaiseMast", {}, 10), BehaviourState::Succeeded);
  ASSERT_EQ(rig.run("FindLandmark", rig.on("A"), 20), BehaviourState::Succeeded);
  ASSERT_EQ(rig.run("FindLandmark", rig.on("B"), 20), BehaviourState::Succeeded);
}

void expectMeasurementsMatchTheWorld(const SimRig& rig) {
  for (const char* name : {"A", "B"}) {
    SCOPED_TRACE(name);
    const Landmark l = rig.landmarks.find(name)->get();
    ASSERT_TRUE(l.found);
    const double bearing = rig.bearingFromRover(l.spec.x, l.spec.y);
    const double range = rig.rangeFromRover(l.spec.x, l.spec.y);
    EXPECT_NEAR(l.bearing, bearing, bearingTolerance(rig));
    EXPECT_NEAR(l.range, range, rangeTolerance(rig, range));
    std::printf(
        "[ landmark ] %s bearing %.5f (true %.5f, %+.2f mrad) range %.3f (true %.3f, %+.3f m)\n",
        name, l.bearing, bearing, 1e3 * (l.bearing - bearing), l.range, range, l.range - range);
  }
}

void expectLocalizedAtTheTruth(const SimRig& rig) {
  const Localization loc = rig.landmarks.localization->get();
  ASSERT_TRUE(loc.valid);
  const sim::Pose2 truth = rig.truth();
  EXPECT_NEAR(loc.x, truth.x, 0.1);
  EXPECT_NEAR(loc.y, truth.y, 0.1);
  EXPECT_NEAR(std::remainder(loc.theta - truth.yaw, 2 * M_PI), 0, 0.5 * kDeg);
  // The correction maps the odometry pose it was computed for to it.
  const double c = std::cos(loc.correction_theta), s = std::sin(loc.correction_theta);
  EXPECT_NEAR(c * loc.odom_x - s * loc.odom_y + loc.correction_x, loc.x, 1e-9);
  EXPECT_NEAR(s * loc.odom_x + c * loc.odom_y + loc.correction_y, loc.y, 1e-9);
  EXPECT_NEAR(std::remainder(loc.odom_theta + loc.correction_theta - loc.theta, 2 * M_PI), 0, 1e-9);
  std::printf(
      "[ localize ] (%.3f, %.3f, %.4f) true (%.3f, %.3f, %.4f): %.3f m, %.3f deg; residual %.3f "
      "m\n",
      loc.x, loc.y, loc.theta, truth.x, truth.y, truth.yaw,
      std::hypot(loc.x - truth.x, loc.y - truth.y),
      std::remainder(loc.theta - truth.yaw, 2 * M_PI) / kDeg, loc.residual);
}

// WHERE_AM_I from the target field's start (-6, 0) looking east: A is 41
// degrees to the left and B 41 to the right, both 9.2 m away, outside the
// camera's 60-degree view until the mast turns.
TEST(Landmarks, FindAAndBFromTheStartThenLocalize) {
  SimRig rig({-6, 0, 0});
  findBoth(rig);
  expectMeasurementsMatchTheWorld(rig);
  EXPECT_GT(rig.landmarks.find("A")->get().bearing, 30 * kDeg);  // to the left: REP 103
  EXPECT_LT(rig.landmarks.find("B")->get().bearing, -30 * kDeg);
  // Found with the mast turned towards it: centred within 2.5 degrees.
  const LandmarkSightings s = rig.landmarks.sightings->get();
  EXPECT_LE(std::abs(s.find("B")->camera_bearing), 2.5 * kDeg);
  EXPECT_EQ(s.find("B")->range_source, "stereo");
  // Nobody wants landmarks any more.
  EXPECT_FALSE(s.anyWanted());
  ASSERT_EQ(rig.run("Localize", {}, 1), BehaviourState::Succeeded);
  expectLocalizedAtTheTruth(rig);
  // Odometry starts at 0: the correction is the start pose.
  const Localization loc = rig.landmarks.localization->get();
  EXPECT_NEAR(loc.correction_x, -6, 0.25);
  EXPECT_NEAR(loc.correction_y, 0, 0.25);
  EXPECT_NEAR(loc.correction_theta, 0, 1 * kDeg);
  EXPECT_EQ(loc.landmarks, 2);
}

// Another pose, turned: (-2.5, 2.5) heading 0.3 rad; A is 28 degrees to
// the left at 4.9 m, B 85 degrees to the right at 9.2 m.
TEST(Landmarks, LocalizeRecoversAnotherPose) {
  SimRig rig({-2.5, 2.5, 0.3});
  findBoth(rig);
  expectMeasurementsMatchTheWorld(rig);
  ASSERT_EQ(rig.run("Localize", {}, 1), BehaviourState::Succeeded);
  expectLocalizedAtTheTruth(rig);
}

// Facing west at the start, both landmarks are 139 degrees off the
// heading: beyond the sweep's 90 degrees plus half the view.
TEST(Landmarks, FindLandmarkFailsWhenTheLandmarkIsBehind) {
  SimRig rig({-6, 0, M_PI});
  ASSERT_EQ(rig.run("RaiseMast", {}, 10), BehaviourState::Succeeded);
  EXPECT_EQ(rig.run("FindLandmark", rig.on("A"), 30), BehaviourState::Failed);
  const auto said = rig.exceptionsWith("landmark 'A' not found turning the mast 90 degrees");
  EXPECT_EQ(said.size(), 1u);
  EXPECT_FALSE(rig.landmarks.find("A")->get().found);
  // It looked: frames were processed while it ran, and not after.
  const uint64_t v = rig.landmarks.sightings->version();
  EXPECT_GT(rig.landmarks.sightings->get().frame, 0);
  rig.runFor(1);
  EXPECT_EQ(rig.landmarks.sightings->version(), v);
}

TEST(Landmarks, LocalizeFailsWithoutLandmarksFound) {
  SimRig rig({-6, 0, 0});
  EXPECT_EQ(rig.run("Localize", {}, 1), BehaviourState::Failed);
  EXPECT_EQ(rig.exceptionsWith("not found: 'A' and 'B'").size(), 1u);
  EXPECT_FALSE(rig.landmarks.localization->get().valid);
  EXPECT_EQ(rig.landmarks.localization->version(), 0u);
}

/// A landmark descriptor from a world file's object, as sstar_vision's
/// tests make it (their sim_fixture's landmarkFor): the key colour the more
/// saturated paint, the values bounded by the world's lighting on vertical
/// surfaces.
vision::LandmarkDescriptor descriptorFor(const sim::Object& o, const sim::World& world) {
  double light = world.ambient;
  for (const auto& l : world.lights)
    light += l.intensity * std::hypot(l.direction.x, l.direction.y);
  vision::ColourTolerance tol;
  tol.min_light = 0.5 * world.ambient;
  tol.max_light = light;
  const sim::Colour a = o.colour, b = o.texture.colour2;
  const vision::ColourRange ra = vision::ColourRange::around(a.r, a.g, a.b, tol);
  const vision::ColourRange rb = vision::ColourRange::around(b.r, b.g, b.b, tol);
  const bool a_key = vision::rgbToHsv(a.r, a.g, a.b)[1] >= vision::rgbToHsv(b.r, b.g, b.b)[1];
  vision::LandmarkDescriptor d;
  d.name = o.name;
  d.colour = a_key ? ra : rb;
  d.pattern_colour = a_key ? rb : ra;
  d.size = {vision::Shape::kUprightCylinder, 2 * o.radius, o.size.z};
  return d;
}

/// The yaw (odometry frame = world frame here) at which the snapshot whose
/// yaw is nearest `seen` sees the point (x, y): the nearest-blend panorama
/// takes the column from that snapshot, whose camera is 0.1 m off the
/// mast's axis.
double snapshotYaw(const Panorama& p, const std::vector<Eigen::Vector3d>& centres, double seen,
                   double x, double y) {
  size_t best = 0;
  for (size_t i = 1; i < p.snapshots.size(); ++i) {
    if (std::abs(std::remainder(p.snapshots[i].yaw - seen, 2 * M_PI)) <
        std::abs(std::remainder(p.snapshots[best].yaw - seen, 2 * M_PI))) {
      best = i;
    }
  }
  return std::atan2(y - centres[best].y(), x - centres[best].x());
}

// MAKE_PANORAMA with five snapshots, the camera turned 45 degrees between
// them from -90 to 90: the panorama spans them plus half the view either
// side, and A and B appear at the columns of their yaws.
TEST(Landmarks, TakeSnapshotBuildsThePanoramaAtTheTrueYaws) {
  SimRig rig({-6, 0, 0});
  ASSERT_EQ(rig.run("RaiseMast", {}, 10), BehaviourState::Succeeded);
  InstanceConfig turn;
  turn.numbers = {-M_PI / 2};  // rad: a config's numbers are SI
  ASSERT_EQ(rig.run("TurnCamera", turn, 10), BehaviourState::Succeeded);
  std::vector<Eigen::Vector3d> centres;
  for (int k = 0; k < 5; ++k) {
    const double asked = toSeconds(rig.clock->now());
    ASSERT_EQ(rig.run("TakeSnapshot", {}, 6), BehaviourState::Succeeded) << k;
    centres.push_back(rig.leftCamera());
    // A fresh frame: taken after it was asked for, with the mast where the
    // turn left it.
    const PanoramaSnapshot shot = rig.landmarks.panorama->get().snapshots.back();
    EXPECT_GT(shot.stamp, asked) << k;
    EXPECT_NEAR(shot.mast_yaw, rig.reps.mast->get().yaw, 1e-3) << k;
    if (k < 4) {
      InstanceConfig c;
      c.numbers = {M_PI / 4};
      ASSERT_EQ(rig.run("TurnCamera", c, 10), BehaviourState::Succeeded) << k;
    }
  }
  const Panorama p = rig.landmarks.panorama->get();
  ASSERT_EQ(p.snapshots.size(), 5u);
  EXPECT_EQ(p.sequence, 1);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(p.snapshots[k].yaw, (-90 + 45 * k) * kDeg, 0.011) << k;
  const vision::Intrinsics& k = rig.camera();
  EXPECT_NEAR(p.yaw_left, p.snapshots.back().yaw + k.hfov() / 2, 1e-3);
  EXPECT_NEAR(p.yaw_right, p.snapshots.front().yaw - k.hfov() / 2, 2.0 / k.fx);
  EXPECT_EQ(p.focal, k.fx);
  ASSERT_TRUE(p.image);
  EXPECT_EQ(p.image->width, p.width);
  EXPECT_EQ(p.image->height, static_cast<uint32_t>(k.height));

  // A and B found by their pattern in the panorama (described from the
  // world file, as sstar_vision's tests do), at the columns of their yaws.
  cv::Mat image(static_cast<int>(p.height), static_cast<int>(p.width), CV_8UC3,
                const_cast<uint8_t*>(p.image->data.data()), p.image->step);
  const vision::HsvImage hsv = vision::HsvImage::fromRgb(image);
  const vision::Intrinsics pixels{image.cols, image.rows, p.focal, p.focal, (image.cols - 1) / 2.0,
                                  p.cy};
  for (const char* name : {"A", "B"}) {
    SCOPED_TRACE(name);
    const sim::Object& o = *rig.world().find(name);
    const vision::Detection d = vision::detectLandmark(hsv, descriptorFor(o, rig.world()), pixels);
    ASSERT_TRUE(d.seen);
    const double yaw = p.yawOfColumn(d.blob.box.x + (d.blob.box.width - 1) / 2.0);
    const double truth = snapshotYaw(p, centres, yaw, o.x, o.y);
    EXPECT_NEAR(yaw, truth, 1.5 / p.focal);
    EXPECT_NEAR(p.columnOfYaw(truth), d.blob.box.x + (d.blob.box.width - 1) / 2.0, 1.5);
    std::printf("[ panorama ] %s at yaw %.5f, true %.5f (%+.2f px)\n", name, yaw, truth,
                (yaw - truth) * p.focal);
  }
  // Nothing wanted landmarks: LookForLandmarks did no work.
  EXPECT_EQ(rig.landmarks.sightings->version(), 0u);

  // Another snapshot at a yaw taken already replaces that one.
  InstanceConfig back;
  back.numbers = {-M_PI / 4};
  ASSERT_EQ(rig.run("TurnCamera", back, 10), BehaviourState::Succeeded);
  ASSERT_EQ(rig.run("TakeSnapshot", {}, 6), BehaviourState::Succeeded);
  const Panorama again = rig.landmarks.panorama->get();
  ASSERT_EQ(again.snapshots.size(), 5u);
  EXPECT_EQ(again.sequence, 1);
  EXPECT_NEAR(again.snapshots.back().yaw, 45 * kDeg, 0.011);
  EXPECT_GT(again.snapshots.back().frame, p.snapshots.back().frame);
  EXPECT_NEAR(again.yaw_left, p.yaw_left, 1e-6);
}

// APPROACH_TARGET: `goto landmark (A) within track landmark (A)` after A
// was found from the start: the rover drives 9 m to A and stops within the
// distance (1.5 m from the camera); the tracker, stopped when it ends, kept
// A in view, so A's measurement is fresh.
TEST(Landmarks, GotoLandmarkWithinTrackLandmarkEndsNearA) {
  SimRig rig({-6, 0, 0});
  mission::Instantiated m = rig.startMission(
      "approach.sstar",
      "start raise mast(); find landmark (A); goto landmark (A) within track landmark (A) end");
  ASSERT_NE(m.end, nullptr);
  BehaviourInstance* track = nullptr;
  for (BehaviourInstance* i : m.instances) {
    if (i->behaviour() == "TrackLandmark") track = i;
  }
  ASSERT_NE(track, nullptr);
  // While it tracks, every frame: is A in view, and how far off centre.
  int frames = 0, seen = 0;
  double worst = 0;
  int64_t last = 0;
  ASSERT_TRUE(rig.runUntil(
      [&] {
        if (track->state() == BehaviourState::Running) {
          const LandmarkSightings s = rig.landmarks.sightings->get();
          if (s.frame > last) {
            last = s.frame;
            ++frames;
            if (s.find("A")->seen) {
              ++seen;
              worst = std::max(worst, std::abs(s.find("A")->camera_bearing));
            }
          }
        }
        return m.end->status().ended();
      },
      90));
  for (BehaviourInstance* i : m.instances) {
    EXPECT_NE(i->status().lifecycle, BehaviourState::Failed) << i->id();
  }
  EXPECT_TRUE(track->status().stopped);
  std::printf("[ track ] A in %d of %d frames, at most %.2f deg off centre\n", seen, frames,
              worst / kDeg);
  EXPECT_GT(frames, 200);  // some 30 s of driving at 10 frames a second
  EXPECT_GE(seen, frames - 2);
  EXPECT_LT(worst, 10 * kDeg);  // of the view's +-30 (observed 6.4: the rover turns 0.6 rad/s)
  const LandmarkSpec& a = specOf("A");
  const Eigen::Vector3d cam = rig.leftCamera();
  const double left = std::hypot(a.x - cam.x(), a.y - cam.y());
  std::printf("[ goto ] ended %.3f m from A (camera to axis)\n", left);
  EXPECT_LE(left, 1.5 + 0.05);
  EXPECT_GT(left, 1.5 - 0.1);
  // It drove there: 9 m from the start.
  EXPECT_LT(rig.rangeFromRover(a.x, a.y), 2.0);
  // Tracked all the way: the measurements kept coming, the last one at the end.
  const Landmark l = rig.landmarks.find("A")->get();
  EXPECT_GT(l.measurements, 20u);
  EXPECT_NEAR(l.range, rig.rangeFromRover(a.x, a.y), rangeTolerance(rig, l.range));
  EXPECT_NEAR(l.bearing, rig.bearingFromRover(a.x, a.y), bearingTolerance(rig));
  // Nothing drives any more.
  rig.runFor(0.2);
  EXPECT_EQ(rig.reps.locomotor->get().speed, 0.0);
}

// --- the mission -------------------------------------------------------------------------

mission::Catalog robotCatalog(BehaviourRegistry& registry) {
  registerRobotBehaviours(registry);
  registerLandmarkBehaviours(registry);
  mission::Catalog catalog = mission::Catalog::fromRegistry(registry);
  addRobotToCatalog(catalog);
  addLandmarksToCatalog(catalog, targetFieldLandmarks());
  return catalog;
}

// Thesis 3.1.5 with its missing ';' added compiles against the robot's and
// the landmarks' catalog, and its network can be built on a robot with
// those representations; as printed it is still rejected at the spot.
TEST(Landmarks, ThePanoramaMissionCompilesAndTheAsPrintedOneIsRejected) {
  BehaviourRegistry registry;
  const mission::Catalog catalog = robotCatalog(registry);
  {
    const std::string file =
        std::string(SSTAR_MISSION_DIR) + "/missions/panorama_3_1_5_fixed.sstar";
    mission::SourceFile source("panorama_3_1_5_fixed.sstar", readFile(file));
    mission::Diagnostics diags(source);
    mission::CompileResult r = mission::compileMission(source, catalog, diags);
    ASSERT_TRUE(r.ok) << diags.rendered();
    EXPECT_EQ(diags.errorCount(), 0u);
    mission::NetworkPlan plan = mission::planNetwork(r.graph, catalog);
    std::set<std::string> types;
    for (const auto& pi : plan.instances) types.insert(pi.behaviour);
    for (const char* t : {"RaiseMast", "TakeSnapshot", "TurnCamera", "LowerMast", "FindLandmark",
                          "Localize", "GotoLandmark", "TrackLandmark", "LookForLandmarks"}) {
      EXPECT_EQ(types.count(t), 1u) << t;
    }
    NetworkOptions o;
    o.registry = &registry;
    o.clock = std::make_shared<ManualClock>();
    o.workers = 1;
    Network net(o);
    addRobotRepresentations(net);
    addLandmarkRepresentations(net, targetFieldLandmarks());
    for (const auto& rep : plan.representations) EXPECT_NE(net.representation(rep), nullptr) << rep;
    EXPECT_NO_THROW(mission::instantiate(plan, net, net.addGroup()));
  }
  {
    const std::string file = std::string(SSTAR_MISSION_DIR) + "/missions/panorama_3_1_5.sstar";
    mission::SourceFile source("panorama_3_1_5.sstar", readFile(file));
    mission::Diagnostics diags(source);
    mission::CompileResult r = mission::compileMission(source, catalog, diags);
    EXPECT_FALSE(r.ok);
    const std::string shown = diags.rendered();
    EXPECT_NE(shown.find("panorama_3_1_5.sstar:5:52: error: expected ';' or a temporal connector "
                         "after 'take snapshot()', found 'turn'"),
              std::string::npos)
        << shown;
    EXPECT_EQ(diags.errorCount(), 1u) << shown;
  }
  {
    // A landmark is a representation argument, and needed.
    mission::SourceFile source("bad.sstar", "start find landmark (); goto landmark (Pose) end");
    mission::Diagnostics diags(source);
    EXPECT_FALSE(mission::compileMission(source, catalog, diags).ok);
    const std::string shown = diags.rendered();
    EXPECT_NE(shown.find("argument 'landmark' of 'FindLandmark' has no default"), std::string::npos)
        << shown;
    EXPECT_NE(shown.find("needs a Landmark representation; 'Pose' is a Pose"), std::string::npos)
        << shown;
  }
}

// The whole of 3.1.5 (fixed) on the simulated rover: where am I (find A and
// B, localise), a panorama, the approach to A, and there localise and make
// a panorama again.
TEST(Landmarks, ThePanoramaMissionRunsInTheSimulator) {
  SimRig rig({-6, 0, 0});
  const std::string file = std::string(SSTAR_MISSION_DIR) + "/missions/panorama_3_1_5_fixed.sstar";
  mission::Instantiated m = rig.startMission("panorama_3_1_5_fixed.sstar", readFile(file));
  ASSERT_NE(m.end, nullptr);
  ASSERT_TRUE(rig.runUntilEnded(*m.end, 240));
  EXPECT_EQ(m.end->status().lifecycle, BehaviourState::Succeeded);
  for (BehaviourInstance* i : m.instances) {
    EXPECT_NE(i->status().lifecycle, BehaviourState::Failed) << i->id();
  }
  for (const auto& e : rig.net->exceptions().since(0)) {
    std::printf("[ exception ] %s: %s\n", e.source.c_str(), e.what.c_str());
  }
  EXPECT_TRUE(rig.net->exceptions().since(0).empty());
  // The second localisation, at A, is where the rover is.
  expectLocalizedAtTheTruth(rig);
  // The second panorama: four snapshots 45 degrees apart, where the rover is now.
  const Panorama p = rig.landmarks.panorama->get();
  EXPECT_EQ(p.sequence, 2);
  ASSERT_EQ(p.snapshots.size(), 4u);
  for (size_t k = 1; k < 4; ++k) {
    EXPECT_NEAR(std::remainder(p.snapshots[k].yaw - p.snapshots[k - 1].yaw, 2 * M_PI), 45 * kDeg,
                0.011);
  }
  const LandmarkSpec& a = specOf("A");
  EXPECT_LT(rig.rangeFromRover(a.x, a.y), 2.0);
  EXPECT_NEAR(rig.reps.mast_state->get().height, 0, 0.01);  // lowered at the end
}

}  // namespace
}  // namespace sstar::robot
