// Stale-sensor detection for the executive (docs/executive.md, "Safety"):
// each sensor binding has a time within which a message must arrive; a
// sensor that misses it is stale until its next message. ROS-free: the node
// feeds it ROS time.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sstar_core/time.h"

namespace sstar::mission {

class SensorWatchdog {
 public:
  /// Watches `name`, which must deliver within `stale_after` (<= 0: not
  /// watched). It has that long for its first message, counted from `from`
  /// (the node's start); without `from`, the count starts with start() or
  /// the first message, and until then the sensor cannot go stale.
  void watch(const std::string& name, Duration stale_after, std::optional<Time> from);
  /// The count for the first message of `name` starts at `now` (say, its
  /// publisher has connected), if it has not started already.
  void start(const std::string& name, Time now);
  /// Whether `name` is watched and its count has not started.
  bool waiting(const std::string& name) const;
  /// A message of `name` arrived at `now`.
  void fed(const std::string& name, Time now);

  struct Change {
    std::string name;
    bool stale = false;     ///< true: went stale; false: fresh again
    Duration silent{0};     ///< how long it had been silent (stale changes)
    bool wall = false;      ///< free for the caller (the node marks wall-time changes)
  };
  /// What changed since the last check, at time `now`.
  std::vector<Change> check(Time now);
  /// Whether any watched sensor is stale now (as of the last check or feed).
  bool anyStale() const;
  std::vector<std::string> staleSensors() const;

 private:
  struct Entry {
    std::string name;
    Duration limit{0};
    Time last{0};
    bool started = true;  ///< false: no count yet (watch() without `from`)
    bool stale = false;
    bool recovered = false;  ///< fed since it went stale; reported by check()
  };
  Entry* find(const std::string& name);
  std::vector<Entry> entries_;
};

}  // namespace sstar::mission
