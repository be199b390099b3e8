// From the intermediate graph to a behaviour network (thesis 5.2-5.3).
//
// planNetwork() turns the graph into a NetworkPlan: plain data naming every
// instance (with its id, behaviour type and bindings), every temporal rule
// and the supporting and default behaviours. instantiate() creates the plan
// in an sstar_core::Network; writeNetworkDot() draws it (figure 13). Keeping
// the plan as data lets the command-line tool show a network for behaviours
// it only knows by their manifests, and lets the pseudo-behaviour removal
// (5.2.2) be a rewrite of the plan that tests compare with the original.
//
// How the graph's relations become rules (see ir.h for their meaning):
//   FollowedBy   {ends of every predecessor} Ended -> Activate {target}   (a join)
//   StartsWith   the target joins every activation of the source (same dispatch)
//   Within a b   {b} Started -> Activate {a}; {a} Ended -> Stop {b} (b continuous);
//                {b} Ended -> Violation {a} if a has not ended
//   During a b   {b} Started -> Activate {a}
//   StartsAfter  {b} Ended, delay t -> Activate {a}
//   EndsWith a b {b} Ended -> Stop {a}; {a} Ended -> Violation {b} if b has not ended
//   EndsDuring   {b} Ended -> Stop {a}; {a} Ended -> Violation {b} if b has not started
// A Phase or While stands for its Start (activation, "started") and End
// ("ended"). A While is also its while-ensure behaviour, with the While's id:
// activated with the Start, stopped when the End ends, inhibiting the
// prohibited behaviours, evaluating the predicate, and inhibiting the
// while-ensure behaviours of the blocks around it while it runs (the inner
// predicate takes precedence, 3.2). Stopping a group activates its cancel
// marker "<id>/cancel" (which disarms every rule inside it), stops everything
// running inside it and ends it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "sstar_core/network.h"
#include "sstar_core/temporal.h"
#include "sstar_mission/catalog.h"
#include "sstar_mission/ir.h"

namespace sstar::mission {

/// What one behaviour parameter is bound to; empty = the manifest's default.
struct PlanBinding {
  std::string representation;  ///< "" for a number
  std::string field;
  std::optional<double> number;  ///< a number: a SimpleRepresentation "<instance>/<param>"
};

struct PlanInstance {
  enum class Role : uint8_t { Mission, Pseudo, WhileEnsure, Cancel, Supporting, Default };
  std::string id;
  std::string behaviour;  ///< the type (sstar::Start, sstar::End, sstar::WhileEnsure, ...)
  Role role = Role::Mission;
  std::vector<std::optional<PlanBinding>> arguments;  ///< per manifest parameter
  std::optional<bool> reactive;
  std::optional<sstar::StartMode> start_mode;  ///< empty: the manifest's (network files set it)
  std::optional<double> period;  ///< seconds
  std::vector<std::string> incompatible_types;
  std::vector<std::string> incompatible_instances;
  /// The while-ensure predicate; shared with the graph's ensure clause.
  std::shared_ptr<const ir::Expr> predicate;
  std::string label;
  ir::NodeId node = ir::kNoNode;  ///< the graph node it comes from
};
const char* roleName(PlanInstance::Role r);

/// Instance indices (of NetworkPlan::instances): the interface of a
/// std::vector<uint32_t> that a rule's lists need, with room for four in
/// place. Almost every rule has one source and one target, and a plan of a
/// million rules (and the planner's lists while it makes them) would
/// otherwise be millions of small allocations.
class IndexList {
 public:
  using value_type = uint32_t;
  using size_type = size_t;
  using iterator = uint32_t*;
  using const_iterator = const uint32_t*;

  IndexList() noexcept {}  // user-provided: a const IndexList may be default-initialised
  IndexList(std::initializer_list<uint32_t> values) { assign(values.begin(), values.end()); }
  IndexList(const std::vector<uint32_t>& values) { assign(values.data(), values.data() + values.size()); }
  IndexList(const IndexList& o) { assign(o.begin(), o.end()); }
  IndexList(IndexList&& o) noexcept { take(o); }
  IndexList& operator=(const IndexList& o) {
    if (this != &o) assign(o.begin(), o.end());
    return *this;
  }
  IndexList& operator=(IndexList&& o) noexcept {
    if (this != &o) {
      release();
      take(o);
    }
    return *this;
  }
  IndexList& operator=(std::initializer_list<uint32_t> values) {
    assign(values.begin(), values.end());
    return *this;
  }
  ~IndexList() { release(); }

  uint32_t* data() { return capacity_ > kInline ? heap_ : inline_; }
  const uint32_t* data() const { return capacity_ > kInline ? heap_ : inline_; }
  iterator begin() { return data(); }
  iterator end() { return data() + size_; }
  const_iterator begin() const { return data(); }
  const_iterator end() const { return data() + size_; }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  uint32_t& operator[](size_t i) { return data()[i]; }
  uint32_t operator[](size_t i) const { return data()[i]; }
  uint32_t front() const { return data()[0]; }
  uint32_t back() const { return data()[size_ - 1]; }

  void clear() { size_ = 0; }
  void reserve(size_t n) {
    if (n > capacity_) grow(n);
  }
  void push_back(uint32_t v) {
    if (size_ == capacity_) grow(size_t{capacity_} * 2);
    data()[size_++] = v;
  }
  /// Inserts [first, last) before `at`; the iterators must not point into
  /// this list.
  template <class It>
  iterator insert(const_iterator at, It first, It last) {
    const size_t k = static_cast<size_t>(at - begin());
    const size_t n = static_cast<size_t>(std::distance(first, last));
    reserve(size_ + n);
    uint32_t* d = data();
    std::copy_backward(d + k, d + size_, d + size_ + n);
    std::copy(first, last, d + k);
    size_ += static_cast<uint32_t>(n);
    return d + k;
  }
  iterator erase(const_iterator first, const_iterator last) {
    uint32_t* d = data();
    uint32_t* f = d + (first - d);
    uint32_t* rest = std::copy(d + (last - d), d + size_, f);
    size_ = static_cast<uint32_t>(rest - d);
    return f;
  }
  friend bool operator==(const IndexList& a, const IndexList& b) {
    return a.size_ == b.size_ && std::equal(a.begin(), a.end(), b.begin());
  }
  friend bool operator!=(const IndexList& a, const IndexList& b) { return !(a == b); }

 private:
  static constexpr uint32_t kInline = 4;
  template <class It>
  void assign(It first, It last) {
    clear();
    reserve(static_cast<size_t>(std::distance(first, last)));
    for (; first != last; ++first) data()[size_++] = *first;
  }
  void grow(size_t n) {
    const size_t capacity = std::max<size_t>(n, kInline * 2);
    auto* to = new uint32_t[capacity];
    std::copy(begin(), end(), to);
    release();
    heap_ = to;
    capacity_ = static_cast<uint32_t>(capacity);
  }
  void release() {
    if (capacity_ > kInline) delete[] heap_;
    capacity_ = kInline;
  }
  /// Takes o's elements (this holds none); o is left empty.
  void take(IndexList& o) {
    size_ = o.size_;
    capacity_ = o.capacity_;
    if (o.capacity_ > kInline) {
      heap_ = o.heap_;
    } else {
      std::copy(o.inline_, o.inline_ + o.size_, inline_);
    }
    o.size_ = 0;
    o.capacity_ = kInline;
  }
  uint32_t size_ = 0;
  uint32_t capacity_ = kInline;
  union {
    uint32_t inline_[kInline];
    uint32_t* heap_;
  };
};

/// A temporal rule between the plan's instances, which it names by their
/// index in NetworkPlan::instances (a big plan has millions of rules: ids as
/// strings in each would be most of its size and of the time to build it).
struct PlanRule {
  IndexList sources;
  sstar::RuleEvent event = sstar::RuleEvent::Ended;
  sstar::RuleAction action = sstar::RuleAction::Activate;
  IndexList targets;
  double delay = 0;  ///< seconds
  sstar::RuleGuard guard = sstar::RuleGuard::Always;
  IndexList unless_activated;
  std::string description;
};

struct NetworkPlan {
  std::vector<PlanInstance> instances;  ///< in creation order
  std::vector<PlanRule> rules;
  /// Representations the plan binds by name; they must exist in the network
  /// (numbers are created by it). Sorted.
  std::vector<std::string> representations;
  std::string mission_start, mission_end;  ///< ids of the mission's Start and End
  size_t removed_pseudo = 0;               ///< by the optimisation
  const PlanInstance* find(const std::string& id) const;
  /// The index of the instance with that id in `instances`, or -1.
  long indexOf(const std::string& id) const;
};

struct PlanOptions {
  /// Remove the Start/End pseudo-behaviours where the ordering allows (5.2.2).
  bool optimise = false;
  /// Add the supporting reactive behaviours (5.3).
  bool supporting = true;
  /// The robot's sensors and actuators; empty = the catalog's representations
  /// with the sensor or actuator role.
  std::vector<std::string> sensors_and_actuators;
  /// Overrides the catalog's default behaviour ("-" = none).
  std::string default_behaviour;
  /// Supporting behaviour types already running in the target network (the
  /// executive keeps them across missions): not added again.
  std::vector<std::string> present;
};

/// The plan for `graph`, whose behaviours are in `catalog`.
NetworkPlan planNetwork(const ir::Graph& graph, const Catalog& catalog,
                        const PlanOptions& options = {});

/// Removes the Start/End pseudo-behaviours that only relay one activation
/// (5.2.2), rewiring the rules through them; returns how many it removed.
size_t removePseudoBehaviours(NetworkPlan& plan);

/// What instantiate() made.
struct Instantiated {
  std::vector<sstar::BehaviourInstance*> instances;  ///< in plan order
  sstar::BehaviourInstance* start = nullptr;         ///< activate it to run the mission
  sstar::BehaviourInstance* end = nullptr;           ///< ends when the mission has
  sstar::BehaviourInstance* find(const std::string& id) const;
};

/// Creates the plan's instances and rules in `net`. Throws sstar::ConfigError
/// (naming the instance or representation) when the network lacks a
/// representation the plan binds or a behaviour type.
/// The instances go into `group` (0: the network's own; the executive gives
/// each mission a group of its own, removed when the mission is replaced).
Instantiated instantiate(const NetworkPlan& plan, sstar::Network& net, sstar::GroupId group = 0);
/// The same for a plan that is not needed afterwards: its instances' ids,
/// labels and lists are moved into the network instead of copied. The plan
/// is left valid but with those strings and lists unspecified.
Instantiated instantiate(NetworkPlan&& plan, sstar::Network& net, sstar::GroupId group = 0);

/// The while-ensure predicate `e` over the network's representations (the
/// core's predicate tree). Throws sstar::ConfigError, naming `who`, if it
/// reads a representation the network lacks.
sstar::PredicatePtr toPredicate(const ir::Expr& e, sstar::Network& net, const std::string& who);

/// The network in the thesis's figure-13 style: behaviours (hexagons),
/// representations (boxes), status representations, trigger arrows (bold),
/// reads and writes (thin), inhibitions (dashed), temporal rules (labelled).
void writeNetworkDot(std::ostream& os, const NetworkPlan& plan, const Catalog& catalog);

}  // namespace sstar::mission
