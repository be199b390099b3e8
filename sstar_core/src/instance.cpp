// The extended behaviour's life cycle (thesis 4.4, 5.4).
//
//   Dormant --activate--> Active --start--> Running --end--> Succeeded | Failed
//                           |  (Immediate: at once; OnTrigger: first relevant trigger)
//                           +--stop--> Succeeded (stopped)
//   Reactive instances are activated again after each end.
//   An inhibition counter > 0 shows as Inhibited and suspends cycles and triggers.
//
// Threads: transitions run in whichever thread caused them (a worker ending a
// cycle, the timer thread, a caller of Network); pure-behaviour code runs only
// in the instance's serialised task on a worker.
#include "sstar_core/instance.h"

#include <algorithm>

#include "runtime.h"

namespace sstar {

namespace {
enum : uint8_t { kIdle = 0, kQueued = 1, kRunning = 2, kDirty = 3 };
constexpr uint8_t kQuickInhibited = 0x8;

/// A record whose source is the instance itself.
ExceptionRecord ownRecord(ExceptionKind kind, Time t, const std::string& id, std::string what) {
  ExceptionRecord rec;
  rec.stamp = t;
  rec.kind = kind;
  rec.source = id;
  rec.what = std::move(what);
  return rec;
}

uint8_t quickState(const BehaviourStatus& s) {
  return static_cast<uint8_t>(static_cast<uint8_t>(s.lifecycle) |
                              (s.inhibitions > 0 ? kQuickInhibited : 0));
}
}  // namespace

template <class F, class G>
uint64_t BehaviourInstance::StatusRep::change(std::string_view writer, Time& t,
                                              bool not_before_last, F&& f, G&& under_lock,
                                              StatusTransition& tr) {
  std::unique_lock<std::shared_mutex> lock(rw_);
  if (not_before_last) t = std::max(t, stampLocked());
  BehaviourState before = value_.state();
  if (!f(value_, tr)) return 0;
  tr.from = before;
  tr.to = value_.state();
  tr.status = value_;
  uint64_t v = commitLocked(writer, t);
  under_lock(tr);
  return v;
}

template <class F>
void BehaviourInstance::StatusRep::locked(F&& f) {
  std::unique_lock<std::shared_mutex> lock(rw_);
  f(value_);
}

void BehaviourInstance::StatusRep::countCycle() {
  std::unique_lock<std::shared_mutex> lock(rw_);
  ++value_.cycles;
}

BehaviourInstance::BehaviourInstance(detail::Runtime& rt, detail::Group& group,
                                     const BehaviourManifest& manifest, std::string id,
                                     std::vector<Binding> inputs, std::vector<Binding> outputs,
                                     const InstanceConfig& cfg, InstanceConfig* movable)
    : rt_(rt),
      group_(&group),
      manifest_(manifest),
      id_(std::move(id)),
      label_(detail::takeOrCopy(movable, &InstanceConfig::label, cfg)),
      inputs_(std::move(inputs)),
      outputs_(std::move(outputs)),
      incompatible_types_(manifest.incompatible),
      incompatible_instances_(
          detail::takeOrCopy(movable, &InstanceConfig::incompatible_instances, cfg)),
      period_(cfg.period ? cfg.period : manifest.period),
      start_mode_(cfg.start_mode.value_or(manifest.start_mode)),
      reactive_(cfg.reactive.value_or(manifest.reactive)),
      status_(detail::joined(id_, "/status")) {
  for (const auto& t : cfg.incompatible_types) {
    if (std::find(incompatible_types_.begin(), incompatible_types_.end(), t) ==
        incompatible_types_.end()) {
      incompatible_types_.push_back(t);
    }
  }
}

void BehaviourInstance::attachDaemons() {
  size_t triggers = 0;
  for (const SlotSpec& in : manifest_.inputs) triggers += in.trigger ? 1 : 0;
  if (triggers == 0) return;
  daemons_.reserve(triggers);
  for (size_t i = 0; i < manifest_.inputs.size(); ++i) {
    if (!manifest_.inputs[i].trigger) continue;
    auto d = std::make_shared<detail::Daemon>(*this, i, group_->daemons);
    daemons_.push_back(d);  // reserved: cannot throw after the watcher is added
    inputs_[i].rep->addWatcher(std::move(d));
  }
}

BehaviourInstance::~BehaviourInstance() {
  for (size_t i = 0, d = 0; i < manifest_.inputs.size() && d < daemons_.size(); ++i) {
    if (manifest_.inputs[i].trigger) inputs_[i].rep->removeWatcher(daemons_[d++].get());
  }
}

template <class F>
bool BehaviourInstance::transition(Time& t, F&& f, bool not_before_last) {
  StatusTransition tr;
  uint64_t v = status_.change(
      id_, t, not_before_last, f,
      [&](const StatusTransition& done) {
        quick_.store(quickState(done.status), std::memory_order_release);
        rt_.traceTransition(*this, done, t);
      },
      tr);
  if (v == 0) return false;
  status_.publishTransition(v, t, tr);
  return true;
}

GroupId BehaviourInstance::group() const { return group_->id; }

void BehaviourInstance::activate(Time t) {
  bool activated = transition(t, [&](BehaviourStatus& s, StatusTransition&) {
    if (s.lifecycle == BehaviourState::Active || s.lifecycle == BehaviourState::Running)
      return false;
    // Its group is being removed (read under the status lock, which
    // removeGroup's stops take after setting it: an activation either
    // comes before the stop or not at all).
    if (group_->closing.load(std::memory_order_relaxed)) return false;
    s.lifecycle = BehaviourState::Active;
    ++s.activations;
    s.stopped = false;
    s.start_time = kNever;
    s.end_time = kNever;
    return true;
  });
  if (!activated) return;
  if (manifest_.instant) {
    start(t);
    end(t, BehaviourState::Succeeded, false);
  } else if (start_mode_ == StartMode::Immediate) {
    start(t);
  }
}

void BehaviourInstance::start(Time t, bool from_task, std::optional<uint32_t> expected_epoch) {
  bool send = false;
  uint32_t epoch = 0;
  bool started = transition(t, [&](BehaviourStatus& s, StatusTransition& tr) {
    if (s.lifecycle != BehaviourState::Active) return false;
    // A task that decided to start from a stale snapshot (the instance was
    // stopped and re-armed meanwhile) must not start the new activation.
    if (expected_epoch && *expected_epoch != epoch_) return false;
    s.lifecycle = BehaviourState::Running;
    s.start_time = t;
    tr.started = true;
    epoch = ++epoch_;
    inhibitions_due_ = true;
    first_cycle_due_ = true;
    send = s.inhibitions == 0 || manifest_.prohibits;
    return true;
  });
  if (!started) return;
  if (send) sendInhibitions(t);
  if (manifest_.instant) return;
  if (period_ && period_->count() > 0) {
    rt_.timers().at(
        t + *period_, [this, epoch](Time deadline) { onTimer(epoch, deadline); }, group_->id);
  }
  if (!from_task) request(kWakeActivated);
}

void BehaviourInstance::end(Time t, BehaviourState result, bool stopped,
                            std::optional<uint32_t> epoch) {
  // The end and the releases it causes reach the watchers together, after
  // the releases: a successor the ending instance inhibited starts free.
  detail::DispatchScope deliver_together;
  uint32_t ended_epoch = 0;
  bool ended = transition(
      t,
      [&](BehaviourStatus& s, StatusTransition& tr) {
        if (s.lifecycle != BehaviourState::Active && s.lifecycle != BehaviourState::Running)
          return false;
        if (epoch && *epoch != epoch_) return false;  // a stale cycle of an earlier activation
        if (s.start_time == kNever) s.start_time = t;
        s.lifecycle = result;
        s.end_time = t;
        s.stopped = stopped;
        tr.ended = true;
        ended_epoch = epoch_++;
        inhibitions_due_ = false;
        return true;
      },
      /*not_before_last=*/epoch.has_value());
  if (!ended) return;
  releaseInhibitions(t, ended_epoch);
  if (!manifest_.instant) {
    EndReason reason =
        stopped ? EndReason::Stopped
                : (result == BehaviourState::Failed ? EndReason::Failed : EndReason::Succeeded);
    pending_end_.store(static_cast<uint8_t>(static_cast<uint8_t>(reason) + 1),
                       std::memory_order_release);
    request(0);
  }
  if (result == BehaviourState::Failed) {
    rt_.raise(ownRecord(ExceptionKind::BehaviourFailed, t, id_, manifest_.name + " failed"), id_);
  }
  if (reactive_) activate(t);
}

void BehaviourInstance::changeInhibition(int delta, Time t) {
  bool underflow = false;
  bool resumed = false;
  bool suspended = false;
  transition(t, [&](BehaviourStatus& s, StatusTransition&) {
    if (delta < 0 && s.inhibitions == 0) {
      underflow = true;
      return false;
    }
    s.inhibitions = static_cast<uint32_t>(static_cast<int64_t>(s.inhibitions) + delta);
    if (delta > 0 && s.inhibitions == 1 && s.lifecycle == BehaviourState::Running) suspended = true;
    if (delta < 0 && s.inhibitions == 0 && s.lifecycle == BehaviourState::Running) resumed = true;
    return true;
  });
  if (underflow) {
    rt_.raise(ownRecord(ExceptionKind::RuntimeError, t, id_,
                        "inhibition released more often than requested"),
              id_);
    return;
  }
  // A resumed instance that has not sent its own inhibitions yet (it started
  // while inhibited) sends them from its task, before its next cycle: never
  // here, where the network's inhibition lock may be held.
  if (resumed) request(kWakeResumed);
  if (suspended) request(0);  // the task withdraws fusing contributions
}

void BehaviourInstance::sendInhibitions(Time t) {
  if (incompatible_types_.empty() && incompatible_instances_.empty()) {
    status_.locked([&](BehaviourStatus&) { inhibitions_due_ = false; });
    return;
  }
  detail::DispatchScope deliver_after_unlock;  // declared first: ends after the lock is released
  // One lock for the whole network makes "my counter is zero, so I inhibit
  // them" atomic: two mutually incompatible instances starting at once on
  // two threads cannot each inhibit the other.
  std::lock_guard<std::mutex> guard(rt_.inhibition_lock_);
  // A group being removed sends nothing (removeGroup releases, under this
  // lock, whatever was sent before).
  if (group_->closing.load(std::memory_order_relaxed)) return;
  bool due = false;
  uint32_t epoch = 0;
  status_.locked([&](BehaviourStatus& s) {
    if (inhibitions_due_ && s.lifecycle == BehaviourState::Running &&
        (s.inhibitions == 0 || manifest_.prohibits)) {
      inhibitions_due_ = false;
      due = true;
      epoch = epoch_;
    }
  });
  if (!due) return;
  std::vector<BehaviourInstance*> targets =
      rt_.resolve(incompatible_types_, incompatible_instances_);
  targets.erase(std::remove(targets.begin(), targets.end(), this), targets.end());
  held_.reserve(held_.size() + targets.size());  // no allocation between +1 and its record
  // Noted before the targets change: instances added from now on inherit
  // the inhibition (Runtime::inheritInhibitions).
  rt_.holders_.emplace_back(this, epoch);
  rt_.holder_count_.store(rt_.holders_.size());
  for (BehaviourInstance* target : targets) {
    target->changeInhibition(+1, t);
    held_.emplace_back(target, epoch);
  }
}

void BehaviourInstance::releaseInhibitions(Time t, uint32_t epoch) {
  detail::DispatchScope deliver_after_unlock;  // declared first: ends after the lock is released
  std::lock_guard<std::mutex> guard(rt_.inhibition_lock_);
  // Only the ended activation's inhibitions: a new activation that started
  // in between (a re-armed reactive instance) keeps its own.
  // While the group is removed, those on its own instances are dropped
  // without a transition: they go with it.
  const bool closing = group_->closing.load(std::memory_order_relaxed);
  size_t kept = 0;
  for (auto& h : held_) {
    if (h.second == epoch) {
      if (!closing || h.first->group_ != group_) h.first->changeInhibition(-1, t);
    } else {
      held_[kept++] = h;
    }
  }
  held_.resize(kept);
  auto& holders = rt_.holders_;
  holders.erase(std::remove(holders.begin(), holders.end(), std::make_pair(this, epoch)),
                holders.end());
  rt_.holder_count_.store(holders.size());
}

std::vector<std::string> BehaviourInstance::holding() const {
  std::lock_guard<std::mutex> guard(rt_.inhibition_lock_);
  std::vector<std::string> ids;
  for (const auto& h : held_) ids.push_back(h.first->id());
  std::sort(ids.begin(), ids.end());
  return ids;
}

void BehaviourInstance::onTrigger(size_t slot) {
  uint8_t q = quick_.load(std::memory_order_acquire);
  if ((q & kQuickInhibited) != 0) return;
  auto lifecycle = static_cast<BehaviourState>(q & 0x7);
  if (lifecycle == BehaviourState::Running ||
      (lifecycle == BehaviourState::Active && start_mode_ == StartMode::OnTrigger)) {
    request(kWakeTrigger, uint64_t{1} << std::min<size_t>(slot, 63));
  }
}

void BehaviourInstance::onTimer(uint32_t epoch, Time deadline) {
  bool live = false;
  status_.locked([&](BehaviourStatus& s) {
    live = epoch == epoch_ && s.lifecycle == BehaviourState::Running;
  });
  if (!live) return;
  request(kWakeTimer);
  Duration period = *period_;
  Time now = rt_.clock().now();
  // Missed periods (a clock jump) are skipped, not caught up.
  Time next = deadline + period;
  if (next <= now) next = deadline + period * ((now - deadline) / period + 1);
  rt_.timers().at(
      next, [this, epoch](Time d) { onTimer(epoch, d); }, group_->id);
}

void BehaviourInstance::request(uint32_t reasons, uint64_t triggers) {
  if (reasons != 0) reasons_.fetch_or(reasons);
  if (triggers != 0) triggers_.fetch_or(triggers);
  uint8_t s = sched_.load();
  for (;;) {
    if (s == kIdle) {
      if (sched_.compare_exchange_weak(s, kQueued)) {
        // Counted until the run is over (removeGroup waits for 0).
        if (group_->removable) group_->tasks.fetch_add(1, std::memory_order_seq_cst);
        rt_.executor().submit(this);
        return;
      }
    } else if (s == kRunning) {
      if (sched_.compare_exchange_weak(s, kDirty)) return;
    } else {
      return;  // queued or dirty: the coming run sees the new bits
    }
  }
}

void BehaviourInstance::run() {
  sched_.store(kRunning);
  // Once idle, the instance (and a removable group) may be freed as soon as
  // the group's count is down: nothing of it is touched after that.
  detail::Group* const group = group_;
  detail::Runtime& rt = rt_;
  for (;;) {
    runOnce();
    uint8_t expected = kRunning;
    if (sched_.compare_exchange_strong(expected, kIdle)) break;
    sched_.store(kRunning);  // was dirty: run again
  }
  if (group->removable && group->tasks.fetch_sub(1, std::memory_order_seq_cst) == 1)
    rt.idle_.notify();
}

void BehaviourInstance::retractContributions(Time t) {
  for (Fusing* f : contributed_) f->retract(id_, t);
  contributed_.clear();
}

void BehaviourInstance::runOnce() {
  uint32_t reasons = reasons_.exchange(0);
  uint64_t triggers = triggers_.exchange(0);
  uint8_t end_reason = pending_end_.exchange(0);
  Time now = rt_.clock().now();
  BehaviourStatus s;
  uint32_t epoch = 0;
  status_.locked([&](BehaviourStatus& st) {
    s = st;
    epoch = epoch_;
    // The activation's wake-up may come after a trigger's (the instance is
    // Running before start() requests it): whether this is the first cycle
    // of the activation is first_cycle_due_, not who woke the task.
    reasons &= ~static_cast<uint32_t>(kWakeActivated);
    if (first_cycle_due_ && st.lifecycle == BehaviourState::Running) {
      reasons |= kWakeActivated;
      first_cycle_due_ = false;
    }
  });

  auto guarded = [&](auto&& call) -> bool {
    try {
      call();
      return true;
    } catch (const std::exception& e) {
      rt_.raise(
          ownRecord(ExceptionKind::RuntimeError, now, id_, manifest_.name + " threw: " + e.what()),
          id_);
    } catch (...) {
      rt_.raise(ownRecord(ExceptionKind::RuntimeError, now, id_,
                          manifest_.name + " threw a non-standard exception"),
                id_);
    }
    return false;
  };

  if (end_reason != 0) {
    retractContributions(now);
    activation_pending_ = false;
    CycleContext ctx(*this, now, reasons, triggers, s.cycles);
    guarded([&] { pure_->onEnd(ctx, static_cast<EndReason>(end_reason - 1)); });
  }
  if (group_->closing.load(std::memory_order_acquire)) {
    // Its group is being removed: no more cycles (removeGroup ends it).
    if (!contributed_.empty()) retractContributions(now);
    return;
  }
  if (s.inhibitions > 0 || s.ended() || s.lifecycle == BehaviourState::Dormant) {
    if (s.lifecycle == BehaviourState::Running && (reasons & kWakeActivated) != 0)
      activation_pending_ = true;
    if (!contributed_.empty()) retractContributions(now);
    return;
  }
  if (reasons == 0 && triggers == 0) return;
  if ((reasons & kWakeResumed) != 0 && s.lifecycle == BehaviourState::Running) sendInhibitions(now);
  if (activation_pending_) {
    reasons |= kWakeActivated;
    activation_pending_ = false;
  }

  if (s.lifecycle == BehaviourState::Active) {
    // An OnTrigger instance: the daemon saw a trigger change; the pure
    // behaviour decides whether it is relevant enough to start.
    if (start_mode_ != StartMode::OnTrigger || (reasons & kWakeTrigger) == 0) return;
    CycleContext probe(*this, now, reasons, triggers, s.cycles);
    bool relevant = false;
    if (!guarded([&] { relevant = pure_->relevant(probe); }) || !relevant) return;
    start(now, /*from_task=*/true, epoch);
    status_.locked([&](BehaviourStatus& st) {
      s = st;
      epoch = epoch_;
      first_cycle_due_ = false;  // this task runs it (kWakeActivated below)
    });
    if (s.lifecycle != BehaviourState::Running || s.inhibitions > 0) return;
    reasons |= kWakeActivated;
  } else if ((reasons & (kWakeActivated | kWakeResumed)) == 0) {
    CycleContext probe(*this, now, reasons, triggers, s.cycles);
    bool relevant = false;
    if (!guarded([&] { relevant = pure_->relevant(probe); }) || !relevant) return;
  }

  // Re-check just before the cycle: a stop since the snapshot makes it moot.
  bool current = false;
  status_.locked([&](BehaviourStatus& st) {
    current = epoch == epoch_ && st.lifecycle == BehaviourState::Running && st.inhibitions == 0;
  });
  if (!current) return;
  CycleContext ctx(*this, now, reasons, triggers, s.cycles);
  CycleResult result = CycleResult::Failed;
  detail::Executor::setInCycle(true);
  bool ok = guarded([&] { result = pure_->cycle(ctx); });
  detail::Executor::setInCycle(false);
  status_.countCycle();
  rt_.countCycle();
  if (!ok) result = CycleResult::Failed;
  if (result != CycleResult::Continue) {
    // Only this activation's end: if it was stopped (and perhaps activated
    // again) while the cycle ran, the result is stale. It ends at the
    // cycle's time, the time of what the cycle wrote: a behaviour woken by
    // those writes must not end before the one that made them (unless its
    // status changed later meanwhile, see end()).
    end(now,
        result == CycleResult::Succeeded ? BehaviourState::Succeeded : BehaviourState::Failed,
        false, epoch);
  }
}

// --- CycleContext ---------------------------------------------------------

const std::string& CycleContext::instanceId() const { return inst_.id(); }

bool CycleContext::triggered(size_t input_slot) const {
  return (triggers_ & (uint64_t{1} << std::min<size_t>(input_slot, 63))) != 0;
}

size_t CycleContext::inputCount() const { return inst_.inputs_.size(); }
size_t CycleContext::outputCount() const { return inst_.outputs_.size(); }

Representation& CycleContext::input(size_t slot) const {
  if (slot >= inst_.inputs_.size()) throw std::out_of_range("input slot out of range");
  return *inst_.inputs_[slot].rep;
}

Representation& CycleContext::output(size_t slot) const {
  if (slot >= inst_.outputs_.size()) throw std::out_of_range("output slot out of range");
  return *inst_.outputs_[slot].rep;
}

const std::string& CycleContext::inputField(size_t slot) const {
  if (slot >= inst_.inputs_.size()) throw std::out_of_range("input slot out of range");
  return inst_.inputs_[slot].field;
}

Value CycleContext::value(size_t input_slot) const {
  const std::string& f = inputField(input_slot);
  auto v = input(input_slot).field(f.empty() ? "value" : f);
  if (!v) {
    throw std::logic_error("representation '" + input(input_slot).name() + "' has no field '" +
                           (f.empty() ? std::string("value") : f) + "'");
  }
  return *v;
}

double CycleContext::number(size_t input_slot) const {
  Value v = value(input_slot);
  auto n = v.asNumber();
  if (!n) throw std::logic_error("input '" + input(input_slot).name() + "' is not a number");
  return *n;
}

void CycleContext::raise(ExceptionKind kind, std::string what,
                         std::vector<std::pair<std::string, Value>> values) const {
  ExceptionRecord rec;
  rec.stamp = now_;
  rec.kind = kind;
  rec.source = inst_.label().empty() ? inst_.id() : inst_.label();
  rec.what = std::move(what);
  rec.values = std::move(values);
  inst_.rt_.raise(std::move(rec), inst_.id());
}

void CycleContext::noteContribution(Fusing* f) const {
  auto& c = inst_.contributed_;
  if (std::find(c.begin(), c.end(), f) == c.end()) c.push_back(f);
}

Network& CycleContext::network() const { return *inst_.rt_.network_; }

}  // namespace sstar
