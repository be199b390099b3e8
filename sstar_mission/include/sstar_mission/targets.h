// The thesis's target tracking (4.5, 5.5.1-5.5.5): the target list, the
// current target, what the stereo camera sees of the targets, and the
// behaviours that select, scan for, track, approach and tick off targets,
// with MaintainSafeDistance's two schemes. ROS-free; the executive fills the
// target list from its configuration (docs/executive.md, "Targets").
//
// Vision runs once per stereo frame, in one supporting behaviour
// (LookForTargets, added by the sensor enumeration of 5.3 because it is
// triggered by the stereo camera): it writes TargetSightings, which
// ScanForTarget, TrackTarget and GoToTarget read. The thesis has each of them
// read the stereo images; sharing one pass keeps a frame's vision within its
// budget when three of them run at once (docs/executive.md, "Targets").
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sstar_core/network.h"
#include "sstar_core/registry.h"
#include "sstar_mission/catalog.h"

namespace sstar::robot {

/// What a target looks like: its paint (linear RGB in [0, 1], as a world
/// file's `colour`) and its size. A sphere resting on the ground.
struct TargetSpec {
  std::string name;  ///< "red"; the symbol RED_TARGET names it
  double r = 1, g = 0, b = 0;
  double diameter = 0.5;  ///< m
};

/// One entry of the target list.
struct Target {
  enum State : uint8_t { kPending = 0, kAcquired = 1, kAnalysed = 2 };
  TargetSpec spec;
  uint8_t state = kPending;
  /// Where it was when it was analysed, in the odometry frame (NaN before).
  double x = std::numeric_limits<double>::quiet_NaN();
  double y = std::numeric_limits<double>::quiet_NaN();
};

/// The targets of the mission, in visiting order (thesis 4.5: "the target
/// at the top of the list"). Each target's name is also a field of the
/// representation whose value is the name: the symbols RED_TARGET and the
/// like are those fields (a behaviour argument bound to one names that
/// target).
struct TargetList {
  std::vector<Target> targets;
  /// The first target not yet analysed, or null.
  const Target* head() const;
  const Target* find(const std::string& name) const;
  Target* find(const std::string& name);
  size_t analysed() const;
};

/// The target the mission works on now (written by SelectCurrentTarget and
/// by ScanForTarget, ticked by GoToTarget).
struct CurrentTarget {
  std::string name;  ///< "" = none
  bool acquired = false;
  bool analysed = false;
};

/// What the last stereo frame showed of one target.
struct Sighting {
  std::string name;
  bool seen = false;
  /// rad, counter-clockwise from the rover's heading: the mast's yaw plus
  /// the bearing in the camera image.
  double bearing = 0;
  double camera_bearing = 0;  ///< rad, in the image (0 = centred)
  bool ranged = false;        ///< `range` is valid
  double range = std::numeric_limits<double>::quiet_NaN();  ///< m, from the camera
  /// Estimated position in the odometry frame (valid when ranged).
  double x = std::numeric_limits<double>::quiet_NaN();
  double y = std::numeric_limits<double>::quiet_NaN();
};

/// Every target of the list as the last processed stereo frame saw it.
struct TargetSightings {
  int64_t frame = 0;   ///< the StereoFrame::frame it came from (0 = none yet)
  double stamp = 0;    ///< s, that frame's capture time
  double mast_yaw = 0; ///< rad, the mast's measured yaw then
  std::vector<Sighting> targets;
  const Sighting* find(const std::string& name) const;
};

inline constexpr const char* kTargetList = "TargetList";
inline constexpr const char* kCurrentTarget = "CurrentTarget";
inline constexpr const char* kTargetSightings = "TargetSightings";

/// The target list as a representation: its value's targets are its fields
/// too (each field's value is the target's name), besides "count",
/// "analysed" and "head".
class TargetListRepresentation : public TypedRepresentation<TargetList> {
 public:
  TargetListRepresentation(std::string name, TargetList initial);
  std::vector<std::string> fieldNames() const override;

 protected:
  std::optional<Value> fieldLocked(std::string_view name) const override;
  void fieldsLocked(std::vector<std::pair<std::string, Value>>& out) const override;
};

struct TargetRepresentations {
  std::shared_ptr<TargetListRepresentation> list;
  std::shared_ptr<TypedRepresentation<CurrentTarget>> current;
  std::shared_ptr<TypedRepresentation<TargetSightings>> sightings;
};

/// The targets of the simulator's target_field world (red, green and blue
/// spheres 0.5 m across, in its palette's colours): what `sstar_missionc
/// --robot` checks missions against, and launch_files/config/targets.yaml.
std::vector<TargetSpec> targetFieldTargets();

/// Checks a target list (names non-empty, unique and valid in symbols,
/// colours in [0, 1], diameters in (0, 10] m); throws std::invalid_argument
/// saying which target and what.
void validateTargets(const std::vector<TargetSpec>& targets);

/// Adds TargetList (holding `targets`, all pending), CurrentTarget and
/// TargetSightings to `net`. Throws std::invalid_argument for an invalid
/// list, ConfigError if a name is taken.
TargetRepresentations addTargetRepresentations(Network& net, const std::vector<TargetSpec>& targets);

/// The three representations for the compiler's catalog, and a symbol
/// NAME_TARGET per target (upper case: RED_TARGET for "red") naming the
/// list's field of that target.
void addTargetsToCatalog(mission::Catalog& catalog, const std::vector<TargetSpec>& targets);

/// Registers SelectCurrentTarget, ScanForTarget, TrackTarget, GoToTarget,
/// UpdateTargetList, LookForTargets, MaintainSafeDistance and
/// AvoidObstacles (idempotent); docs/executive.md lists their manifests.
void registerTargetBehaviours(BehaviourRegistry& registry);

}  // namespace sstar::robot

namespace sstar {
template <>
struct RepresentationTraits<robot::TargetList> {
  static const char* typeName() { return "TargetList"; }
  static FieldTable<robot::TargetList> fields();
};
template <>
struct RepresentationTraits<robot::CurrentTarget> {
  static const char* typeName() { return "CurrentTarget"; }
  static FieldTable<robot::CurrentTarget> fields();
};
template <>
struct RepresentationTraits<robot::TargetSightings> {
  static const char* typeName() { return "TargetSightings"; }
  static FieldTable<robot::TargetSightings> fields();
};
}  // namespace sstar
