// Internal machinery shared by a network's instances: executor (worker
// pool), timer service, dispatch trampoline, idle monitor, daemons and rule
// watchers. Not installed; not part of the API.
//
// Locking rules (see also docs/runtime.md):
//  - No recursive mutexes. No lock is held while user code runs (pure
//    behaviours, watchers, timer callbacks), except TraceSink::record (under
//    the trace lock) and FieldTable getters (under the representation's
//    lock); both must be quick and must not call into the network.
//  - Never two locks at once, except in this fixed order:
//      inhibition_lock_ -> instances' status locks -> trace lock
//      inhibition_lock_ -> structure_lock_ (shared, released before status
//                          locks are taken; also removeGroup's scan of the
//                          holders' lists)
//      status lock -> trace lock;  exception-queue lock -> trace lock
//      ManualClock set lock -> timer-service lock (its change listener)
//      idle-monitor lock -> executor counter (atomic) / timer-service lock
//    The trace lock, the RuleStore's lock and the timer-service lock are
//    leaves (TimerService::cancel waits on the timer lock's condition
//    variable, holding nothing else). removeGroup holds no lock while it
//    waits (gates, timers, tasks). Inhibition changes made under
//    inhibition_lock_ reach watchers only after it is released
//    (DispatchScope), and a resumed instance sends its own inhibitions from
//    its task, so the lock is never taken recursively.
//  - Representation locks: one at a time; a handle must not be held while
//    taking another. Predicates snapshot each field under its own lock, then
//    compute with no lock held.
//  - Watchers run after the write lock is released, in the writer's thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <queue>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "sstar_core/network.h"

namespace sstar {
namespace detail {

/// The parts joined, in one allocation (`a + b` copies `a`, then grows the
/// copy): every instance of a compiled mission names its status
/// representation and its numbers this way.
template <class... Parts>
std::string joined(const Parts&... parts) {
  const std::string_view views[] = {std::string_view(parts)...};
  size_t size = 0;
  for (std::string_view v : views) size += v.size();
  std::string s;
  s.reserve(size);
  for (std::string_view v : views) s.append(v);
  return s;
}

/// Memory handed out in order from chunks of 32 KiB, freed all at once with
/// the arena; it runs no destructors (see Pool). A compiled mission makes a
/// million instances and rules: heap allocations, scattered over a heap that
/// the network before left fragmented, were a third of the cost of building
/// them. Chunks stay below glibc's mmap threshold, so they
/// reuse freed heap memory rather than fault in fresh pages. Not
/// thread-safe: the owner serialises allocate() and unallocate().
class Arena {
 public:
  Arena() = default;
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  /// `bytes` of storage aligned for `align` (at most alignof(max_align_t)),
  /// valid until the arena is destroyed.
  void* allocate(size_t bytes, size_t align) {
    size_t at = (used_ + align - 1) & ~(align - 1);
    if (chunks_.empty() || at + bytes > capacity_) {
      // A big request gets a chunk of its own; the current chunk stays current.
      if (bytes > kChunk / 4)
        return chunks_.emplace(chunks_.begin(), new Chunk[chunkUnits(bytes)])->get();
      chunks_.emplace_back(new Chunk[chunkUnits(kChunk)]);
      capacity_ = kChunk;
      at = 0;
    }
    used_ = at + bytes;
    return reinterpret_cast<unsigned char*>(chunks_.back().get()) + at;
  }
  /// Gives back the latest allocation (its construction failed), if nothing
  /// was allocated since; otherwise its bytes stay unused until the end.
  void unallocate(void* p, size_t bytes) {
    if (chunks_.empty()) return;
    auto* base = reinterpret_cast<unsigned char*>(chunks_.back().get());
    if (static_cast<unsigned char*>(p) + bytes == base + used_ && p >= base)
      used_ = static_cast<size_t>(static_cast<unsigned char*>(p) - base);
  }

 private:
  static constexpr size_t kChunk = 32 * 1024;
  using Chunk = std::aligned_storage_t<alignof(std::max_align_t), alignof(std::max_align_t)>;
  static size_t chunkUnits(size_t bytes) { return (bytes + sizeof(Chunk) - 1) / sizeof(Chunk); }
  std::vector<std::unique_ptr<Chunk[]>> chunks_;  // the current chunk is the last
  size_t used_ = 0;
  size_t capacity_ = 0;
};

/// Objects of type T (each optionally followed by extra bytes of its own)
/// in an Arena, kept in order of creation and destroyed in that order with
/// the pool. Not thread-safe: the owner serialises every call.
template <class T>
class Pool {
 public:
  Pool() = default;
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  ~Pool() {
    for (T* t : items_) t->~T();
  }
  /// Constructs a T in storage of sizeof(T) + extra bytes and keeps it.
  template <class... Args>
  T* emplace(size_t extra, Args&&... args) {
    // Room to keep it first (growing geometrically): keeping it cannot throw
    // once it is made.
    if (items_.size() == items_.capacity()) items_.reserve(std::max<size_t>(16, 2 * items_.size()));
    void* p = arena_.allocate(sizeof(T) + extra, alignof(T));
    T* t;
    try {
      t = new (p) T(std::forward<Args>(args)...);
    } catch (...) {
      arena_.unallocate(p, sizeof(T) + extra);
      throw;
    }
    items_.push_back(t);
    return t;
  }
  /// Destroys the latest object (which must be `t`, made with `extra`).
  void destroyLast(T* t, size_t extra) {
    items_.pop_back();
    t->~T();
    arena_.unallocate(t, sizeof(T) + extra);
  }
  void reserve(size_t n) { items_.reserve(n); }
  size_t size() const { return items_.size(); }
  const std::vector<T*>& items() const { return items_; }

 private:
  Arena arena_;
  std::vector<T*> items_;
};

/// The field of `cfg` moved out of `*movable` when that is non-null (it is
/// then `&cfg`), else a copy. (`movable ? std::move(a) : b` would copy both
/// ways: with `b` const, the conditional's type is a const prvalue.)
template <class T>
T takeOrCopy(InstanceConfig* movable, T InstanceConfig::*field, const InstanceConfig& cfg) {
  if (movable != nullptr) return std::move(movable->*field);
  return cfg.*field;
}

/// A vector whose first N elements live in place: no allocation for the
/// usual few.
template <class T, size_t N>
class SmallVector {
 public:
  void push_back(T v) {
    if (size_ < N) {
      inline_[size_] = std::move(v);
    } else {
      more_.push_back(std::move(v));
    }
    ++size_;
  }
  T& operator[](size_t i) { return i < N ? inline_[i] : more_[i - N]; }
  size_t size() const { return size_; }

 private:
  T inline_[N]{};
  std::vector<T> more_;
  size_t size_ = 0;
};

/// A view of `size` consecutive T.
template <class T>
struct Span {
  T* data = nullptr;
  size_t size = 0;
  T* begin() const { return data; }
  T* end() const { return data + size; }
  T& operator[](size_t i) const { return data[i]; }
};

/// A hash table of values that carry their own name (an instance's id, a
/// representation's name), for the network's lookups by name. Open
/// addressing with the hash kept in the slot: a lookup touches one slot and,
/// on a hash match, the value; std::unordered_map's chained nodes cost three
/// or four cache misses per lookup once a compiled mission has a million
/// instances. `NameOf(value)` gives the name, which must not change.
template <class V, class NameOf>
class NameTable {
 public:
  /// The hash of `name`, for the overloads below that take it (so that a
  /// lookup and then an insert of the same name hash it once).
  static uint64_t hash(std::string_view s) {
    uint64_t h = std::hash<std::string_view>()(s);
    // The slot is picked by the low bits: mix the high ones in.
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    return h == 0 ? 1 : h;  // 0 marks an empty slot
  }
  /// The value named `name`, or null.
  V* find(std::string_view name) { return find(name, hash(name)); }
  V* find(std::string_view name, uint64_t h) {
    if (size_ == 0) return nullptr;
    for (size_t i = h & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.hash == 0) return nullptr;
      if (s.hash == h && NameOf()(s.value) == name) return &s.value;
    }
  }
  const V* find(std::string_view name) const { return const_cast<NameTable*>(this)->find(name); }
  /// Adds `v` unless a value of the same name is there; whether it was added.
  bool insert(V v) {
    const uint64_t h = hash(NameOf()(v));
    return insert(std::move(v), h);
  }
  /// The same, given the hash of v's name.
  bool insert(V v, uint64_t h) {
    if (2 * (size_ + 1) > slots_.size()) grow(2 * (size_ + 1));
    const std::string_view name = NameOf()(v);
    size_t i = h & mask_;
    for (; slots_[i].hash != 0; i = (i + 1) & mask_) {
      if (slots_[i].hash == h && NameOf()(slots_[i].value) == name) return false;
    }
    slots_[i] = Slot{h, std::move(v)};
    ++size_;
    return true;
  }
  /// Removes the value named `name`, if any.
  void erase(std::string_view name) {
    if (size_ == 0) return;
    const uint64_t h = hash(name);
    size_t i = h & mask_;
    for (;; i = (i + 1) & mask_) {
      if (slots_[i].hash == 0) return;
      if (slots_[i].hash == h && NameOf()(slots_[i].value) == name) break;
    }
    // Backward-shift deletion: later members of the run move up, so that no
    // lookup stops early at the hole.
    for (size_t j = (i + 1) & mask_; slots_[j].hash != 0; j = (j + 1) & mask_) {
      const size_t home = slots_[j].hash & mask_;
      if (((j - home) & mask_) >= ((j - i) & mask_)) {
        slots_[i] = std::move(slots_[j]);
        i = j;
      }
    }
    slots_[i] = Slot{};
    --size_;
  }
  /// Room for `n` values in all without growing.
  void reserve(size_t n) {
    if (2 * n > slots_.size()) grow(2 * n);
  }
  size_t size() const { return size_; }
  /// Asks for the slot where a lookup or insert of hash `h` starts, some
  /// work ahead of it: in a table of millions of slots it is a cache miss
  /// (and a TLB miss), which the work in between then hides. Needs no lock:
  /// it reads only the slots' address and mask as last published (relaxed
  /// atomics), and prefetching a stale address is harmless, a hint.
  void prefetch(uint64_t h) const {
    const char* base = hint_slots_.load(std::memory_order_relaxed);
    if (base != nullptr) {
      __builtin_prefetch(base + (h & hint_mask_.load(std::memory_order_relaxed)) * sizeof(Slot));
    }
  }
  template <class F>
  void forEach(F&& f) const {
    for (const Slot& s : slots_) {
      if (s.hash != 0) f(s.value);
    }
  }

 private:
  struct Slot {
    uint64_t hash = 0;  // of the value's name; 0 = empty (hash() never returns 0)
    V value{};
  };
  void grow(size_t at_least) {
    size_t n = 16;
    while (n < at_least) n *= 2;
    std::vector<Slot> old = std::move(slots_);
    slots_.clear();
    slots_.resize(n);
    mask_ = n - 1;
    for (Slot& o : old) {
      if (o.hash == 0) continue;
      size_t i = o.hash & mask_;
      while (slots_[i].hash != 0) i = (i + 1) & mask_;
      slots_[i] = std::move(o);
    }
    hint_slots_.store(reinterpret_cast<const char*>(slots_.data()), std::memory_order_relaxed);
    hint_mask_.store(mask_, std::memory_order_relaxed);
  }
  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
  std::atomic<const char*> hint_slots_{nullptr};  ///< for prefetch()
  std::atomic<size_t> hint_mask_{0};
};

/// Wakes waitIdle() callers; cheap when nobody waits.
class IdleMonitor {
 public:
  void notify() {
    if (waiters_.load(std::memory_order_seq_cst) == 0) return;
    std::lock_guard<std::mutex> lock(lock_);
    cv_.notify_all();
  }
  template <class Pred>
  void wait(Pred idle) {
    std::unique_lock<std::mutex> lock(lock_);
    waiters_.fetch_add(1, std::memory_order_seq_cst);
    cv_.wait(lock, idle);
    waiters_.fetch_sub(1, std::memory_order_seq_cst);
  }

 private:
  std::mutex lock_;
  std::condition_variable cv_;
  std::atomic<int> waiters_{0};
};

/// A small pool of worker threads running Tasks from one FIFO queue, plus a
/// one-task "next" slot per worker: a task submitted by a worker after its
/// cycle (a successor activated by an end) runs next on the same worker
/// without waking anyone. Workers sleep on a condition variable when there is
/// nothing to do.
class Executor {
 public:
  Executor(unsigned workers, IdleMonitor& idle, std::atomic<uint64_t>& errors);
  ~Executor();
  /// Lets each worker finish its current task, then joins them; submit()
  /// does nothing afterwards. Idempotent.
  void shutdown();
  void submit(Task* task);
  uint64_t outstanding() const { return outstanding_.load(std::memory_order_seq_cst); }
  unsigned size() const { return static_cast<unsigned>(threads_.size()); }
  /// Marks the calling worker as inside a pure-behaviour cycle (submissions
  /// made then go to the shared queue, so they need not wait for the cycle).
  static void setInCycle(bool in_cycle);

 private:
  void loop();
  IdleMonitor& idle_;
  std::atomic<uint64_t>& errors_;
  std::mutex lock_;
  std::condition_variable cv_;
  Task* head_ = nullptr;
  Task* tail_ = nullptr;
  int sleeping_ = 0;
  bool stop_ = false;
  std::atomic<uint64_t> outstanding_{0};
  std::vector<std::thread> threads_;
};

/// Timers on the network's clock. One thread; on an internal clock it sleeps
/// until the earliest deadline, on an external clock until the clock moves.
class TimerService {
 public:
  using Callback = std::function<void(Time deadline)>;
  TimerService(Clock& clock, IdleMonitor& idle, std::atomic<uint64_t>& errors);
  ~TimerService();
  /// Joins the timer thread; at() does nothing afterwards. Idempotent.
  void shutdown();
  /// A timer of group `group` (the instance's or rule's; see cancel).
  void at(Time deadline, Callback cb, GroupId group = 0);
  /// removeGroup: drops the group's timers (queued or due in the batch
  /// being fired), waits until none of its callbacks runs, and refuses its
  /// new timers until forget(group). Call with no lock held; not from a
  /// timer callback.
  void cancel(GroupId group);
  void forget(GroupId group);
  /// True when no timer is due at `now` and none is being fired.
  bool quiet(Time now);
  std::optional<Time> nextDeadline();

 private:
  struct Entry {
    Time deadline;
    uint64_t seq;
    GroupId group;
    Callback cb;
    bool operator>(const Entry& o) const {
      return deadline != o.deadline ? deadline > o.deadline : seq > o.seq;
    }
  };
  void loop();
  bool cancelledLocked(GroupId group) const {
    return group != 0 && !cancelled_.empty() &&
           std::find(cancelled_.begin(), cancelled_.end(), group) != cancelled_.end();
  }
  Clock& clock_;
  IdleMonitor& idle_;
  std::atomic<uint64_t>& errors_;
  std::mutex lock_;
  std::condition_variable cv_;
  std::condition_variable done_cv_;  // a callback returned (for cancel)
  std::vector<Entry> heap_;          // a min-heap (std::greater) by deadline, then seq
  std::vector<Entry> batch_;         // the due entries being fired
  std::vector<GroupId> cancelled_;   // groups being removed
  int64_t running_ = -1;             // the group of the callback running, -1 = none
  int cancelling_ = 0;               // threads waiting in cancel()
  uint64_t seq_ = 0;
  int firing_ = 0;
  bool stop_ = false;
  int listener_ = 0;
  std::thread thread_;
};

/// Closes a network's daemons before it is destroyed: representations may
/// outlive the network and hold (snapshots of) its daemons.
/// Also a group's "in use" gate (its daemons, Network::start) and a rule
/// store's (its watchers and delayed activations): removeGroup closes them.
struct DaemonGate {
  std::atomic<bool> open{true};
  std::atomic<int> in_flight{0};
  /// Counts a call in; false (and not counted) once the gate is closed.
  bool enter() {
    in_flight.fetch_add(1, std::memory_order_seq_cst);
    if (open.load(std::memory_order_seq_cst)) return true;
    in_flight.fetch_sub(1, std::memory_order_seq_cst);
    return false;
  }
  void leave() { in_flight.fetch_sub(1, std::memory_order_seq_cst); }
  /// Closes the gate and waits until no call is in progress.
  void close();
};

/// Leaves a gate entered with enter() at the end of the scope.
struct GateEntry {
  DaemonGate& gate;
  ~GateEntry() { gate.leave(); }
};

/// An instance's trigger watcher on one input representation.
class Daemon final : public Watcher {
 public:
  Daemon(BehaviourInstance& inst, size_t slot, std::shared_ptr<DaemonGate> gate)
      : inst_(inst), slot_(slot), gate_(std::move(gate)) {}
  void onChange(const ChangeEvent& ev) override;

 private:
  BehaviourInstance& inst_;
  size_t slot_;
  std::shared_ptr<DaemonGate> gate_;
};

class RuleState;
struct RuleStore;

/// A rule's watcher on the status of one of its sources. It lives inside
/// its RuleState; the source holds it through a shared_ptr that shares the
/// ownership of the network's RuleStore, so the state lives as long as any
/// source may notify.
class RuleWatcher final : public Watcher {
 public:
  RuleWatcher(RuleState* rule, size_t index) : rule_(rule), index_(static_cast<uint32_t>(index)) {}
  void onChange(const ChangeEvent& ev) override;

 private:
  friend class RuleState;
  RuleState* rule_;
  uint32_t index_;
  bool seen_ = false;  // guarded by the rule's lock: the event since it last fired
};

/// The state of one temporal rule (its join) with everything of the rule
/// it keeps, in one piece of its network's RuleStore: the fixed part, then
/// one watcher per source, the sources, targets and unless_activated
/// instances, and the description's characters (a mission has millions of
/// rules; before, each was an allocation and three vectors and a string).
class RuleState {
 public:
  /// The bytes a RuleState for `rule` needs after itself.
  static size_t extraBytes(const TemporalRule& rule);
  /// Copies `rule` into the extraBytes(rule) bytes that follow it.
  RuleState(RuleStore& store, const TemporalRule& rule);
  ~RuleState();
  RuleState(const RuleState&) = delete;
  RuleState& operator=(const RuleState&) = delete;
  void onSourceEvent(size_t index, const StatusTransition& tr, Time t);
  Span<BehaviourInstance* const> sources() const { return {sourcesAt(), n_sources_}; }
  /// The watcher on source i (its address does not change).
  RuleWatcher& watcher(size_t i) { return watchers()[i]; }
  RuleStore& store() const { return store_; }

 private:
  void fire(Time t);
  bool cancelled() const;
  // The parts that follow the state, in the order of extraBytes (addresses
  // computed, not stored: a mission has millions of rules).
  RuleWatcher* watchers() const {
    return reinterpret_cast<RuleWatcher*>(const_cast<RuleState*>(this) + 1);
  }
  BehaviourInstance** sourcesAt() const {
    return reinterpret_cast<BehaviourInstance**>(watchers() + n_sources_);
  }
  Span<BehaviourInstance* const> targets() const { return {sourcesAt() + n_sources_, n_targets_}; }
  Span<BehaviourInstance* const> unlessActivated() const {
    return {sourcesAt() + n_sources_ + n_targets_, n_unless_};
  }
  std::string_view description() const {
    return {reinterpret_cast<const char*>(sourcesAt() + n_sources_ + n_targets_ + n_unless_),
            n_description_};
  }

  RuleStore& store_;  // its group's; the runtime is store_.rt
  const Duration delay_;
  std::mutex lock_;
  uint32_t count_ = 0;  // guarded by lock_: sources seen since the rule last fired
  const uint32_t n_sources_, n_targets_, n_unless_, n_description_;
  const RuleEvent event_;
  const RuleAction action_;
  const RuleGuard guard_;
};

/// A group's rule states. The status watchers of the rules hold the store
/// (their shared_ptrs alias one shared_ptr to it), so every state lives as
/// long as a status representation, or a notification in flight, may
/// notify it, and all go together: when the group is removed, or with the
/// last such notification after that.
struct RuleStore {
  RuleStore(Runtime& runtime, GroupId id) : rt(runtime), group(id), removable(id != 0) {}
  Runtime& rt;
  const GroupId group;
  const bool removable;  // not group 0: watcher calls go through the gate
  /// Closed by removeGroup first: no rule of the group acts afterwards
  /// (watcher calls and delayed activations check it; group 0's watchers,
  /// never disarmed, skip it).
  DaemonGate gate;
  std::mutex lock;  // serialises adding to `rules` (a leaf lock)
  Pool<RuleState> rules;
};

/// A group of instances and rules (Network::addGroup), in memory of its own:
/// removeGroup frees it. Group 0 is the network's.
struct Group {
  Group(Runtime& rt, GroupId group)
      : id(group), removable(group != 0), rules(std::make_shared<RuleStore>(rt, group)) {}
  const GroupId id;
  const bool removable;
  /// Set by removeGroup once its rules, timers and daemons are closed:
  /// nothing of the group is activated or re-armed, sends inhibitions or
  /// runs a cycle (a pending onEnd still runs).
  std::atomic<bool> closing{false};
  /// removeGroup has begun (addInstance, addRule and removeGroup refuse it).
  std::atomic<bool> removing{false};
  /// Removable groups: instances queued or running (each counted from the
  /// request that queued it to the end of its run; removeGroup waits for 0).
  std::atomic<int64_t> tasks{0};
  /// The group's instances, in order of creation (guarded by structure_lock_).
  Pool<BehaviourInstance> instances;
  /// Its daemons' gate, also held by Network::start while it arms the group.
  std::shared_ptr<DaemonGate> daemons = std::make_shared<DaemonGate>();
  std::shared_ptr<RuleStore> rules;
};

/// A number representation the network made for an instance ("<id>.<param>",
/// Runtime::addInstance), told apart from the user's by its type: removeGroup
/// takes it out of the table, and leaves those added by addRepresentation.
class OwnNumber final : public SimpleRepresentation {
 public:
  using SimpleRepresentation::SimpleRepresentation;
};

/// Everything a network's instances share.
class Runtime {
 public:
  explicit Runtime(NetworkOptions options);
  ~Runtime();

  Clock& clock() { return *clock_; }
  Executor& executor() { return *executor_; }
  TimerService& timers() { return *timers_; }
  ExceptionQueue& exceptions() { return *exceptions_; }

  /// Emits a transition into the trace (call with the instance's status lock held).
  void traceTransition(const BehaviourInstance& inst, const StatusTransition& tr, Time t);
  /// Emits an exception record into the trace.
  void traceException(const ExceptionRecord& rec);
  void raise(ExceptionRecord rec, std::string_view writer);

  /// Network::addInstance: from `cfg`, moving what the instance keeps out of
  /// `*movable` when that is non-null (then it is `&cfg`).
  BehaviourInstance& addInstance(const std::string& behaviour, const InstanceConfig& cfg,
                                 InstanceConfig* movable);

  /// Instances currently registered under the given behaviour types and ids.
  std::vector<BehaviourInstance*> resolve(const std::vector<std::string>& types,
                                          const std::vector<std::string>& ids);
  /// A newly added instance starts inhibited by every instance that holds
  /// its inhibitions now and names its type or id (docs/runtime.md).
  void inheritInhibitions(BehaviourInstance& inst);

  void countCycle() { cycles_.fetch_add(1, std::memory_order_relaxed); }

  NetworkOptions options_;
  Network* network_ = nullptr;
  std::shared_ptr<Clock> clock_;
  const BehaviourRegistry* registry_;
  IdleMonitor idle_;
  std::shared_ptr<ExceptionQueue> exceptions_;

  // Structure; guarded by structure_lock_ (never held while taking another lock).
  mutable std::shared_mutex structure_lock_;
  // Hashed: a compiled mission adds a million instances and number
  // representations, and an ordered map's string compares dominated building
  // it. representations() sorts by name, which is the order it has always had.
  // Keys view the name the value owns (a representation's name, an
  // instance's id), which lives as long as the entry.
  struct RepName {
    std::string_view operator()(const std::shared_ptr<Representation>& r) const {
      return r->name();
    }
  };
  struct InstanceId {
    std::string_view operator()(const BehaviourInstance* i) const;
  };
  NameTable<std::shared_ptr<Representation>, RepName> reps_;
  // The groups by id; each keeps its instances in order of creation, in
  // memory of its own (see Arena). Destroyed explicitly by ~Runtime, before
  // reps_.
  std::map<GroupId, std::unique_ptr<Group>> groups_;
  Group* group0_ = nullptr;  // groups_[0]
  // The group addInstance used last (written under the exclusive lock):
  // a compiled mission adds its million instances to one group.
  Group* recent_group_ = nullptr;
  GroupId next_group_ = 1;
  /// The group `id` unless it is unknown or being removed (structure_lock_ held).
  Group* groupLocked(GroupId id) const {
    if (id == 0) return group0_;
    Group* g = recent_group_;
    if (g == nullptr || g->id != id) {
      auto it = groups_.find(id);
      if (it == groups_.end()) return nullptr;
      g = it->second.get();
    }
    return g->removing.load(std::memory_order_relaxed) ? nullptr : g;
  }
  /// Removes the instances' daemons from their input representations, one
  /// pass per representation, and forgets them.
  static void detachDaemons(const std::vector<BehaviourInstance*>& instances);
  NameTable<BehaviourInstance*, InstanceId> by_id_;
  std::map<std::string, std::vector<BehaviourInstance*>, std::less<>> by_type_;
  // by_type_'s list of each behaviour type instantiated so far, by manifest
  // (registry entries are never removed): no string compares per instance.
  std::unordered_map<const BehaviourManifest*, std::vector<BehaviourInstance*>*> by_manifest_;
  // The last entry used (lists are never erased): runs of one type skip the lookup.
  const BehaviourManifest* recent_manifest_ = nullptr;
  std::vector<BehaviourInstance*>* recent_list_ = nullptr;
  std::map<std::string, uint64_t, std::less<>> type_counter_;

  // Serialises sending and releasing inhibitions network-wide (taken before
  // status locks and the shared structure lock; never while a status lock is held).
  std::mutex inhibition_lock_;
  /// The activations that have sent their inhibitions and not released
  /// them yet (instance, epoch), under inhibition_lock_; their number is
  /// also in holder_count_, for addInstance to skip the lock when it is 0.
  std::vector<std::pair<BehaviourInstance*, uint32_t>> holders_;
  std::atomic<size_t> holder_count_{0};
  std::mutex trace_lock_;  // a leaf lock: nothing is taken while it is held
  uint64_t trace_seq_ = 0;
  std::atomic<uint64_t> transitions_{0};
  std::atomic<uint64_t> cycles_{0};
  /// Exceptions that escaped a task, a timer callback or a trace sink (bad_alloc, ...).
  std::atomic<uint64_t> internal_errors_{0};

  // Stopped explicitly by ~Runtime (timers first: they submit to the
  // executor) before the instances go.
  std::unique_ptr<Executor> executor_;
  std::unique_ptr<TimerService> timers_;
};

/// While one lives on a thread, changes made on that thread are queued and
/// delivered to their watchers when the outermost scope ends. Used around
/// code that holds a lock, so that watchers never run under it.
class DispatchScope {
 public:
  DispatchScope();
  ~DispatchScope();
  DispatchScope(const DispatchScope&) = delete;
  DispatchScope& operator=(const DispatchScope&) = delete;

 private:
  bool owner_;
};

/// Exceptions thrown by watchers so far (process-wide); the dispatch catches
/// them so that one faulty watcher cannot stop the others or the writer.
uint64_t watcherErrors();

/// Delivers a change to the representation's watchers. Nested changes made by
/// watchers are queued and delivered by the outermost call in this thread
/// (a trampoline), so cascades of rules never recurse deeply.
void dispatchToWatchers(const Representation& rep, const ChangeEvent& ev);

}  // namespace detail
}  // namespace sstar
