#include "sstar_core/network.h"

#include <algorithm>
#include <limits>
#include <new>
#include <sstream>
#include <typeinfo>
#include <unordered_set>

#include "runtime.h"

namespace sstar {
namespace detail {

std::string_view Runtime::InstanceId::operator()(const BehaviourInstance* i) const {
  return i->id();
}

// --- Executor -------------------------------------------------------------

namespace {
thread_local Executor* tls_executor = nullptr;
thread_local Task* tls_next = nullptr;
thread_local bool tls_in_cycle = false;
}  // namespace

Executor::Executor(unsigned workers, IdleMonitor& idle, std::atomic<uint64_t>& errors)
    : idle_(idle), errors_(errors) {
  if (workers == 0) workers = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 0; i < workers; ++i) threads_.emplace_back([this] { loop(); });
}

Executor::~Executor() { shutdown(); }

void Executor::shutdown() {
  {
    std::lock_guard<std::mutex> lock(lock_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) {
    if (t.joinable() && t.get_id() != std::this_thread::get_id()) t.join();
  }
}

void Executor::setInCycle(bool in_cycle) { tls_in_cycle = in_cycle; }

void Executor::submit(Task* task) {
  if (tls_executor == this && !tls_in_cycle && tls_next == nullptr) {
    outstanding_.fetch_add(1, std::memory_order_seq_cst);
    tls_next = task;  // runs next on this worker; nobody needs waking
    return;
  }
  bool wake;
  {
    std::lock_guard<std::mutex> lock(lock_);
    if (stop_) return;  // shutting down: the network is going away
    outstanding_.fetch_add(1, std::memory_order_seq_cst);
    task->next_task = nullptr;
    if (tail_ != nullptr) {
      tail_->next_task = task;
    } else {
      head_ = task;
    }
    tail_ = task;
    wake = sleeping_ > 0;
  }
  if (wake) cv_.notify_one();
}

void Executor::loop() {
  tls_executor = this;
  for (;;) {
    Task* task = tls_next;
    if (task != nullptr) {
      tls_next = nullptr;
    } else {
      std::unique_lock<std::mutex> lock(lock_);
      while (head_ == nullptr && !stop_) {
        ++sleeping_;
        cv_.wait(lock);
        --sleeping_;
      }
      if (stop_) break;
      task = head_;
      head_ = task->next_task;
      if (head_ == nullptr) tail_ = nullptr;
    }
    try {
      task->run();
    } catch (...) {
      errors_.fetch_add(
          1);  // pure-behaviour code is guarded in the task; this is the runtime's own (bad_alloc)
    }
    // seq_cst pairs with the idle monitor's waiter count: no lost wake-up.
    if (outstanding_.fetch_sub(1, std::memory_order_seq_cst) == 1) idle_.notify();
  }
  tls_executor = nullptr;
}

// --- TimerService ---------------------------------------------------------

TimerService::TimerService(Clock& clock, IdleMonitor& idle, std::atomic<uint64_t>& errors)
    : clock_(clock), idle_(idle), errors_(errors) {
  if (clock_.external()) {
    listener_ = clock_.addListener([this](Time) {
      std::lock_guard<std::mutex> lock(lock_);
      cv_.notify_one();
    });
  }
  thread_ = std::thread([this] { loop(); });
}

TimerService::~TimerService() { shutdown(); }

void TimerService::shutdown() {
  if (listener_ != 0) {
    clock_.removeListener(listener_);  // waits for a notification in progress
    listener_ = 0;
  }
  {
    std::lock_guard<std::mutex> lock(lock_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void TimerService::at(Time deadline, Callback cb, GroupId group) {
  {
    std::lock_guard<std::mutex> lock(lock_);
    if (stop_ || cancelledLocked(group)) return;
    heap_.push_back(Entry{deadline, ++seq_, group, std::move(cb)});
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  }
  cv_.notify_one();
}

void TimerService::cancel(GroupId group) {
  std::vector<Entry> dropped;  // destroyed after the lock (nothing user-made, but no need)
  std::unique_lock<std::mutex> lock(lock_);
  cancelled_.push_back(group);
  auto mine = [group](const Entry& e) { return e.group == group; };
  auto kept =
      std::stable_partition(heap_.begin(), heap_.end(), [&](const Entry& e) { return !mine(e); });
  if (kept != heap_.end()) {
    dropped.assign(std::make_move_iterator(kept), std::make_move_iterator(heap_.end()));
    heap_.erase(kept, heap_.end());
    std::make_heap(heap_.begin(), heap_.end(), std::greater<>());
  }
  for (Entry& e : batch_) {
    if (mine(e)) e.cb = nullptr;  // due, not fired yet: the loop skips it
  }
  ++cancelling_;
  done_cv_.wait(lock, [&] { return running_ != static_cast<int64_t>(group); });
  --cancelling_;
}

void TimerService::forget(GroupId group) {
  std::lock_guard<std::mutex> lock(lock_);
  cancelled_.erase(std::remove(cancelled_.begin(), cancelled_.end(), group), cancelled_.end());
}

bool TimerService::quiet(Time now) {
  std::lock_guard<std::mutex> lock(lock_);
  return firing_ == 0 && (heap_.empty() || heap_.front().deadline > now);
}

std::optional<Time> TimerService::nextDeadline() {
  std::lock_guard<std::mutex> lock(lock_);
  if (heap_.empty()) return std::nullopt;
  return heap_.front().deadline;
}

void TimerService::loop() {
  std::unique_lock<std::mutex> lock(lock_);
  while (!stop_) {
    if (heap_.empty()) {
      cv_.wait(lock);
      continue;
    }
    Time now = clock_.now();
    Time deadline = heap_.front().deadline;
    if (deadline <= now) {
      batch_.clear();
      while (!heap_.empty() && heap_.front().deadline <= now) {
        std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
        batch_.push_back(std::move(heap_.back()));
        heap_.pop_back();
      }
      ++firing_;
      // One by one, each with the lock released: cancel() may drop the
      // rest of a group's batch meanwhile, and waits for the one running.
      for (size_t i = 0; i < batch_.size(); ++i) {
        if (!batch_[i].cb) continue;
        Callback cb = std::move(batch_[i].cb);
        batch_[i].cb = nullptr;
        const Time due = batch_[i].deadline;
        running_ = batch_[i].group;
        lock.unlock();
        try {
          cb(due);
        } catch (...) {
          errors_.fetch_add(1);
        }
        cb = nullptr;
        lock.lock();
        running_ = -1;
        if (cancelling_ > 0) done_cv_.notify_all();
      }
      batch_.clear();
      --firing_;
      lock.unlock();
      idle_.notify();
      lock.lock();
      continue;
    }
    if (clock_.external()) {
      cv_.wait(lock);  // woken when the clock moves or a timer is added
    } else {
      cv_.wait_for(lock, deadline - now);
    }
  }
}

// --- Daemons and rules ----------------------------------------------------

void Daemon::onChange(const ChangeEvent&) {
  if (!gate_->enter()) return;  // the network is going, or the instance's group
  GateEntry entered{*gate_};
  inst_.onTrigger(slot_);
}

void DaemonGate::close() {
  open.store(false, std::memory_order_seq_cst);
  while (in_flight.load(std::memory_order_seq_cst) != 0) std::this_thread::yield();
}

size_t RuleState::extraBytes(const TemporalRule& rule) {
  static_assert(alignof(RuleWatcher) <= alignof(RuleState) &&
                    sizeof(RuleState) % alignof(RuleWatcher) == 0 &&
                    sizeof(RuleWatcher) % alignof(BehaviourInstance*) == 0,
                "the parts follow the state unpadded");
  return rule.sources.size() * sizeof(RuleWatcher) +
         (rule.sources.size() + rule.targets.size() + rule.unless_activated.size()) *
             sizeof(BehaviourInstance*) +
         rule.description.size();
}

RuleState::RuleState(RuleStore& store, const TemporalRule& rule)
    : store_(store),
      delay_(rule.delay),
      n_sources_(static_cast<uint32_t>(rule.sources.size())),
      n_targets_(static_cast<uint32_t>(rule.targets.size())),
      n_unless_(static_cast<uint32_t>(rule.unless_activated.size())),
      n_description_(static_cast<uint32_t>(rule.description.size())),
      event_(rule.event),
      action_(rule.action),
      guard_(rule.guard) {
  RuleWatcher* w = watchers();
  for (size_t i = 0; i < n_sources_; ++i) new (w + i) RuleWatcher(this, i);
  BehaviourInstance** at = sourcesAt();
  at = std::copy(rule.sources.begin(), rule.sources.end(), at);
  at = std::copy(rule.targets.begin(), rule.targets.end(), at);
  at = std::copy(rule.unless_activated.begin(), rule.unless_activated.end(), at);
  std::copy(rule.description.begin(), rule.description.end(), reinterpret_cast<char*>(at));
}

RuleState::~RuleState() {
  for (size_t i = 0; i < n_sources_; ++i) watchers()[i].~RuleWatcher();
}

void RuleWatcher::onChange(const ChangeEvent& ev) {
  if (ev.transition == nullptr) return;
  // The store outlives this call (the caller's snapshot holds it); the
  // instances the rule names may not once its group is removed: the gate
  // is checked before anything else.
  RuleStore& store = rule_->store();
  if (!store.removable) {
    rule_->onSourceEvent(index_, *ev.transition, ev.stamp);
    return;
  }
  if (!store.gate.enter()) return;  // disarmed by removeGroup
  GateEntry entered{store.gate};
  rule_->onSourceEvent(index_, *ev.transition, ev.stamp);
}

void RuleState::onSourceEvent(size_t index, const StatusTransition& tr, Time t) {
  bool match = false;
  switch (event_) {
    case RuleEvent::Started:
      match = tr.started;
      break;
    case RuleEvent::Ended:
      match = tr.ended;
      break;
    case RuleEvent::Succeeded:
      match = tr.ended && tr.status.lifecycle == BehaviourState::Succeeded;
      break;
    case RuleEvent::Failed:
      match = tr.ended && tr.status.lifecycle == BehaviourState::Failed;
      break;
  }
  if (!match) return;
  bool complete = false;
  {
    std::lock_guard<std::mutex> lock(lock_);
    RuleWatcher* w = watchers();
    if (!w[index].seen_) {
      w[index].seen_ = true;
      ++count_;
    }
    if (count_ == n_sources_) {
      for (size_t i = 0; i < n_sources_; ++i) w[i].seen_ = false;
      count_ = 0;
      complete = true;
    }
  }
  if (complete) fire(t);
}

bool RuleState::cancelled() const {
  for (const BehaviourInstance* u : unlessActivated()) {
    if (u->status().activations > 0) return true;
  }
  return false;
}

void RuleState::fire(Time t) {
  if (cancelled()) return;
  switch (action_) {
    case RuleAction::Activate:
      if (delay_.count() > 0) {
        store_.rt.timers().at(
            t + delay_,
            [this](Time deadline) {
              // removeGroup cancels the group's timers after closing the
              // gate: until then a timer that is due checks it.
              if (!store_.gate.enter()) return;
              GateEntry entered{store_.gate};
              if (cancelled()) return;  // the group was stopped during the delay
              Time now = std::max(deadline, store_.rt.clock().now());
              for (BehaviourInstance* target : targets()) target->activate(now);
            },
            store_.group);
      } else {
        for (BehaviourInstance* target : targets()) target->activate(t);
      }
      break;
    case RuleAction::Stop:
      for (BehaviourInstance* target : targets()) target->end(t, BehaviourState::Succeeded, true);
      break;
    case RuleAction::Violation:
      for (BehaviourInstance* target : targets()) {
        BehaviourStatus s = target->status();
        bool holds = guard_ == RuleGuard::Always || (guard_ == RuleGuard::NotEnded && !s.ended()) ||
                     (guard_ == RuleGuard::NotStarted && !s.started());
        if (!holds) continue;
        ExceptionRecord rec;
        rec.stamp = t;
        rec.kind = ExceptionKind::TemporalViolation;
        rec.source = target->id();
        rec.what = std::string(description());
        std::string sources;
        for (const auto* src : this->sources()) sources += (sources.empty() ? "" : ",") + src->id();
        rec.values = {{"sources", Value(sources)}, {"target_state", Value(stateName(s.state()))}};
        store_.rt.raise(std::move(rec), "sstar/temporal");
      }
      break;
  }
}

// --- Runtime --------------------------------------------------------------

Runtime::Runtime(NetworkOptions options) : options_(std::move(options)) {
  clock_ = options_.clock ? options_.clock : std::make_shared<SteadyClock>();
  registry_ = options_.registry != nullptr ? options_.registry : &BehaviourRegistry::global();
  exceptions_ = std::make_shared<ExceptionQueue>("sstar/exceptions", options_.exception_capacity);
  exceptions_->setObserver([this](const ExceptionRecord& rec) { traceException(rec); });
  reps_.insert(exceptions_);
  auto own = std::make_unique<Group>(*this, 0);
  group0_ = own.get();
  groups_.emplace(0, std::move(own));
  executor_ = std::make_unique<Executor>(options_.workers, idle_, internal_errors_);
  timers_ = std::make_unique<TimerService>(*clock_, idle_, internal_errors_);
}

Runtime::~Runtime() {
  // 1. No more triggers from representations that outlive the network.
  for (auto& entry : groups_) entry.second->daemons->close();
  // 2. Stop the timer thread, then the workers (a timer callback may still
  //    submit; a finishing task may still add a timer: both are no-ops once
  //    stopped, and both objects stay alive until every thread has joined).
  timers_->shutdown();
  executor_->shutdown();
  // Detach the daemons from representations that may outlive the network.
  std::vector<BehaviourInstance*> all;
  for (auto& entry : groups_) {
    const auto& items = entry.second->instances.items();
    all.insert(all.end(), items.begin(), items.end());
  }
  detachDaemons(all);
  // 3. The instances (before reps_ and the tables).
  groups_.clear();
  group0_ = nullptr;
}

void Runtime::detachDaemons(const std::vector<BehaviourInstance*>& instances) {
  // One pass per representation (removing them one by one would cost
  // O(watchers) each).
  std::map<Representation*, std::unordered_set<const Watcher*>> daemons;
  for (BehaviourInstance* inst : instances) {
    for (size_t i = 0, d = 0; i < inst->manifest_.inputs.size() && d < inst->daemons_.size(); ++i) {
      if (inst->manifest_.inputs[i].trigger)
        daemons[inst->inputs_[i].rep.get()].insert(inst->daemons_[d++].get());
    }
    inst->daemons_.clear();
  }
  for (auto& entry : daemons) {
    const auto& set = entry.second;  // not a structured binding: C++17 lambdas cannot capture one
    entry.first->removeWatchersIf([&set](const Watcher* w) { return set.count(w) != 0; });
  }
}

void Runtime::traceTransition(const BehaviourInstance& inst, const StatusTransition& tr, Time t) {
  transitions_.fetch_add(1, std::memory_order_relaxed);
  if (options_.trace == nullptr) return;
  std::lock_guard<std::mutex> lock(trace_lock_);
  TraceEvent ev;
  ev.seq = ++trace_seq_;
  ev.kind = TraceEvent::Kind::Transition;
  ev.time = t;
  ev.instance = &inst.id();
  ev.behaviour = &inst.behaviour();
  ev.from = tr.from;
  ev.to = tr.to;
  ev.inhibitions = tr.status.inhibitions;
  try {
    options_.trace->record(ev);
  } catch (...) {
    internal_errors_.fetch_add(1);  // the event is lost: its seq leaves a gap
  }
}

void Runtime::traceException(const ExceptionRecord& rec) {
  if (options_.trace == nullptr) return;
  std::lock_guard<std::mutex> lock(trace_lock_);
  TraceEvent ev;
  ev.seq = ++trace_seq_;
  ev.kind = TraceEvent::Kind::Exception;
  ev.time = rec.stamp;
  ev.exception = &rec;
  try {
    options_.trace->record(ev);
  } catch (...) {
    internal_errors_.fetch_add(1);
  }
}

void Runtime::raise(ExceptionRecord rec, std::string_view writer) {
  exceptions_->push(std::move(rec), writer);
}

std::vector<BehaviourInstance*> Runtime::resolve(const std::vector<std::string>& types,
                                                 const std::vector<std::string>& ids) {
  std::vector<BehaviourInstance*> out;
  std::shared_lock<std::shared_mutex> lock(structure_lock_);
  for (const auto& t : types) {
    auto it = by_type_.find(t);
    if (it != by_type_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
  }
  for (const auto& id : ids) {
    if (BehaviourInstance* const* i = by_id_.find(id)) out.push_back(*i);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace detail

// --- Network --------------------------------------------------------------

Network::Network(NetworkOptions options)
    : rt_(std::make_unique<detail::Runtime>(std::move(options))) {
  rt_->network_ = this;
}

Network::~Network() = default;

void Network::addRepresentation(std::shared_ptr<Representation> rep) {
  if (!rep) throw ConfigError("addRepresentation: null representation");
  std::unique_lock<std::shared_mutex> lock(rt_->structure_lock_);
  if (!rt_->reps_.insert(rep))
    throw ConfigError("representation '" + rep->name() + "' already exists in the network");
}

void Network::reserve(size_t instances, size_t rules) { reserve(instances, rules, 0); }

void Network::reserve(size_t instances, size_t rules, GroupId group) {
  std::shared_ptr<detail::RuleStore> store;
  {
    std::unique_lock<std::shared_mutex> lock(rt_->structure_lock_);
    detail::Group* g = rt_->groupLocked(group);
    if (g == nullptr) throw ConfigError("reserve: no group " + std::to_string(group));
    rt_->by_id_.reserve(rt_->by_id_.size() + instances);
    g->instances.reserve(g->instances.size() + instances);
    // Most instances of a compiled mission bind a number of their own.
    rt_->reps_.reserve(rt_->reps_.size() + instances);
    store = g->rules;
  }
  std::lock_guard<std::mutex> lock(store->lock);
  store->rules.reserve(store->rules.size() + rules);
}

std::shared_ptr<SimpleRepresentation> Network::addNumber(std::string name, double value) {
  auto rep = std::make_shared<SimpleRepresentation>(std::move(name), value);
  addRepresentation(rep);
  return rep;
}

std::shared_ptr<Representation> Network::representation(const std::string& name) const {
  std::shared_lock<std::shared_mutex> lock(rt_->structure_lock_);
  const auto* r = rt_->reps_.find(name);
  return r == nullptr ? nullptr : *r;
}

std::vector<std::shared_ptr<Representation>> Network::representations() const {
  std::shared_lock<std::shared_mutex> lock(rt_->structure_lock_);
  std::vector<std::pair<std::string_view, std::shared_ptr<Representation>>> named;
  named.reserve(rt_->reps_.size());
  rt_->reps_.forEach(
      [&](const std::shared_ptr<Representation>& r) { named.emplace_back(r->name(), r); });
  std::sort(named.begin(), named.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::shared_ptr<Representation>> out;
  out.reserve(named.size());
  for (auto& n : named) out.push_back(std::move(n.second));
  return out;
}

namespace {
[[noreturn]] __attribute__((noinline, cold)) void foreignInstance(const TemporalRule& rule,
                                                                  int what) {
  static const char* const kWhat[] = {"a source", "a target", "an unless_activated instance"};
  throw ConfigError("temporal rule '" + rule.description + "': " + kWhat[what] +
                    " is not in this network");
}

[[noreturn]] __attribute__((noinline, cold)) void mixedGroups(const TemporalRule& rule, GroupId a,
                                                              GroupId b) {
  throw ConfigError("temporal rule '" + rule.description + "': its instances are in groups " +
                    std::to_string(a) + " and " + std::to_string(b) +
                    " (a rule's instances must be in one group, or in it and group 0)");
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

BehaviourInstance& Network::addInstance(const std::string& behaviour, InstanceConfig&& config) {
  return rt_->addInstance(behaviour, config, &config);
}

BehaviourInstance& Network::addInstance(const std::string& behaviour,
                                        const InstanceConfig& config) {
  return rt_->addInstance(behaviour, config, nullptr);
}

void Network::expectInstance(std::string_view id) const noexcept {
  rt_->by_id_.prefetch(rt_->by_id_.hash(id));
}

void Network::expectRule(BehaviourInstance* const* sources, size_t n_sources,
                         BehaviourInstance* const* others, size_t n_others) const noexcept {
  for (size_t i = 0; i < n_sources; ++i) {
    if (sources[i] == nullptr) continue;
    __builtin_prefetch(&sources[i]->group_);
    sources[i]->status_.prefetchWatchers();
  }
  for (size_t i = 0; i < n_others; ++i) {
    if (others[i] != nullptr) __builtin_prefetch(&others[i]->group_);
  }
}

namespace detail {

BehaviourInstance& Runtime::addInstance(const std::string& behaviour, const InstanceConfig& cfg,
                                        InstanceConfig* movable) {
  const BehaviourRegistry::Entry* entry = registry_->find(behaviour);
  if (entry == nullptr) {
    throw ConfigError("unknown behaviour '" + behaviour +
                      "' (registered: " + joinNames(registry_->names()) + ")");
  }
  if (cfg.id.empty()) {
    // The factory sees the default id: a config of its own that has it.
    InstanceConfig named;
    if (movable != nullptr) {
      named = std::move(*movable);
    } else {
      named = cfg;
    }
    {
      std::unique_lock<std::shared_mutex> lock(structure_lock_);
      named.id = behaviour + "#" + std::to_string(++type_counter_[behaviour]);
    }
    return addInstance(behaviour, named, &named);
  }
  const BehaviourManifest& m = entry->manifest;
  const std::string& id = cfg.id;
  // For the lookup and the insert below; the slot is asked for now, so that
  // the checks and the number representations are made while it comes.
  const uint64_t id_hash = by_id_.hash(id);
  by_id_.prefetch(id_hash);
  // Only for messages: made when one is thrown.
  auto where = [&] { return "instance '" + id + "' of " + behaviour; };
  if (cfg.arguments.size() > m.params.size() || cfg.numbers.size() > m.params.size()) {
    throw ConfigError(where() + ": " +
                      std::to_string(std::max(cfg.arguments.size(), cfg.numbers.size())) +
                      " arguments given, the behaviour takes " + std::to_string(m.params.size()));
  }

  std::vector<Binding> inputs(m.inputs.size());
  std::vector<Binding> outputs(m.outputs.size());
  // Declared before the structure lock below: destroyed after it is released.
  SmallVector<std::shared_ptr<Representation>, 4> numbers;
  auto lookup = [&](const SlotSpec& slot, const char* kind) {
    std::shared_ptr<Representation> rep;
    {
      std::shared_lock<std::shared_mutex> lock(structure_lock_);
      if (const auto* r = reps_.find(slot.default_rep)) rep = *r;
    }
    if (!rep)
      throw ConfigError(where() + ": the default of " + kind + " '" + slot.name +
                        "' names representation '" + slot.default_rep +
                        "', which the network does not have");
    return rep;
  };
  for (size_t i = 0; i < m.inputs.size(); ++i) {
    if (!m.inputs[i].default_rep.empty()) inputs[i].rep = lookup(m.inputs[i], "input");
  }
  for (size_t i = 0; i < m.outputs.size(); ++i) {
    if (!m.outputs[i].default_rep.empty()) outputs[i].rep = lookup(m.outputs[i], "output");
  }
  for (size_t i = 0; i < m.params.size(); ++i) {
    const ParamSpec& p = m.params[i];
    int slot = m.inputIndex(p.slot);
    // Read in place (copying a binding copies a shared_ptr and a string).
    const std::optional<Binding>* arg = i < cfg.arguments.size() ? &cfg.arguments[i] : nullptr;
    std::optional<double> number = i < cfg.numbers.size() ? cfg.numbers[i] : std::nullopt;
    if (arg != nullptr && arg->has_value()) {
      if (!(*arg)->rep)
        throw ConfigError(where() + ": argument " + std::to_string(i + 1) + " ('" + p.name +
                          "') is bound to nothing");
      inputs[slot] = **arg;
    } else if (number || (!inputs[slot].rep && p.default_number)) {
      // Added to the network only once every check has passed.
      auto rep = std::make_shared<OwnNumber>(joined(id, ".", p.name),
                                             number ? *number : *p.default_number);
      numbers.push_back(rep);
      inputs[slot] = Binding{rep, ""};
    }
  }
  for (const auto& [slot_name, binding] : cfg.slots) {
    int in = m.inputIndex(slot_name);
    int out = m.outputIndex(slot_name);
    if (in < 0 && out < 0) throw ConfigError(where() + ": no slot named '" + slot_name + "'");
    if (!binding.rep) throw ConfigError(where() + ": slot '" + slot_name + "' is bound to nothing");
    if (in >= 0) inputs[in] = binding;
    if (out >= 0) outputs[out] = binding;
  }
  auto check = [&](const SlotSpec& spec, const Binding& b, const char* kind) {
    if (!b.rep) {
      throw ConfigError(where() + ": " + kind + " '" + spec.name +
                        "' is not bound (pass an argument or give the manifest a default)");
    }
    if (!spec.type.empty() && spec.type != b.rep->type()) {
      throw ConfigError(where() + ": " + kind + " '" + spec.name +
                        "' needs a representation of type '" + spec.type + "', but '" +
                        b.rep->name() + "' is a '" + b.rep->type() + "'");
    }
    if (!b.field.empty() && !b.rep->hasField(b.field)) {
      throw ConfigError(where() + ": representation '" + b.rep->name() + "' has no field '" +
                        b.field + "' (fields: " + joinNames(b.rep->fieldNames()) + ")");
    }
  };
  for (size_t i = 0; i < m.inputs.size(); ++i) check(m.inputs[i], inputs[i], "input");
  for (size_t i = 0; i < m.outputs.size(); ++i) check(m.outputs[i], outputs[i], "output");
  if (cfg.reactive.value_or(m.reactive) &&
      cfg.start_mode.value_or(m.start_mode) == StartMode::Immediate &&
      m.termination == Termination::Terminating) {
    throw ConfigError(
        where() +
        ": a reactive, terminating behaviour must start on a trigger (StartMode::OnTrigger), "
        "or it would restart the moment it ends");
  }

  if (m.instant && cfg.reactive.value_or(false)) {
    throw ConfigError(where() +
                      ": a pseudo-behaviour ends the instant it starts and cannot be reactive");
  }
  if (cfg.period && (cfg.period->count() <= 0 || *cfg.period > seconds(kMaxDelaySeconds))) {
    throw ConfigError(where() + ": the period must be positive and at most 1e6 s");
  }
  // The numbers' slots too, for their inserts after the factory has run.
  SmallVector<uint64_t, 4> number_hashes;
  for (size_t k = 0; k < numbers.size(); ++k) {
    const uint64_t h = reps_.hash(numbers[k]->name());
    reps_.prefetch(h);
    number_hashes.push_back(h);
  }
  auto no_group = [&] {
    throw ConfigError(where() + ": no group " + std::to_string(cfg.group) +
                      " (unknown, or removed or being removed)");
  };
  {
    std::shared_lock<std::shared_mutex> lock(structure_lock_);
    if (by_id_.find(id, id_hash) != nullptr)
      throw ConfigError("an instance with id '" + id + "' already exists");
    if (groupLocked(cfg.group) == nullptr) no_group();
  }

  // Declared before the structure lock: a pure behaviour (user code) is
  // never destroyed under it, even when adding fails.
  std::unique_ptr<PureBehaviour> pure = entry->factory(cfg);
  if (!pure) throw ConfigError(where() + ": the behaviour's factory returned nothing");
  std::unique_lock<std::shared_mutex> lock(structure_lock_);
  Group* group = groupLocked(cfg.group);
  if (group == nullptr) no_group();
  if (group->removable) recent_group_ = group;
  // The id (and, from a movable config, the label and incompatible lists)
  // moves into the instance (the factory has seen them): from here on it is
  // inst->id().
  BehaviourInstance* inst =
      group->instances.emplace(0, *this, *group, m, takeOrCopy(movable, &InstanceConfig::id, cfg),
                               std::move(inputs), std::move(outputs), cfg, movable);
  inst->pure_ = std::move(pure);
  // Taken out again, with everything inserted for it, if a later insert
  // fails: nothing of the instance stays when it throws.
  auto fail = [&](std::string message) {
    pure = std::move(inst->pure_);
    group->instances.destroyLast(inst, 0);
    throw ConfigError(message);
  };
  // Keyed by the instance's own id.
  if (!by_id_.insert(inst, id_hash))
    fail("an instance with id '" + inst->id() + "' already exists");
  for (size_t k = 0; k < numbers.size(); ++k) {
    if (reps_.insert(numbers[k], number_hashes[k])) continue;
    for (size_t j = 0; j < k; ++j) reps_.erase(numbers[j]->name());
    by_id_.erase(inst->id());
    fail("instance '" + inst->id() + "' of " + behaviour + ": representation '" +
         numbers[k]->name() + "' already exists");
  }
  std::vector<BehaviourInstance*>* list = recent_manifest_ == &m ? recent_list_ : nullptr;
  if (list == nullptr) {
    auto known = by_manifest_.find(&m);
    if (known == by_manifest_.end()) known = by_manifest_.emplace(&m, &by_type_[behaviour]).first;
    list = known->second;
    recent_manifest_ = &m;
    recent_list_ = list;
  }
  list->push_back(inst);
  lock.unlock();
  // Read after the insert: an inhibitor that resolved its targets before
  // the insert has counted itself already (sendInhibitions), and one that
  // resolves them after finds the instance (the duplicate is skipped).
  if (holder_count_.load() > 0) inheritInhibitions(*inst);
  inst->attachDaemons();
  return *inst;
}

void Runtime::inheritInhibitions(BehaviourInstance& inst) {
  DispatchScope deliver_after_unlock;  // declared first: ends after the lock is released
  std::lock_guard<std::mutex> guard(inhibition_lock_);
  const Time now = clock().now();
  auto names = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  for (const auto& [holder, epoch] : holders_) {
    if (holder == &inst || holder->group_->closing.load(std::memory_order_relaxed)) continue;
    if (!names(holder->incompatible_types_, inst.manifest_.name) &&
        !names(holder->incompatible_instances_, inst.id_))
      continue;
    auto& held = holder->held_;
    const std::pair<BehaviourInstance*, uint32_t> record(&inst, epoch);
    if (std::find(held.begin(), held.end(), record) != held.end()) continue;
    held.push_back(record);
    inst.changeInhibition(+1, now);
  }
}

}  // namespace detail

BehaviourInstance* Network::instance(const std::string& id) const {
  std::shared_lock<std::shared_mutex> lock(rt_->structure_lock_);
  BehaviourInstance* const* i = rt_->by_id_.find(id);
  return i == nullptr ? nullptr : *i;
}

std::vector<BehaviourInstance*> Network::instances() const {
  std::shared_lock<std::shared_mutex> lock(rt_->structure_lock_);
  if (rt_->groups_.size() == 1) return rt_->group0_->instances.items();
  size_t n = 0;
  for (const auto& entry : rt_->groups_) n += entry.second->instances.size();
  std::vector<BehaviourInstance*> out;
  out.reserve(n);
  for (const auto& entry : rt_->groups_) {
    const auto& items = entry.second->instances.items();
    out.insert(out.end(), items.begin(), items.end());
  }
  return out;
}

std::vector<BehaviourInstance*> Network::instancesOf(const std::string& behaviour) const {
  std::shared_lock<std::shared_mutex> lock(rt_->structure_lock_);
  auto it = rt_->by_type_.find(behaviour);
  return it == rt_->by_type_.end() ? std::vector<BehaviourInstance*>{} : it->second;
}

void Network::addRule(const TemporalRule& rule) {
  if (rule.sources.empty())
    throw ConfigError("temporal rule '" + rule.description + "' has no source");
  if (rule.targets.empty())
    throw ConfigError("temporal rule '" + rule.description + "' has no target");
  if (rule.delay.count() < 0 || rule.delay > seconds(kMaxDelaySeconds)) {
    throw ConfigError("temporal rule '" + rule.description +
                      "': the delay must be between 0 and 1e6 s");
  }
  // The rule state counts its parts in 32 bits.
  constexpr size_t kMaxPart = std::numeric_limits<uint32_t>::max();
  if (rule.sources.size() > kMaxPart || rule.targets.size() > kMaxPart ||
      rule.unless_activated.size() > kMaxPart || rule.description.size() > kMaxPart) {
    throw ConfigError("temporal rule: too many instances or too long a description");
  }
  // The rule's group: the one group other than 0 its instances are in, if
  // any (a rule of group 0 only touches group 0). An instance belongs to
  // the network whose runtime made it (no lock needed: an instance's
  // runtime and group never change; the caller keeps the instances alive,
  // a removed group's are gone). The checks stay small: the messages are
  // made out of line.
  detail::Group* group = nullptr;
  const detail::Runtime* const rt = rt_.get();
  auto note = [&](BehaviourInstance* i, int what) {
    if (i == nullptr || &i->rt_ != rt) foreignInstance(rule, what);
    detail::Group* g = i->group_;
    if (g->removable && g != group) {
      if (group != nullptr) mixedGroups(rule, group->id, g->id);
      group = g;
    }
  };
  for (auto* s : rule.sources) note(s, 0);
  for (auto* t : rule.targets) note(t, 1);
  for (auto* u : rule.unless_activated) note(u, 2);
  if (group == nullptr) group = rt_->group0_;
  if (group->removing.load())
    throw ConfigError("temporal rule '" + rule.description + "': its group " +
                      std::to_string(group->id) + " is being removed");
  const std::shared_ptr<detail::RuleStore>& store = group->rules;
  detail::RuleState* state;
  {
    std::lock_guard<std::mutex> lock(store->lock);
    state = store->rules.emplace(detail::RuleState::extraBytes(rule), *store, rule);
  }
  for (size_t i = 0; i < rule.sources.size(); ++i) {
    // Shares the store's ownership: no allocation per watcher.
    rule.sources[i]->status_.addWatcher(std::shared_ptr<Watcher>(store, &state->watcher(i)));
  }
}

GroupId Network::addGroup() {
  std::unique_lock<std::shared_mutex> lock(rt_->structure_lock_);
  if (rt_->next_group_ == 0) throw ConfigError("addGroup: no group ids left");
  const GroupId id = rt_->next_group_;
  auto group = std::make_unique<detail::Group>(*rt_, id);
  rt_->groups_.emplace(id, std::move(group));
  ++rt_->next_group_;
  return id;
}

size_t Network::groupSize(GroupId group) const {
  std::shared_lock<std::shared_mutex> lock(rt_->structure_lock_);
  auto it = rt_->groups_.find(group);
  return it == rt_->groups_.end() ? 0 : it->second->instances.size();
}

void Network::removeGroup(GroupId id) {
  detail::Runtime& rt = *rt_;
  detail::Group* g = nullptr;
  {
    std::unique_lock<std::shared_mutex> lock(rt.structure_lock_);
    if (id == 0)
      throw ConfigError("removeGroup: group 0 is the network's own and is never removed");
    g = rt.groupLocked(id);
    if (g == nullptr)
      throw ConfigError("removeGroup: no group " + std::to_string(id) +
                        " (unknown, or removed or being removed)");
    g->removing.store(true);
  }
  // 1. Disarm the rules: waits for a watcher call or due delayed activation
  //    in progress; none acts afterwards, not even on the transitions below.
  g->rules->gate.close();
  // 2. Its timers (periodic wakes, delayed activations): dropped, the one
  //    firing waited for, new ones refused until the end.
  rt.timers().cancel(id);
  // 3. Its daemons (and Network::start) no longer reach it.
  g->daemons->close();
  // 4. Nothing of it is activated or re-armed from here on, sends
  //    inhibitions or starts a cycle.
  g->closing.store(true, std::memory_order_seq_cst);
  std::vector<BehaviourInstance*> members;
  {
    std::shared_lock<std::shared_mutex> lock(rt.structure_lock_);
    members = g->instances.items();
  }
  // 5. End what is active or running, as Network::stop does (traced, and
  //    told to the status watchers; the ends release the inhibitions held
  //    on other groups' instances, and queue the onEnd calls).
  Time now = clock().now();
  for (BehaviourInstance* inst : members) inst->end(now, BehaviourState::Succeeded, true);
  // 6. Out of the tables: ids, per-type lists, the numbers made for them,
  //    the group list. The objects stay until the end.
  std::unique_ptr<detail::Group> dying;
  std::vector<std::shared_ptr<Representation>> numbers;  // released after the lock
  {
    std::unique_lock<std::shared_mutex> lock(rt.structure_lock_);
    std::vector<std::vector<BehaviourInstance*>*> lists;
    for (BehaviourInstance* inst : members) {
      rt.by_id_.erase(inst->id());
      for (const Binding& b : inst->inputs_) {
        if (!b.rep) continue;
        const Representation& bound = *b.rep;  // typeid of a plain reference, not of a call
        if (typeid(bound) != typeid(detail::OwnNumber)) continue;
        const std::string& name = bound.name();
        // Its own ("<id>.<param>"), not another instance's bound to a slot.
        if (name.size() <= inst->id().size() ||
            name.compare(0, inst->id().size(), inst->id()) != 0 || name[inst->id().size()] != '.')
          continue;
        const std::shared_ptr<Representation>* r = rt.reps_.find(name);
        if (r == nullptr || r->get() != b.rep.get()) continue;
        numbers.push_back(*r);
        rt.reps_.erase(name);
      }
      auto known = rt.by_manifest_.find(&inst->manifest_);
      if (known != rt.by_manifest_.end() && (lists.empty() || lists.back() != known->second))
        lists.push_back(known->second);
    }
    std::sort(lists.begin(), lists.end());
    lists.erase(std::unique(lists.begin(), lists.end()), lists.end());
    for (auto* list : lists) {
      list->erase(std::remove_if(list->begin(), list->end(),
                                 [g](const BehaviourInstance* i) { return i->group_ == g; }),
                  list->end());
    }
    auto it = rt.groups_.find(id);
    dying = std::move(it->second);
    rt.groups_.erase(it);
    if (rt.recent_group_ == g) rt.recent_group_ = nullptr;
  }
  // 7. Inhibitions: what its instances still hold is released (those on
  //    its own instances dropped); what others hold on its instances is
  //    dropped from their lists. Sends that resolved its instances before
  //    step 6 finished under the inhibition lock; later ones do not find them.
  {
    detail::DispatchScope deliver_after_unlock;  // declared first: ends after the lock is released
    std::lock_guard<std::mutex> guard(rt.inhibition_lock_);
    for (BehaviourInstance* inst : members) {
      for (const auto& h : inst->held_) {
        if (h.first->group_ != g) h.first->changeInhibition(-1, now);
      }
      inst->held_.clear();
      inst->held_.shrink_to_fit();
    }
    auto& holders = rt.holders_;
    holders.erase(std::remove_if(holders.begin(), holders.end(),
                                 [g](const std::pair<BehaviourInstance*, uint32_t>& h) {
                                   return h.first->group_ == g;
                                 }),
                  holders.end());
    rt.holder_count_.store(holders.size());
    std::shared_lock<std::shared_mutex> lock(rt.structure_lock_);
    for (const auto& entry : rt.groups_) {
      for (BehaviourInstance* holder : entry.second->instances.items()) {
        auto& held = holder->held_;
        if (held.empty()) continue;
        held.erase(std::remove_if(held.begin(), held.end(),
                                  [g](const std::pair<BehaviourInstance*, uint32_t>& h) {
                                    return h.first->group_ == g;
                                  }),
                   held.end());
      }
    }
  }
  // 8. Wait until none of its tasks is queued or running (the onEnd calls
  //    queued above run; a cycle in progress finishes, its result ignored).
  rt.idle_.wait([g] { return g->tasks.load(std::memory_order_seq_cst) == 0; });
  // 9. Withdraw what it still contributes; detach its daemons from their
  //    representations and its rules' watchers from other groups' sources.
  for (BehaviourInstance* inst : members) inst->retractContributions(now);
  detail::Runtime::detachDaemons(members);
  {
    std::map<Representation*, std::unordered_set<const Watcher*>> watchers;
    for (detail::RuleState* rule : g->rules->rules.items()) {
      auto sources = rule->sources();
      for (size_t i = 0; i < sources.size; ++i) {
        if (sources[i]->group_ != g) watchers[&sources[i]->status_].insert(&rule->watcher(i));
      }
    }
    for (auto& entry : watchers) {
      const auto& set = entry.second;
      entry.first->removeWatchersIf([&set](const Watcher* w) { return set.count(w) != 0; });
    }
  }
  // 10. Free it: instances (pure behaviours), daemons, numbers; its rule
  //     store goes with the last status notification that may still hold it.
  rt.timers().forget(id);
  members.clear();
  dying.reset();
  numbers.clear();
}

void Network::start() {
  Time now = clock().now();
  // Each group's instances, with its gate entered: removeGroup waits for
  // an arming in progress, and a group being removed is skipped.
  std::vector<std::pair<detail::DaemonGate*, std::vector<BehaviourInstance*>>> groups;
  struct Leave {
    std::vector<std::pair<detail::DaemonGate*, std::vector<BehaviourInstance*>>>& groups;
    size_t done = 0;
    ~Leave() {
      for (size_t i = done; i < groups.size(); ++i) groups[i].first->leave();
    }
  } leave{groups};
  {
    std::shared_lock<std::shared_mutex> lock(rt_->structure_lock_);
    groups.reserve(rt_->groups_.size());
    for (const auto& entry : rt_->groups_) {
      detail::Group& g = *entry.second;
      std::vector<BehaviourInstance*> items = g.instances.items();
      if (!g.daemons->enter()) continue;
      groups.emplace_back(g.daemons.get(), std::move(items));  // reserved: does not throw
    }
  }
  for (auto& group : groups) {
    for (BehaviourInstance* inst : group.second) {
      if (inst->reactive() && inst->status().lifecycle == BehaviourState::Dormant)
        inst->activate(now);
    }
    group.first->leave();
    ++leave.done;
  }
}

void Network::activate(BehaviourInstance& inst) { inst.activate(clock().now()); }
void Network::stop(BehaviourInstance& inst) {
  inst.end(clock().now(), BehaviourState::Succeeded, true);
}
void Network::inhibit(BehaviourInstance& inst) { inst.changeInhibition(+1, clock().now()); }
void Network::release(BehaviourInstance& inst) { inst.changeInhibition(-1, clock().now()); }

void Network::waitIdle() {
  rt_->idle_.wait([this] {
    return rt_->executor_->outstanding() == 0 && rt_->timers_->quiet(rt_->clock_->now());
  });
}

void Network::runUntil(Time t) {
  auto* manual = dynamic_cast<ManualClock*>(rt_->clock_.get());
  if (manual == nullptr)
    throw std::logic_error("Network::runUntil needs a network on a ManualClock");
  for (;;) {
    waitIdle();
    auto next = rt_->timers_->nextDeadline();
    if (!next || *next > t) break;
    manual->set(*next);
  }
  if (t > manual->now()) manual->set(t);
  waitIdle();
}

Clock& Network::clock() const { return *rt_->clock_; }
ExceptionQueue& Network::exceptions() const { return *rt_->exceptions_; }
const BehaviourRegistry& Network::registry() const { return *rt_->registry_; }
unsigned Network::workers() const { return rt_->executor_->size(); }

NetworkStats Network::stats() const {
  NetworkStats s;
  s.transitions = rt_->transitions_.load();
  s.cycles = rt_->cycles_.load();
  s.exceptions = rt_->exceptions_->meta().version;
  s.internal_errors = rt_->internal_errors_.load();
  s.watcher_errors = detail::watcherErrors();
  {
    std::lock_guard<std::mutex> lock(rt_->trace_lock_);
    s.trace_seq = rt_->trace_seq_;
  }
  return s;
}

}  // namespace sstar
