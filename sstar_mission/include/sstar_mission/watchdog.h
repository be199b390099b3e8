// Stale-sensor detection for the executive (docs/executive.md, "Safety"):
// each sensor binding has a time within which a message must arrive; a
// sensor that misses it is stale until its next message. ROS-free: the node
// feeds it ROS time.
#pragma once

#include <string>
#include <vector>

#include "sstar_core/time.h"

namespace sstar::mission {

class SensorWatchdog {
 public:
  /// Watches `name`, which must deliver within `stale_after` (<= 0: not
  /// watched). A sensor counts from `now` (the node's start): it has that
  /// long for its first message.
  void watch(const std::string& name, Duration stale_after, Time now);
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
    bool stale = false;
    bool recovered = false;  ///< fed since it went stale; reported by check()
  };
  Entry* find(const std::string& name);
  std::vector<Entry> entries_;
};

}  // namespace sstar::mission
