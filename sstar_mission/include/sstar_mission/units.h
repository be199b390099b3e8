// Units of numbers in missions (`10cm`, `45deg`, `2s`). A number with a unit
// is converted to the unit the behaviour's manifest (or the symbol table)
// declares for that place; a bare number is taken to be in that unit
// already. Values reach the runtime in SI units (m, rad, s).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sstar::mission {

struct UnitInfo {
  const char* name;       ///< as written after the number: "cm"
  const char* dimension;  ///< "length", "angle", "time", "speed", "angular speed"
  double to_si;           ///< value in the SI unit of the dimension per one of this unit
};

/// The unit of that name, or null. "" is the dimensionless unit.
const UnitInfo* findUnit(std::string_view name);
/// Every unit name, for "did you mean".
std::vector<std::string> unitNames();

/// `value` written in unit `from` ("" = bare), expressed in unit `to`.
/// A bare number is already in `to`. Empty (with `error` set) when the
/// dimensions differ or a unit is unknown.
std::optional<double> convertUnit(double value, std::string_view from, std::string_view to,
                                  std::string& error);
/// `value` in unit `unit`, in SI.
double toSI(double value, std::string_view unit);

}  // namespace sstar::mission
