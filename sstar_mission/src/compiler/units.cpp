#include "sstar_mission/units.h"

#include <array>
#include <cmath>
#include <iterator>

namespace sstar::mission {

namespace {
std::string withArticle(const std::string& noun) {
  bool vowel = !noun.empty() && std::string("aeiou").find(noun[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + noun;
}
constexpr double kPi = 3.14159265358979323846;
constexpr UnitInfo kUnits[] = {
    {"", "dimensionless", 1.0},
    {"m", "length", 1.0},
    {"cm", "length", 0.01},
    {"mm", "length", 0.001},
    {"km", "length", 1000.0},
    {"rad", "angle", 1.0},
    {"deg", "angle", kPi / 180.0},
    {"s", "time", 1.0},
    {"ms", "time", 0.001},
    {"min", "time", 60.0},
    {"m/s", "speed", 1.0},
    {"cm/s", "speed", 0.01},
    {"rad/s", "angular speed", 1.0},
    {"deg/s", "angular speed", kPi / 180.0},
};
}  // namespace

const UnitInfo* findUnit(std::string_view name) {
  // Names with their lengths, so a lookup compares without measuring each.
  static const auto kNames = [] {
    std::array<std::string_view, std::size(kUnits)> names{};
    for (size_t i = 0; i < names.size(); ++i) names[i] = kUnits[i].name;
    return names;
  }();
  // Every number of a mission looks its unit up (twice, with the
  // parameter's): the first byte rules out most names without a call to
  // memcmp.
  if (name.empty()) return &kUnits[0];
  for (size_t i = 1; i < kNames.size(); ++i) {
    const std::string_view n = kNames[i];
    if (n.size() == name.size() && n[0] == name[0] && n == name) return &kUnits[i];
  }
  return nullptr;
}

std::vector<std::string> unitNames() {
  std::vector<std::string> out;
  for (const auto& u : kUnits) {
    if (*u.name != '\0') out.emplace_back(u.name);
  }
  return out;
}

std::optional<double> convertUnit(double value, std::string_view from, std::string_view to,
                                  std::string& error) {
  const UnitInfo* target = findUnit(to);
  if (target == nullptr) {
    error = "unknown unit '" + std::string(to) + "'";
    return std::nullopt;
  }
  if (from.empty()) return value;
  const UnitInfo* source = findUnit(from);
  if (source == nullptr) {
    error = "unknown unit '" + std::string(from) + "'";
    return std::nullopt;
  }
  if (std::string_view(source->dimension) != target->dimension) {
    if (*target->name == '\0') {
      error = "a plain number is expected here, not " + withArticle(source->dimension) + " in '" +
              std::string(from) + "'";
    } else {
      error = withArticle(target->dimension) + " is expected here (in '" + std::string(to) +
              "'), not " + withArticle(source->dimension) + " in '" + std::string(from) + "'";
    }
    return std::nullopt;
  }
  double out = value * source->to_si / target->to_si;
  if (!std::isfinite(out)) {
    error = "the value is out of range after conversion to '" + std::string(to) + "'";
    return std::nullopt;
  }
  return out;
}

double toSI(double value, std::string_view unit) {
  const UnitInfo* u = findUnit(unit);
  return u == nullptr ? value : value * u->to_si;
}

}  // namespace sstar::mission
