// The extended behaviour (thesis figure 7, 4.2, 5.4): a pure behaviour inside
// an envelope with its input/output bindings, trigger daemon, status
// representation, inhibition counter and incompatible-behaviour list.
//
// Instances are created by Network::addInstance and live as long as the
// network, or their group (Network::removeGroup). Control (activate, stop,
// inhibit) goes through the Network.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sstar_core/behaviour.h"
#include "sstar_core/manifest.h"
#include "sstar_core/predicate.h"
#include "sstar_core/status.h"

namespace sstar {

/// A set of instances and rules that is removed together (the executive's
/// missions; see Network::addGroup). Group 0 is the network's own and is
/// never removed. Ids are never reused.
using GroupId = uint32_t;

namespace detail {
class Runtime;
class Daemon;
class RuleState;
struct Group;
template <class T>
class Pool;
struct Task {
  virtual void run() = 0;
  Task* next_task = nullptr;  // intrusive link of the executor's queue

 protected:
  ~Task() = default;
};
}  // namespace detail

/// What a slot is bound to: a representation, optionally one field in it
/// (symbols such as RED_TARGET select an element of a list, 5.1.3).
struct Binding {
  std::shared_ptr<Representation> rep;
  std::string field;
};

/// How to build one instance. Everything optional falls back to the manifest.
struct InstanceConfig {
  /// Unique, stable, readable id, e.g. "W1/P1_2/GoToTarget". Default:
  /// "<behaviour>#<n>".
  std::string id;
  /// Per manifest parameter, in order; missing or nullopt = the default.
  std::vector<std::optional<Binding>> arguments;
  /// Numbers for Number parameters by index (an alternative to arguments:
  /// the network makes the SimpleRepresentation).
  std::vector<std::optional<double>> numbers;
  /// Slot overrides by slot name (inputs and outputs), for hand-built networks.
  std::vector<std::pair<std::string, Binding>> slots;
  std::optional<StartMode> start_mode;
  /// Armed at network start and re-armed after each end. Default: manifest.reactive.
  std::optional<bool> reactive;
  std::optional<Duration> period;
  /// Inhibited while this instance executes, in addition to the manifest's
  /// incompatible types (the prohibited behaviours of a while-ensure).
  std::vector<std::string> incompatible_types;
  std::vector<std::string> incompatible_instances;  ///< by instance id
  /// For behaviours that evaluate a predicate (the while-ensure pseudo-behaviour).
  PredicatePtr predicate;
  /// Free text carried to the pure behaviour (e.g. the while block's name).
  std::string label;
  /// The group the instance belongs to (Network::addGroup); 0 = the
  /// network's own, which is never removed.
  GroupId group = 0;
};

class BehaviourInstance final : private detail::Task {
 public:
  ~BehaviourInstance();
  BehaviourInstance(const BehaviourInstance&) = delete;
  BehaviourInstance& operator=(const BehaviourInstance&) = delete;

  const std::string& id() const { return id_; }
  const std::string& behaviour() const { return manifest_.name; }
  const BehaviourManifest& manifest() const { return manifest_; }
  const std::string& label() const { return label_; }
  bool reactive() const { return reactive_; }
  StartMode startMode() const { return start_mode_; }
  std::optional<Duration> period() const { return period_; }

  /// The status representation (watchable, mirrored by the executive).
  const TypedRepresentation<BehaviourStatus>& statusRepresentation() const { return status_; }
  BehaviourStatus status() const { return status_.get(); }
  BehaviourState state() const { return status().state(); }

  const std::vector<Binding>& inputs() const { return inputs_; }
  const std::vector<Binding>& outputs() const { return outputs_; }

  /// Ids of the instances this one inhibits now, sorted (empty unless executing).
  std::vector<std::string> holding() const;

  /// The group it belongs to (InstanceConfig::group).
  GroupId group() const;

 private:
  friend class Network;
  friend class detail::Runtime;
  friend class detail::Daemon;
  friend class detail::RuleState;
  friend class detail::Pool<BehaviourInstance>;  // makes the instances in the network's memory
  friend class CycleContext;

  /// Takes the label and incompatible lists from `*movable` (which is `&cfg`)
  /// when it is non-null, else copies them from `cfg`. The network sets pure_.
  BehaviourInstance(detail::Runtime& rt, detail::Group& group, const BehaviourManifest& manifest,
                    std::string id, std::vector<Binding> inputs, std::vector<Binding> outputs,
                    const InstanceConfig& cfg, InstanceConfig* movable);

  /// Registers the trigger daemons (once the network has registered the instance).
  void attachDaemons();

  // Transitions; any thread, inside a dispatch (see network.cpp).
  void activate(Time t);
  void start(Time t, bool from_task = false, std::optional<uint32_t> expected_epoch = std::nullopt);
  /// With `epoch` (the end after a cycle), ends only the activation whose
  /// start had that epoch, at `t` (the cycle's time) or, if the status
  /// changed later meanwhile, at that change's time.
  void end(Time t, BehaviourState result, bool stopped,
           std::optional<uint32_t> epoch = std::nullopt);
  void changeInhibition(int delta, Time t);
  void sendInhibitions(Time t);
  void releaseInhibitions(Time t, uint32_t epoch);
  void onTrigger(size_t slot);
  void onTimer(uint32_t epoch, Time deadline);
  void request(uint32_t reasons, uint64_t triggers = 0);

  void run() override;  // detail::Task: one serialised task on a worker
  void runOnce();
  /// With `not_before_last`, `t` is first raised to the time of the
  /// status's last change (under its lock), so an instance's transitions
  /// keep their order in time.
  template <class F>
  bool transition(Time& t, F&& change, bool not_before_last = false);

  detail::Runtime& rt_;
  detail::Group* const group_;  // its group's state (lives as long as the instance)
  const BehaviourManifest& manifest_;
  const std::string id_;
  std::string label_;
  std::unique_ptr<PureBehaviour> pure_;
  std::vector<Binding> inputs_;
  std::vector<Binding> outputs_;
  std::vector<std::shared_ptr<detail::Daemon>> daemons_;
  std::vector<std::string> incompatible_types_;
  std::vector<std::string> incompatible_instances_;
  std::optional<Duration> period_;
  StartMode start_mode_;
  bool reactive_;

  // Status; guarded by the status representation's lock.
  class StatusRep : public TypedRepresentation<BehaviourStatus> {
   public:
    using TypedRepresentation<BehaviourStatus>::TypedRepresentation;
    /// Applies f(status, transition) under the exclusive lock; when it returns
    /// true, commits the write and calls under_lock(transition) before
    /// unlocking. Returns the new version, 0 when nothing changed. With
    /// `not_before_last`, first raises `t` to the last write's stamp.
    template <class F, class G>
    uint64_t change(std::string_view writer, Time& t, bool not_before_last, F&& f, G&& under_lock,
                    StatusTransition& tr);
    /// Runs f(status) under the exclusive lock without recording a write.
    template <class F>
    void locked(F&& f);
    void countCycle();
    void publishTransition(uint64_t version, Time t, const StatusTransition& tr) const {
      publish(version, t, &tr);
    }
  };
  StatusRep status_;
  uint32_t epoch_ = 0;            // guarded by the status lock; bumped at start and end
  bool inhibitions_due_ = false;  // guarded by the status lock: started, inhibitions not yet sent
  bool first_cycle_due_ = false;  // guarded by the status lock: started, first cycle not yet run

  // Inhibitions this instance holds, with the epoch of the activation that
  // sent them; guarded by the network's inhibition lock (taken before any
  // status lock).
  std::vector<std::pair<BehaviourInstance*, uint32_t>> held_;

  // Scheduling (lock-free).
  std::atomic<uint8_t> sched_{0};
  std::atomic<uint32_t> reasons_{0};
  std::atomic<uint64_t> triggers_{0};
  std::atomic<uint8_t> quick_{0};        // mirror of the reported state for daemons
  std::atomic<uint8_t> pending_end_{0};  // EndReason + 1 of an end whose hook has not run

  // Touched only inside the serialised task (and by removeGroup once the
  // group's tasks are over).
  bool activation_pending_ = false;  // next to the atomics above: no padding of its own
  std::vector<Fusing*> contributed_;
  void retractContributions(Time t);
};

}  // namespace sstar
