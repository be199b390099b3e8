#include "sstar_mission/watchdog.h"

namespace sstar::mission {

SensorWatchdog::Entry* SensorWatchdog::find(const std::string& name) {
  for (auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

void SensorWatchdog::watch(const std::string& name, Duration stale_after, Time now) {
  if (stale_after.count() <= 0) return;
  if (Entry* e = find(name)) {
    e->limit = stale_after;
    return;
  }
  entries_.push_back(Entry{name, stale_after, now, false, false});
}

void SensorWatchdog::fed(const std::string& name, Time now) {
  Entry* e = find(name);
  if (e == nullptr) return;
  if (now > e->last) e->last = now;
  if (e->stale) {
    e->stale = false;
    e->recovered = true;
  }
}

std::vector<SensorWatchdog::Change> SensorWatchdog::check(Time now) {
  std::vector<Change> out;
  for (auto& e : entries_) {
    if (e.recovered) {
      e.recovered = false;
      out.push_back(Change{e.name, false, Duration(0)});
    }
    if (!e.stale && now - e.last > e.limit) {
      e.stale = true;
      out.push_back(Change{e.name, true, now - e.last});
    }
  }
  return out;
}

bool SensorWatchdog::anyStale() const {
  for (const auto& e : entries_) {
    if (e.stale) return true;
  }
  return false;
}

std::vector<std::string> SensorWatchdog::staleSensors() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) {
    if (e.stale) out.push_back(e.name);
  }
  return out;
}

}  // namespace sstar::mission
