// The executive (docs/executive.md): the compiler and one behaviour network
// for the robot's lifetime. ROS-free; the executive node is a thin adapter
// around it (topics in, topics and an action out), and the tests drive it on
// a ManualClock.
//
// The network holds, for its whole life, the robot's representations
// (robot.h), the supporting reactive behaviours that the robot's sensors and
// actuators call for (5.3), and the default behaviour. A mission is compiled
// against the registry's manifests and the robot, planned, and built into a
// group of its own (sstar_core groups), so that a new mission replaces it
// cleanly: the group is removed (its instances stop, its inhibitions are
// released), the supporting behaviours keep running. A mission that does not
// compile changes nothing.
//
// Threads: every public method must be called from one thread (the node's
// callback thread), except network(), robot() and catalog(), whose objects
// are thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <unordered_map>
#include <vector>

#include "sstar_core/network.h"
#include "sstar_core/trace.h"
#include "sstar_mission/catalog.h"
#include "sstar_mission/diagnostics.h"
#include "sstar_mission/ir.h"
#include "sstar_mission/netplan.h"
#include "sstar_mission/landmarks.h"
#include "sstar_mission/mapping.h"
#include "sstar_mission/robot.h"
#include "sstar_mission/targets.h"
#include "sstar_mission/trace_writer.h"

namespace sstar::mission {

/// The id prefix of the executive's own instances (group 0: the supporting
/// behaviours and the default behaviour), e.g. `executive/Collide`, so that
/// a mission may name the same behaviours (`Wander() ends with Wait(180s)`)
/// without taking their ids.
inline constexpr const char* kOwnIdPrefix = "executive/";

struct NetworkFile;

/// Values match sstar_msgs/MissionStatus.
enum class MissionState : uint8_t {
  Idle = 0,
  Compiling = 1,
  Rejected = 2,
  Running = 3,
  Succeeded = 4,
  Failed = 5,
  Aborted = 6,
  Preempted = 7,
};
/// "idle", "compiling", "rejected", ... (the trace's names, docs/trace.md).
const char* missionStateName(MissionState s);
inline bool finished(MissionState s) {
  return s == MissionState::Rejected || s == MissionState::Succeeded ||
         s == MissionState::Failed || s == MissionState::Aborted ||
         s == MissionState::Preempted;
}

/// One diagnostic, flattened (notes follow their diagnostic), as
/// sstar_msgs/Diagnostic carries it.
struct DiagnosticLine {
  Severity severity = Severity::Error;
  std::string file;
  uint32_t line = 0, column = 0;  ///< 1-based; 0 = unknown
  std::string message;
  std::string source_line;
};

/// What the executive knows of a mission now.
struct MissionReport {
  uint64_t mission_id = 0;  ///< 1, 2, ... over the executive's life; 0 = none yet
  std::string name;
  MissionState state = MissionState::Idle;
  std::vector<DiagnosticLine> diagnostics;
  /// The diagnostics exactly as `sstar_missionc check` prints them.
  std::string diagnostics_text;
  uint32_t instances_total = 0;  ///< the mission's behaviour instances (no pseudo-behaviours)
  uint32_t instances_ended = 0;
  std::vector<std::string> running;  ///< mission instances running now
  std::vector<std::string> phases;   ///< phases around the running instances, outermost first
  std::vector<std::string> whiles;   ///< while blocks executing now, outermost first
  uint64_t exceptions = 0;           ///< exception records of this mission so far
  std::string message;
  Time started{0}, ended{0};  ///< when it started running and when it finished
  double progress() const {
    return instances_total == 0 ? (finished(state) ? 1.0 : 0.0)
                                : static_cast<double>(instances_ended) / instances_total;
  }
};

struct ExecutiveOptions {
  /// The network's clock (the node's follows ROS time). Default: a SteadyClock.
  std::shared_ptr<Clock> clock;
  unsigned workers = 0;  ///< network worker threads; 0 = the cores
  /// The default behaviour (5.3), run while no mission runs; "" = the
  /// catalog's (Wander), "-" = none.
  std::string default_behaviour;
  /// Add the supporting reactive behaviours (5.3).
  bool supporting = true;
  /// Where the JSON Lines trace goes (docs/trace.md); null = nowhere.
  std::ostream* trace = nullptr;
  /// Called for every trace line's event (for the trace topic), with the
  /// mission the instance belongs to (0: a supporting behaviour).
  std::function<void(const TraceRecord&, uint64_t mission_id)> on_transition;
  std::function<void(const ExceptionRecord&, uint64_t mission_id)> on_exception;
  /// Called when a mission's state changes (compiling, running, ...).
  std::function<void(const MissionReport&)> on_mission;
  /// The behaviours; default BehaviourRegistry::global() (with the robot's
  /// standard and target behaviours registered in it).
  const BehaviourRegistry* registry = nullptr;
  /// The target list (targets.h), all pending; its symbols (RED_TARGET, ...)
  /// are in the catalog. Empty: no targets (the vision behaviour then
  /// never runs). Throws std::invalid_argument for an invalid list.
  std::vector<robot::TargetSpec> targets;
  /// The landmarks (landmarks.h), at their map positions; the missions name
  /// them as representations (A, B). Empty: none (a mission naming one is
  /// rejected). Throws std::invalid_argument for an invalid list.
  std::vector<robot::LandmarkSpec> landmarks;
  /// Where the left camera sits on the rover (default: the S* rover's URDF).
  robot::CameraMount camera_mount;
  /// The occupancy map (mapping.h). With `enabled`, the network gets the
  /// Map representation (in the catalog too) and BuildMap as a supporting
  /// behaviour in group 0, whatever `supporting` says (it is asked for by
  /// name; the sensor enumeration never adds it). Off by default. Throws
  /// std::invalid_argument for invalid options.
  robot::MapOptions map;
};

class Executive {
 public:
  explicit Executive(ExecutiveOptions options = {});
  /// Stops the mission (Aborted, "executive shut down") and the network.
  ~Executive();
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;

  Network& network() { return *net_; }
  const robot::RobotRepresentations& robot() const { return robot_; }
  const robot::TargetRepresentations& targets() const { return targets_; }
  const robot::LandmarkRepresentations& landmarks() const { return landmarks_; }
  /// The Map representation; null unless ExecutiveOptions::map.enabled.
  const std::shared_ptr<TypedRepresentation<robot::Map>>& map() const { return map_; }
  const Catalog& catalog() const { return catalog_; }
  /// The supporting and default behaviour instances (they outlive missions).
  /// The executive's own instances in group 0 (the supporting behaviours
  /// and the default behaviour), whose ids are kOwnIdPrefix + the type.
  const std::vector<BehaviourInstance*>& supporting() const { return supporting_; }
  BehaviourInstance* defaultBehaviour() const { return default_; }

  /// Compiles `text`; if it compiles, stops the running mission (Preempted)
  /// and starts this one. Returns the new mission's report: Rejected (with
  /// the diagnostics; the running mission goes on) or Running.
  MissionReport submit(const std::string& name, const std::string& text,
                       const std::string& file = "", bool keep_pseudo_behaviours = false);
  /// Reads `text` as a network file (network_file.h, docs/network_file.md);
  /// if it loads, stops the running mission (Preempted) and runs the
  /// network in its place, reported as a mission: Running, then Succeeded
  /// once its `until` holds (without one it runs until replaced or
  /// cancelled). The default behaviour stops while it runs. A behaviour the
  /// executive already runs (Collide, a supporting behaviour) is not added
  /// again: its own instance serves (a warning says so). Rejected (with the
  /// diagnostics; the running mission goes on) if it does not load or
  /// cannot be built. `name` empty: the file's `name`.
  MissionReport submitNetwork(const std::string& name, const std::string& text,
                              const std::string& file = "");
  /// Stops the running mission, if any, ending it in `as` (Preempted or
  /// Aborted) with `message`. The default behaviour resumes.
  void cancel(MissionState as, const std::string& message);

  /// Delivers the trace recorded since the last call and notices the
  /// mission's end. Call often (the node: every few milliseconds of wall time).
  void poll();

  /// The mission that runs; else whichever mission changed last (a
  /// rejected one, or the last that finished).
  MissionReport report() const;
  /// The exception records of the current (or last) mission, in order.
  const std::vector<ExceptionRecord>& missionExceptions() const { return mission_exceptions_; }

  /// An exception of the executive itself (a stale sensor, ...), queued in
  /// the network's exception queue (so it reaches the trace and the mirrors).
  void raise(ExceptionKind kind, const std::string& source, const std::string& what,
             std::vector<std::pair<std::string, Value>> values = {});

 private:
  struct Mission;
  void deliver();
  uint64_t ownerOf(const std::string& instance) const;
  void finish(MissionState state, const std::string& message, bool resume_default = true);
  void announce();
  MissionReport rejected(const std::string& name, const SourceFile& source,
                         const Diagnostics& diags);
  /// Whether `plan` can be built in the network; the reasons go to `diags`.
  bool buildable(const NetworkPlan& plan, const ir::Graph* graph, Diagnostics& diags);
  /// Replaces the running mission by `plan` (a compiled mission's, or a
  /// network file's when `network` is set).
  MissionReport launch(const std::string& name, const SourceFile& source, const Diagnostics& diags,
                       NetworkPlan plan, ir::Graph graph, const NetworkFile* network);

  ExecutiveOptions options_;
  const BehaviourRegistry* registry_;
  TraceBuffer buffer_;
  std::unique_ptr<Network> net_;
  robot::TargetRepresentations targets_;
  robot::LandmarkRepresentations landmarks_;
  std::shared_ptr<TypedRepresentation<robot::Map>> map_;
  robot::RobotRepresentations robot_;
  Catalog catalog_;
  std::unique_ptr<TraceWriter> writer_;
  std::vector<BehaviourInstance*> supporting_;
  BehaviourInstance* default_ = nullptr;
  std::vector<std::string> present_;  ///< types of supporting_ (not added again by plans)

  std::unique_ptr<Mission> mission_;  ///< the current or last mission
  uint64_t next_id_ = 1;
  std::vector<ExceptionRecord> mission_exceptions_;
  MissionReport last_;  ///< the last rejected mission's report
  /// The last rejection came after the current mission's last change: a
  /// report shows it unless a mission runs.
  bool rejection_is_news_ = false;
};

}  // namespace sstar::mission
