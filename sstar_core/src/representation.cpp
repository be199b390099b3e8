#include "sstar_core/representation.h"

#include <algorithm>
#include <deque>
#include <new>

#include "runtime.h"
#include "sstar_core/status.h"

namespace sstar {

Representation::Representation(std::string name, std::string type)
    : name_(std::move(name)), own_type_(std::move(type)), type_(&own_type_) {}

Representation::Representation(std::string name, SharedType type)
    : name_(std::move(name)), type_(type.name) {}

Representation::~Representation() = default;

RepresentationMeta Representation::meta() const {
  std::shared_lock<std::shared_mutex> lock(rw_);
  return RepresentationMeta{version_.load(std::memory_order_relaxed), stamp_, writer_};
}

bool Representation::hasField(std::string_view name) const {
  auto names = fieldNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::optional<Value> Representation::field(std::string_view name) const {
  std::shared_lock<std::shared_mutex> lock(rw_);
  return fieldLocked(name);
}

std::vector<std::pair<std::string, Value>> Representation::fields(RepresentationMeta* meta) const {
  std::vector<std::pair<std::string, Value>> out;
  std::shared_lock<std::shared_mutex> lock(rw_);
  fieldsLocked(out);
  if (meta != nullptr)
    *meta = RepresentationMeta{version_.load(std::memory_order_relaxed), stamp_, writer_};
  return out;
}

uint64_t Representation::commitLocked(std::string_view writer, Time stamp) {
  stamp_ = stamp;
  if (writer_ != writer) writer_.assign(writer.data(), writer.size());
  uint64_t v = version_.load(std::memory_order_relaxed) + 1;
  version_.store(v, std::memory_order_release);
  return v;
}

Representation::WatcherList::Buffer* Representation::WatcherList::Buffer::make(size_t capacity) {
  void* p = ::operator new(sizeof(Buffer) + capacity * sizeof(std::shared_ptr<Watcher>));
  auto* b = new (p) Buffer;
  b->capacity = capacity;
  for (size_t i = 0; i < capacity; ++i) new (b->slots() + i) std::shared_ptr<Watcher>();
  return b;
}

void Representation::WatcherList::Buffer::release(Buffer* b) noexcept {
  // acq_rel: the last owner sees every write the other owners made.
  if (b == nullptr || b->refs.fetch_sub(1, std::memory_order_acq_rel) != 1) return;
  for (size_t i = 0; i < b->capacity; ++i) b->slots()[i].~shared_ptr();
  b->~Buffer();
  ::operator delete(b);
}

Representation::WatcherList::WatcherList(const WatcherList& o) noexcept
    : buffer_(o.buffer_), size_(o.size_) {
  if (buffer_ != nullptr) buffer_->refs.fetch_add(1, std::memory_order_relaxed);
}

Representation::WatcherList& Representation::WatcherList::operator=(const WatcherList& o) noexcept {
  if (o.buffer_ != nullptr) o.buffer_->refs.fetch_add(1, std::memory_order_relaxed);
  reset(o.buffer_, o.size_);
  return *this;
}

Representation::WatcherList& Representation::WatcherList::operator=(WatcherList&& o) noexcept {
  if (this == &o) return *this;
  reset(o.buffer_, o.size_);
  o.buffer_ = nullptr;
  o.size_ = 0;
  return *this;
}

Representation::WatcherList::~WatcherList() { Buffer::release(buffer_); }

void Representation::WatcherList::reset(Buffer* b, size_t size) noexcept {
  Buffer::release(buffer_);
  buffer_ = b;
  size_ = size;
}

void Representation::addWatcher(std::shared_ptr<Watcher> watcher) {
  std::lock_guard<std::mutex> lock(watchers_lock_);
  WatcherList& w = watchers_;
  if (w.buffer_ == nullptr || w.size_ == w.buffer_->capacity) {
    // Full (or none yet): copy into a buffer twice as large. Snapshots keep
    // the old buffer alive for as long as they need it.
    auto* bigger = WatcherList::Buffer::make(std::max<size_t>(4, 2 * w.size_));
    for (size_t i = 0; i < w.size_; ++i) bigger->slots()[i] = w.buffer_->slots()[i];
    w.reset(bigger, w.size_);
  }
  // Slot size_ is beyond every snapshot taken so far: no reader touches it.
  w.buffer_->slots()[w.size_] = std::move(watcher);
  ++w.size_;
}

size_t Representation::removeWatchersIf(const std::function<bool(const Watcher*)>& pred) {
  std::lock_guard<std::mutex> lock(watchers_lock_);
  WatcherList& w = watchers_;
  size_t kept = 0;
  // Held by a list until it replaces the old one (`pred` may throw).
  WatcherList fresh;
  fresh.reset(WatcherList::Buffer::make(std::max<size_t>(4, w.size_)), 0);
  for (size_t i = 0; i < w.size_; ++i) {
    if (!pred(w.buffer_->slots()[i].get())) fresh.buffer_->slots()[kept++] = w.buffer_->slots()[i];
  }
  size_t removed = w.size_ - kept;
  if (removed == 0) return 0;
  // A new buffer: snapshots of the old one stay intact.
  fresh.size_ = kept;
  w = std::move(fresh);
  return removed;
}

void Representation::removeWatcher(const Watcher* watcher) {
  removeWatchersIf([watcher](const Watcher* w) { return w == watcher; });
}

size_t Representation::watcherCount() const {
  std::lock_guard<std::mutex> lock(watchers_lock_);
  return watchers_.size_;
}

Representation::WatcherList Representation::watchersSnapshot() const {
  std::lock_guard<std::mutex> lock(watchers_lock_);
  return watchers_;
}

void Representation::publish(uint64_t version, Time stamp,
                             const StatusTransition* transition) const {
  ChangeEvent ev{this, version, stamp, transition};
  detail::dispatchToWatchers(*this, ev);
}

namespace detail {
namespace {
// Pending deliveries of this thread's dispatch. A watcher that changes a
// representation lands here and is delivered after the current watcher
// returns, breadth-first, so a cascade never nests.
struct Pending {
  Representation::WatcherList watchers;
  ChangeEvent ev;
  bool has_transition;
  StatusTransition transition;
};
struct DispatchState {
  bool active = false;
  std::deque<Pending> queue;
};
std::atomic<uint64_t> g_watcher_errors{0};

void deliver(const Representation::WatcherList& watchers, const ChangeEvent& ev) {
  for (size_t i = 0; i < watchers.size(); ++i) {
    try {
      watchers[i].onChange(ev);
    } catch (...) {
      g_watcher_errors.fetch_add(1);
    }
  }
}

DispatchState& dispatchState() {
  thread_local DispatchState state;
  return state;
}
}  // namespace

DispatchScope::DispatchScope() : owner_(!dispatchState().active) {
  if (owner_) dispatchState().active = true;
}

DispatchScope::~DispatchScope() {
  if (!owner_) return;
  DispatchState& d = dispatchState();
  while (!d.queue.empty()) {
    Pending p = std::move(d.queue.front());
    d.queue.pop_front();
    if (p.has_transition) p.ev.transition = &p.transition;
    deliver(p.watchers, p.ev);
  }
  d.active = false;
}

uint64_t watcherErrors() { return g_watcher_errors.load(); }

void dispatchToWatchers(const Representation& rep, const ChangeEvent& ev) {
  Representation::WatcherList watchers = rep.watchersSnapshot();
  if (watchers.size() == 0) return;
  DispatchState& d = dispatchState();
  if (d.active) {
    Pending p{std::move(watchers), ev, ev.transition != nullptr, {}};
    if (p.has_transition) p.transition = *ev.transition;
    p.ev.transition = nullptr;
    d.queue.push_back(std::move(p));
    return;
  }
  DispatchScope scope;
  deliver(watchers, ev);
}

}  // namespace detail

}  // namespace sstar
