// What the robot's behaviour files (behaviours.cpp, targets.cpp,
// landmarks.cpp) share: manifest building blocks, the mast's turning range
// and registration. Internal to sstar_mission_robot.
#pragma once

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "sstar_core/registry.h"
#include "sstar_mission/robot.h"

namespace sstar::robot::behaviour_util {

constexpr double kDeg = M_PI / 180.0;

/// How far the behaviours turn the mast either side: the rover's pan joint
/// stops at 170 degrees (urdf/urdf/sstar_rover.urdf); what is behind and to
/// the side is centred short of the stop.
constexpr double kMaxMastYaw = 160 * kDeg;

inline SlotSpec slot(const char* name, const char* type, const char* rep, bool trigger,
                     const char* what = "") {
  return SlotSpec{name, type, rep, trigger, what};
}
/// The input slot a number parameter binds.
inline SlotSpec numberSlot(const char* name) { return SlotSpec{name, "number", "", false, ""}; }
/// A number parameter binding the slot of its own name; the default is in `unit`.
inline ParamSpec numberParam(const char* name, const char* unit, double default_in_unit,
                             const char* what) {
  ParamSpec p;
  p.name = name;
  p.slot = name;
  p.kinds = kNumberArg;
  p.unit = unit;
  p.default_number = default_in_unit;
  p.description = what;
  return p;
}

/// A mast command that only turns (to `yaw`, wrapped and kept within
/// kMaxMastYaw): the other joints as measured.
inline MastTarget turnedTo(const MastState& m, double yaw) {
  MastTarget t;
  t.height = m.height;
  t.roll = m.roll;
  t.pitch = m.pitch;
  t.yaw = std::clamp(std::remainder(yaw, 2 * M_PI), -kMaxMastYaw, kMaxMastYaw);
  return t;
}

/// A name usable as a symbol or a representation: letters, digits and '_',
/// not starting with a digit.
inline bool validName(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

/// Registers each behaviour type that `registry` does not have yet.
template <class... B>
void registerMissing(BehaviourRegistry& registry) {
  ((registry.find(B::manifest().name) == nullptr ? registry.add<B>() : void()), ...);
}

}  // namespace sstar::robot::behaviour_util
