// Units of mission numbers: conversion to the manifest's unit and to SI.
#include <gtest/gtest.h>

#include <cmath>

#include "sstar_mission/units.h"

namespace sstar::mission {
namespace {

double convert(double v, const std::string& from, const std::string& to) {
  std::string error;
  auto r = convertUnit(v, from, to, error);
  EXPECT_TRUE(r.has_value()) << error;
  return r.value_or(NAN);
}

TEST(Units, BareNumbersTakeTheTargetUnit) {
  EXPECT_DOUBLE_EQ(convert(45, "", "deg"), 45);
  EXPECT_DOUBLE_EQ(convert(10, "", "cm"), 10);
  EXPECT_DOUBLE_EQ(convert(3, "", ""), 3);
}

TEST(Units, ConvertsWithinADimension) {
  EXPECT_DOUBLE_EQ(convert(10, "cm", "m"), 0.1);
  EXPECT_DOUBLE_EQ(convert(1.5, "m", "cm"), 150);
  EXPECT_DOUBLE_EQ(convert(2, "min", "s"), 120);
  EXPECT_DOUBLE_EQ(convert(250, "ms", "s"), 0.25);
  EXPECT_NEAR(convert(180, "deg", "rad"), M_PI, 1e-12);
  EXPECT_NEAR(convert(30, "cm/s", "m/s"), 0.3, 1e-12);
  EXPECT_NEAR(convert(90, "deg/s", "rad/s"), M_PI / 2, 1e-12);
  EXPECT_NEAR(toSI(45, "deg"), M_PI / 4, 1e-12);
  EXPECT_DOUBLE_EQ(toSI(7, ""), 7);
}

TEST(Units, FindsEveryUnitByItsWholeName) {
  for (const std::string& name : unitNames()) {
    const UnitInfo* u = findUnit(name);
    ASSERT_NE(u, nullptr) << name;
    EXPECT_EQ(std::string(u->name), name);
  }
  ASSERT_NE(findUnit(""), nullptr);
  EXPECT_EQ(std::string(findUnit("")->dimension), "dimensionless");
  // Same first letter or same length as a unit, but none.
  for (const char* other : {"mn", "dag", "ss", "c", "m/", "rad/", "M", "degs", "min/s"}) {
    EXPECT_EQ(findUnit(other), nullptr) << other;
  }
}

TEST(Units, RejectsOtherDimensionsAndUnknownUnits) {
  std::string error;
  EXPECT_FALSE(convertUnit(2, "s", "deg", error));
  EXPECT_EQ(error, "an angle is expected here (in 'deg'), not a time in 's'");
  EXPECT_FALSE(convertUnit(2, "m", "", error));
  EXPECT_EQ(error, "a plain number is expected here, not a length in 'm'");
  EXPECT_FALSE(convertUnit(2, "furlong", "m", error));
  EXPECT_EQ(error, "unknown unit 'furlong'");
  EXPECT_FALSE(convertUnit(1e308, "km", "mm", error));
  EXPECT_NE(error.find("out of range"), std::string::npos);
  EXPECT_EQ(findUnit("parsec"), nullptr);
  EXPECT_NE(findUnit("m/s"), nullptr);
  EXPECT_EQ(unitNames().size(), 13u);
}

}  // namespace
}  // namespace sstar::mission
