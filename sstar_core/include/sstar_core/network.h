// A network of behaviours (thesis chapter 4, 5.2-5.4): representations,
// behaviour instances, temporal rules, and the machinery that runs them.
//
// Execution is event-driven. A representation change wakes exactly its
// watchers; a small pool of worker threads runs pure-behaviour cycles; one
// instance's cycles never overlap; nothing polls; an idle network uses no CPU.
// Timers exist only for delayed activations and periodic instances.
//
// Thread safety: every public method may be called from any thread once the
// network is constructed, except waitIdle/runUntil/removeGroup, which must
// not be called from a pure behaviour, a watcher or a timer callback (they
// would wait for themselves). Building (addRepresentation, addInstance,
// addRule, addGroup) and removing groups may continue while it runs.
// Nothing may call into a network while it is being destroyed;
// representations may outlive it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "sstar_core/exception.h"
#include "sstar_core/instance.h"
#include "sstar_core/registry.h"
#include "sstar_core/temporal.h"
#include "sstar_core/trace.h"

namespace sstar {

namespace detail {
class Runtime;
}

/// Thrown by the building methods; the message says which instance, slot or
/// representation is wrong and why.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NetworkOptions {
  /// Default: a new SteadyClock.
  std::shared_ptr<Clock> clock;
  /// Worker threads running cycles. Default: the hardware's cores (at least 1).
  unsigned workers = 0;
  /// Receives every transition and exception; not owned; must outlive the network.
  TraceSink* trace = nullptr;
  /// Default: BehaviourRegistry::global().
  const BehaviourRegistry* registry = nullptr;
  size_t exception_capacity = 4096;
};

struct NetworkStats {
  uint64_t transitions = 0;  ///< status changes of all instances
  uint64_t cycles = 0;       ///< pure-behaviour cycles run
  uint64_t exceptions = 0;   ///< exception records pushed
  uint64_t trace_seq = 0;    ///< last trace sequence number
  /// Exceptions that escaped the runtime's own code in a worker, the timer
  /// thread or the trace sink (bad_alloc and the like); should stay 0.
  uint64_t internal_errors = 0;
  /// Exceptions thrown by watchers, process-wide (a watcher must not throw).
  uint64_t watcher_errors = 0;
};

class Network {
 public:
  explicit Network(NetworkOptions options = {});
  /// Stops the workers and timers; does not end running instances.
  ~Network();
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  // --- building -----------------------------------------------------------
  /// Adds a representation; throws ConfigError if the name is taken.
  void addRepresentation(std::shared_ptr<Representation> rep);
  template <class T>
  std::shared_ptr<TypedRepresentation<T>> add(std::string name, T initial = T{}) {
    auto rep = std::make_shared<TypedRepresentation<T>>(std::move(name), std::move(initial));
    addRepresentation(rep);
    return rep;
  }
  template <class T>
  std::shared_ptr<FusingRepresentation<T>> addFusing(std::string name, T base = T{}) {
    auto rep = std::make_shared<FusingRepresentation<T>>(std::move(name), std::move(base));
    addRepresentation(rep);
    return rep;
  }
  /// A number from the mission as a simple representation (5.1.1).
  std::shared_ptr<SimpleRepresentation> addNumber(std::string name, double value);

  std::shared_ptr<Representation> representation(const std::string& name) const;
  template <class T>
  std::shared_ptr<TypedRepresentation<T>> representationAs(const std::string& name) const {
    return std::dynamic_pointer_cast<TypedRepresentation<T>>(representation(name));
  }
  std::vector<std::shared_ptr<Representation>> representations() const;

  /// Creates an instance of a registered behaviour type, binding its slots
  /// from the config, else the manifest's defaults. Throws ConfigError.
  /// From an rvalue config, the id, label and incompatible lists move into
  /// the instance; a const config is copied from (and may be reused).
  BehaviourInstance& addInstance(const std::string& behaviour, InstanceConfig&& config = {});
  BehaviourInstance& addInstance(const std::string& behaviour, const InstanceConfig& config);
  /// A hint, for a caller that adds many instances in a row (the mission
  /// builder does, a few ahead): an instance of this id is about to be
  /// added, so the network starts fetching the memory it will look at for
  /// it (in a network of a million instances, a cache miss per lookup).
  /// Changes nothing; any thread, no lock.
  void expectInstance(std::string_view id) const noexcept;
  BehaviourInstance* instance(const std::string& id) const;
  std::vector<BehaviourInstance*> instances() const;
  std::vector<BehaviourInstance*> instancesOf(const std::string& behaviour) const;

  /// A hint like expectInstance, for a caller that adds many rules in a row:
  /// a rule naming these instances is about to be added, so the network
  /// starts fetching what it will look at of them (the rule's checks read
  /// each instance's group, and a source's status takes a watcher). In a big
  /// network the instances were made long before and are out of cache.
  /// Changes nothing; the pointers are not dereferenced (null ones are
  /// skipped).
  void expectRule(BehaviourInstance* const* sources, size_t n_sources,
                  BehaviourInstance* const* others, size_t n_others) const noexcept;
  /// Adds a temporal rule; throws ConfigError for an empty or foreign source/target.
  /// The network copies what it keeps into one block of its own.
  void addRule(const TemporalRule& rule);
  /// Room for this many more instances and rules (and a number
  /// representation per instance): a hint for building a big network (a
  /// compiled mission), which then grows its tables once.
  void reserve(size_t instances, size_t rules);
  /// The same for a group's own storage (its instances and rules).
  void reserve(size_t instances, size_t rules, GroupId group);

  // --- groups (removing a mission) ------------------------------------------
  /// A new, empty group of instances and rules that removeGroup removes
  /// together (a mission). Ids start at 1 and are never reused; group 0 is
  /// the network's own. An instance joins a group through
  /// InstanceConfig::group; a rule belongs to the group of its instances:
  /// its sources, targets and unless_activated must all be in one group g,
  /// or in g and group 0 (the rule then belongs to g), else addRule throws.
  GroupId addGroup();
  /// Removes a group while the network runs (docs/runtime.md, "Groups and
  /// removing a mission"): disarms its rules, stops its active and running
  /// instances (traced as Network::stop), releases the inhibitions they hold
  /// and drops those held on them, retracts their fusing contributions,
  /// detaches their daemons and rule watchers, waits until none of its
  /// cycles, daemon or rule calls or timers is in flight, takes its ids,
  /// instances and number representations out of the tables, and frees
  /// them. Pointers to its instances dangle afterwards. Throws ConfigError
  /// for group 0 or an unknown or removed group. Must not be called from a
  /// pure behaviour, a watcher or a timer callback (it waits for them), nor
  /// concurrently with calls that name the group's instances (activate,
  /// stop, addRule with them, addInstance into the group).
  void removeGroup(GroupId group);
  /// Instances in the group (0 for an unknown or removed group).
  size_t groupSize(GroupId group) const;

  // --- control (thread-safe) ----------------------------------------------
  /// Arms every reactive instance that is dormant.
  void start();
  void activate(BehaviourInstance& inst);
  /// Ends an active or running instance (state Succeeded, stopped = true).
  void stop(BehaviourInstance& inst);
  /// External inhibition requests; pair each inhibit with one release.
  void inhibit(BehaviourInstance& inst);
  void release(BehaviourInstance& inst);

  /// Blocks until no cycle is queued or running and no timer is due.
  void waitIdle();
  /// For a network on a ManualClock: advances the clock to `t` one timer
  /// deadline at a time, letting the network settle at each (deterministic
  /// simulated time). Throws std::logic_error on another clock.
  void runUntil(Time t);
  void runFor(Duration d) { runUntil(clock().now() + d); }

  Clock& clock() const;
  ExceptionQueue& exceptions() const;
  const BehaviourRegistry& registry() const;
  NetworkStats stats() const;
  unsigned workers() const;

 private:
  std::unique_ptr<detail::Runtime> rt_;
};

}  // namespace sstar
