#include "sstar_mission/watchdog.h"

namespace sstar::mission {

SensorWatchdog::Entry* SensorWatchdog::find(const std::string& name) {
  for (auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

void SensorWatchdog::watch(const std::string& name, Duration stale_after, std::optional<Time> from) {
  if (stale_after.count() <= 0) return;
  if (Entry* e = find(name)) {
    e->limit = stale_after;
    return;
  }
  Entry e;
  e.name = name;
  e.limit = stale_after;
  e.last = from.value_or(Time(0));
  e.started = from.has_value();
  entries_.push_back(e);
}

void SensorWatchdog::start(const std::string& name, Time now) {
  Entry* e = find(name);
  if (e == nullptr || e->started) return;
  e->started = true;
  e->last = now;
}

bool SensorWatchdog::waiting(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return !e.started;
  }
  return false;
}

void SensorWatchdog::fed(const std::string& name, Time now) {
  Entry* e = find(name);
  if (e == nullptr) return;
  if (!e->started || now > e->last) e->last = now;
  e->started = true;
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
    if (e.started && !e.stale && now - e.last > e.limit) {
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
