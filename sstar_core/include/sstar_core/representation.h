// Representations: named, typed, versioned data shared by behaviours
// (thesis 4.1.3, 5.1.1-5.1.3; DESIGN section 4).
//
// Each representation carries a value, a version number incremented by every
// write, the timestamp of the last write and the writer's name. Many readers or
// one writer at a time: access goes through scoped handles (ReadHandle,
// WriteHandle) that hold a reader/writer lock for their lifetime; the lock
// itself is never exposed. A reader never sees a half-written update.
//
// A representation exposes named scalar fields (e.g. the proximity sensor's
// "min_range") that predicates, symbols and the ROS mirror address by name.
//
// A change wakes exactly the watchers registered on the representation: the
// daemons of the behaviours it triggers and the temporal rules that observe a
// status representation. Watchers are called after the write lock has been
// released (see "Locking rules" in docs/runtime.md).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "sstar_core/time.h"
#include "sstar_core/value.h"

namespace sstar {

class Representation;
struct StatusTransition;
struct ChangeEvent;
namespace detail {
void dispatchToWatchers(const Representation& rep, const ChangeEvent& ev);
}

/// What a watcher learns of a change.
struct ChangeEvent {
  const Representation* rep = nullptr;
  uint64_t version = 0;
  Time stamp{0};
  /// Non-null for changes of a behaviour status representation; valid only
  /// during the onChange call.
  const StatusTransition* transition = nullptr;
};

/// Something woken by representation changes (daemons, temporal rules).
/// onChange runs in the thread that made the change, with no runtime lock
/// held; it must be short and must not block.
class Watcher {
 public:
  virtual ~Watcher() = default;
  virtual void onChange(const ChangeEvent& event) = 0;
};

/// Version, stamp and writer of the last write.
struct RepresentationMeta {
  uint64_t version = 0;
  Time stamp{0};
  std::string writer;
};

class Representation {
 public:
  Representation(std::string name, std::string type);
  virtual ~Representation();
  Representation(const Representation&) = delete;
  Representation& operator=(const Representation&) = delete;

  const std::string& name() const { return name_; }
  const std::string& type() const { return *type_; }

  /// Current version, without locking (0 = never written).
  uint64_t version() const { return version_.load(std::memory_order_acquire); }
  RepresentationMeta meta() const;

  /// Names of the fields this representation exposes.
  virtual std::vector<std::string> fieldNames() const = 0;
  bool hasField(std::string_view name) const;
  /// One field's value, read under the read lock; nullopt for an unknown name.
  std::optional<Value> field(std::string_view name) const;
  /// A consistent snapshot of every field and the meta data (one read lock).
  std::vector<std::pair<std::string, Value>> fields(RepresentationMeta* meta = nullptr) const;

  /// Watchers are held by shared_ptr; a notification in flight keeps the
  /// watcher alive. Adding or removing is safe while the network runs.
  /// Adding is amortised O(1); removing is O(watchers), so remove many at
  /// once with removeWatchersIf.
  void addWatcher(std::shared_ptr<Watcher> watcher);
  /// A hint ahead of addWatcher (building a big network): starts fetching
  /// the memory it touches first. Changes nothing.
  void prefetchWatchers() const noexcept {
    __builtin_prefetch(&watchers_lock_, 1);
    __builtin_prefetch(&watchers_, 1);
  }
  void removeWatcher(const Watcher* watcher);
  /// Removes every watcher for which `pred` is true; returns how many.
  size_t removeWatchersIf(const std::function<bool(const Watcher*)>& pred);
  size_t watcherCount() const;

  /// An immutable snapshot of the watchers. Appending never disturbs a
  /// snapshot: it only writes slots past every snapshot's size, or copies to
  /// a larger buffer.
  class WatcherList {
   public:
    WatcherList() = default;
    WatcherList(const WatcherList& o) noexcept;
    WatcherList(WatcherList&& o) noexcept : buffer_(o.buffer_), size_(o.size_) {
      o.buffer_ = nullptr;
      o.size_ = 0;
    }
    WatcherList& operator=(const WatcherList& o) noexcept;
    WatcherList& operator=(WatcherList&& o) noexcept;
    ~WatcherList();
    size_t size() const { return size_; }
    Watcher& operator[](size_t i) const { return *buffer_->slots()[i]; }

   private:
    friend class Representation;
    /// The slots after a reference count and the capacity, in one
    /// allocation: a compiled mission has a million status representations
    /// with watchers, and a shared_ptr to an array would be two each.
    struct Buffer {
      std::atomic<size_t> refs{1};
      size_t capacity = 0;
      std::shared_ptr<Watcher>* slots() {
        return reinterpret_cast<std::shared_ptr<Watcher>*>(this + 1);
      }
      /// A buffer of `capacity` empty slots, referenced once.
      static Buffer* make(size_t capacity);
      /// Drops one reference; the last one frees the buffer and its slots.
      static void release(Buffer* b) noexcept;
    };
    static_assert(sizeof(Buffer) % alignof(std::shared_ptr<Watcher>) == 0, "slots follow it");
    /// Replaces the buffer with `b`, taking over its reference.
    void reset(Buffer* b, size_t size) noexcept;
    Buffer* buffer_ = nullptr;
    size_t size_ = 0;
  };

 protected:
  /// Field access for subclasses; called with rw_ held (shared or exclusive).
  virtual std::optional<Value> fieldLocked(std::string_view name) const = 0;
  virtual void fieldsLocked(std::vector<std::pair<std::string, Value>>& out) const = 0;

  /// A type name that lives as long as the program (see
  /// TypedRepresentation::defaultType): shared, not copied. A compiled
  /// mission has a million status representations, and their type name is
  /// longer than std::string's small buffer.
  struct SharedType {
    const std::string* name;
  };
  Representation(std::string name, SharedType type);

  /// Records a write; call with rw_ held exclusively. Returns the new version.
  uint64_t commitLocked(std::string_view writer, Time stamp);
  /// The last write's stamp; call with rw_ held.
  Time stampLocked() const { return stamp_; }
  /// Tells the watchers; call after releasing rw_.
  void publish(uint64_t version, Time stamp, const StatusTransition* transition = nullptr) const;

  mutable std::shared_mutex rw_;

 private:
  friend void detail::dispatchToWatchers(const Representation& rep, const ChangeEvent& ev);
  WatcherList watchersSnapshot() const;

  const std::string name_;
  const std::string own_type_;     // empty when the type name is shared
  const std::string* const type_;  // own_type_ or a SharedType's name
  std::atomic<uint64_t> version_{0};
  Time stamp_{0};
  std::string writer_;
  mutable std::mutex watchers_lock_;
  WatcherList watchers_;  // guarded by watchers_lock_
};

/// Named scalar fields of a representation type: a list of (name, getter).
template <class T>
class FieldTable {
 public:
  using Getter = std::function<Value(const T&)>;
  FieldTable() = default;
  FieldTable(std::initializer_list<std::pair<std::string, Getter>> fields) : fields_(fields) {}
  template <class M, class U = T, std::enable_if_t<std::is_class_v<U>, int> = 0>
  FieldTable& add(std::string name, M U::*member) {
    fields_.emplace_back(std::move(name), [member](const T& v) { return Value(v.*member); });
    return *this;
  }
  FieldTable& add(std::string name, Getter getter) {
    fields_.emplace_back(std::move(name), std::move(getter));
    return *this;
  }
  const std::vector<std::pair<std::string, Getter>>& entries() const { return fields_; }

 private:
  std::vector<std::pair<std::string, Getter>> fields_;
};

/// Specialise for each representation value type:
///   template <> struct sstar::RepresentationTraits<Proximity> {
///     static const char* typeName() { return "Proximity"; }
///     static FieldTable<Proximity> fields() { return FieldTable<Proximity>().add("min_range",
///     &Proximity::min_range); }
///   };
/// The primary template serves plain scalars (double, bool, int64_t, std::string)
/// with one field "value"; other types get no fields and their C++ type name.
template <class T>
struct RepresentationTraits {
  static const char* typeName() {
    if constexpr (std::is_same_v<T, double>) return "number";
    if constexpr (std::is_same_v<T, bool>) return "bool";
    if constexpr (std::is_same_v<T, int64_t>) return "int";
    if constexpr (std::is_same_v<T, std::string>) return "string";
    return typeid(T).name();
  }
  static FieldTable<T> fields() {
    if constexpr (std::is_constructible_v<Value, const T&>) {
      return FieldTable<T>{{"value", [](const T& v) { return Value(v); }}};
    } else {
      return FieldTable<T>{};
    }
  }
};

template <class T>
class TypedRepresentation;

/// Shared (read) access for the handle's lifetime. Do not keep handles across
/// cycles, and do not take a second handle while holding one (docs/runtime.md).
template <class T>
class ReadHandle {
 public:
  const T& operator*() const { return *value_; }
  const T* operator->() const { return value_; }
  const T& get() const { return *value_; }

 private:
  friend class TypedRepresentation<T>;
  ReadHandle(std::shared_mutex& m, const T* v) : lock_(m), value_(v) {}
  std::shared_lock<std::shared_mutex> lock_;
  const T* value_;
};

/// Exclusive (write) access. On destruction the write is committed: version
/// incremented, stamp and writer recorded, lock released, then watchers told.
template <class T>
class WriteHandle {
 public:
  WriteHandle(WriteHandle&& o) noexcept
      : rep_(o.rep_), lock_(std::move(o.lock_)), writer_(o.writer_), stamp_(o.stamp_) {
    o.rep_ = nullptr;
  }
  WriteHandle& operator=(WriteHandle&&) = delete;
  ~WriteHandle() { commit(); }

  T& operator*() { return rep_->value_; }
  T* operator->() { return &rep_->value_; }
  T& get() { return rep_->value_; }

  /// Commits now instead of at destruction; the handle becomes empty.
  void commit() {
    if (rep_ == nullptr) return;
    TypedRepresentation<T>* rep = rep_;
    rep_ = nullptr;
    uint64_t version = rep->commitWrite(writer_, stamp_);
    lock_.unlock();
    rep->publishWrite(version, stamp_);
  }

 private:
  friend class TypedRepresentation<T>;
  WriteHandle(TypedRepresentation<T>* rep, std::string_view writer, Time stamp)
      : rep_(rep), lock_(rep->rw_), writer_(writer), stamp_(stamp) {}
  TypedRepresentation<T>* rep_;
  std::unique_lock<std::shared_mutex> lock_;
  std::string_view writer_;
  Time stamp_;
};

/// A representation holding a value of type T.
template <class T>
class TypedRepresentation : public Representation {
 public:
  /// Of type RepresentationTraits<T>::typeName().
  explicit TypedRepresentation(std::string name, T initial = T{})
      : Representation(std::move(name), SharedType{&defaultType()}), value_(std::move(initial)) {}
  explicit TypedRepresentation(std::string name, T initial, std::string type)
      : Representation(std::move(name), std::move(type)), value_(std::move(initial)) {}

  ReadHandle<T> read() const { return ReadHandle<T>(rw_, &value_); }
  /// `writer` must outlive the handle (it is copied at commit).
  WriteHandle<T> write(std::string_view writer, Time stamp) {
    return WriteHandle<T>(this, writer, stamp);
  }

  /// Copy of the value (read lock held for the copy only).
  T get() const {
    std::shared_lock<std::shared_mutex> lock(rw_);
    return value_;
  }
  void set(T value, std::string_view writer, Time stamp) {
    auto h = write(writer, stamp);
    *h = std::move(value);
  }

  std::vector<std::string> fieldNames() const override {
    std::vector<std::string> names;
    for (const auto& f : table().entries()) names.push_back(f.first);
    return names;
  }

 protected:
  std::optional<Value> fieldLocked(std::string_view name) const override {
    for (const auto& f : table().entries()) {
      if (f.first == name) return f.second(value_);
    }
    return std::nullopt;
  }
  void fieldsLocked(std::vector<std::pair<std::string, Value>>& out) const override {
    for (const auto& f : table().entries()) out.emplace_back(f.first, f.second(value_));
  }
  virtual uint64_t commitWrite(std::string_view writer, Time stamp) {
    return commitLocked(writer, stamp);
  }
  virtual void publishWrite(uint64_t version, Time stamp) const { publish(version, stamp); }

  /// RepresentationTraits<T>::typeName() as a string made once and never
  /// destroyed (a representation may outlive static destruction).
  static const std::string& defaultType() {
    static const std::string* const t = new std::string(RepresentationTraits<T>::typeName());
    return *t;
  }

  static const FieldTable<T>& table() {
    static const FieldTable<T> t = RepresentationTraits<T>::fields();
    return t;
  }

  T value_;

 private:
  friend class WriteHandle<T>;
};

/// A number from a mission (thesis 5.1.1): a representation with field "value".
using SimpleRepresentation = TypedRepresentation<double>;

/// Non-template face of a fusing representation, so the runtime can withdraw
/// an instance's contribution when it ends or is inhibited.
class Fusing {
 public:
  virtual ~Fusing() = default;
  virtual void retract(std::string_view writer, Time stamp) = 0;
};

/// A representation whose value is its base value plus the sum of its writers'
/// contributions (thesis 5.5.5: GoToTarget and MaintainSafeDistance both add
/// wheel-speed offsets to the locomotor). Each writer's cycle replaces that
/// writer's contribution; the runtime retracts it when the writing instance
/// ends or is inhibited. Plain writes set the base. T needs T{} as zero and
/// `T operator+(const T&, const T&)`.
template <class T>
class FusingRepresentation : public TypedRepresentation<T>, public Fusing {
 public:
  explicit FusingRepresentation(std::string name, T base = T{})
      : TypedRepresentation<T>(std::move(name), base), base_(base) {}
  explicit FusingRepresentation(std::string name, T base, std::string type)
      : TypedRepresentation<T>(std::move(name), base, std::move(type)), base_(base) {}

  /// Replaces `writer`'s contribution and recomputes the value.
  void contribute(std::string_view writer, const T& delta, Time stamp) {
    uint64_t version;
    {
      std::unique_lock<std::shared_mutex> lock(this->rw_);
      bool found = false;
      for (auto& c : contributions_) {
        if (c.first == writer) {
          c.second = delta;
          found = true;
          break;
        }
      }
      if (!found) contributions_.emplace_back(std::string(writer), delta);
      recomputeLocked();
      version = this->commitLocked(writer, stamp);
    }
    this->publish(version, stamp);
  }

  void retract(std::string_view writer, Time stamp) override {
    uint64_t version;
    {
      std::unique_lock<std::shared_mutex> lock(this->rw_);
      auto it = contributions_.begin();
      for (; it != contributions_.end() && it->first != writer; ++it) {
      }
      if (it == contributions_.end()) return;
      contributions_.erase(it);
      recomputeLocked();
      version = this->commitLocked(writer, stamp);
    }
    this->publish(version, stamp);
  }

  size_t contributors() const {
    std::shared_lock<std::shared_mutex> lock(this->rw_);
    return contributions_.size();
  }
  T base() const {
    std::shared_lock<std::shared_mutex> lock(this->rw_);
    return base_;
  }

 protected:
  // A plain write through a WriteHandle edits value_; treat it as the new base.
  uint64_t commitWrite(std::string_view writer, Time stamp) override {
    base_ = this->value_;
    recomputeLocked();
    return this->commitLocked(writer, stamp);
  }

 private:
  void recomputeLocked() {
    T sum = base_;
    for (const auto& c : contributions_) sum = sum + c.second;
    this->value_ = sum;
  }
  T base_;
  std::vector<std::pair<std::string, T>> contributions_;
};

}  // namespace sstar
