// Units: "value unit" strings converted to SI, with dimension checks.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.hpp"

namespace {

using cf::parse_quantity;

struct Conversion {
  const char* text;
  const char* si_unit;
  double expected;  // SI value
};

// Expects the call to throw std::invalid_argument whose message contains every one of `parts`.
template <class F>
void expect_invalid(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
  }
}

TEST(Units, ConversionTable) {
  const std::vector<Conversion> table = {
      {"4 mm", "m", 4e-3},
      {"2.5 cm", "m", 0.025},
      {"1.5 m", "m", 1.5},
      {"26 min", "s", 1560},
      {"2 h", "s", 7200},
      {"250 ms", "s", 0.25},
      {"1.5 kPa", "Pa", 1500},
      {"30 MPa", "Pa", 3e7},
      {"12 Pa", "Pa", 12},
      {"800 mPa.s", "Pa.s", 0.8},
      {"800 Pa.s", "Pa.s", 800},
      {"800 Pa*s", "Pa.s", 800},
      {"2.4 g/cm^3", "kg/m^3", 2400},
      {"2400 kg/m^3", "kg/m^3", 2400},
      {"9.81 m/s^2", "m/s^2", 9.81},
      {"3 1/s", "1/s", 3},
      {"3 s^-1", "1/s", 3},
      {"45 kJ/mol", "J/mol", 45000},
      {"8.314 J/mol", "J/mol", 8.314},
      {"22 degC", "K", 295.15},
      {"0 degC", "K", 273.15},
      {"-40 degC", "K", 233.15},
      {"300 K", "K", 300},
      {"90 deg", "rad", M_PI / 2},
      {"180 deg", "", M_PI},
      {"1 rad", "rad", 1},
      {"5 %", "", 0.05},
      {"5%", "", 0.05},
      {"12.5", "", 12.5},
      {"4mm", "m", 4e-3},
      {"  4   mm  ", "m", 4e-3},
      {"1e-3 m", "m", 1e-3},
      {"2 N", "kg.m/s^2", 2},
      {"3 kN", "N", 3000},
      {"1 J", "N.m", 1},
      {"8.314 J/mol/K", "J/K/mol", 8.314},  // each '/' divides by the symbol after it
      {"2 m/s.s", "m", 2},                   // left to right: (m/s).s, as documented
  };
  for (const auto& c : table) {
    SCOPED_TRACE(std::string(c.text) + " -> " + c.si_unit);
    double v = 0;
    ASSERT_NO_THROW(v = parse_quantity(c.text, c.si_unit));
    EXPECT_NEAR(v, c.expected, 1e-12 * std::abs(c.expected) + 1e-15);
  }
}

TEST(Units, ConvertsIntoNonSiTarget) {
  // The target unit scales (and offsets) the result too.
  EXPECT_NEAR(parse_quantity("1 m", "mm"), 1000, 1e-9);
  EXPECT_NEAR(parse_quantity("1 h", "min"), 60, 1e-12);
  EXPECT_NEAR(parse_quantity("300 K", "degC"), 26.85, 1e-9);
  EXPECT_NEAR(parse_quantity("25 degC", "degC"), 25, 1e-9);
}

TEST(Units, ParseUnitDimensionAndScale) {
  cf::Unit u = cf::parse_unit("kg/m^3");
  EXPECT_EQ(u.dim, (cf::Dimension{-3, 1, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(u.scale, 1);
  u = cf::parse_unit("mPa.s");
  EXPECT_EQ(u.dim, (cf::Dimension{-1, 1, -1, 0, 0}));
  EXPECT_NEAR(u.scale, 1e-3, 1e-18);
  u = cf::parse_unit("degC");
  EXPECT_EQ(u.dim, (cf::Dimension{0, 0, 0, 1, 0}));
  EXPECT_DOUBLE_EQ(u.offset, 273.15);
  u = cf::parse_unit("");
  EXPECT_EQ(u.dim, (cf::Dimension{0, 0, 0, 0, 0}));
  EXPECT_EQ(cf::dimension_str(cf::parse_unit("m/s^2").dim), "m.s^-2");
  EXPECT_EQ(cf::dimension_str(cf::parse_unit("").dim), "dimensionless");
}

TEST(Units, DimensionMismatchNamesExpectedUnit) {
  expect_invalid([] { parse_quantity("4 mm", "s"); }, {"4 mm", "expected", "s"});
  expect_invalid([] { parse_quantity("800 Pa.s", "Pa"); }, {"800 Pa.s", "Pa"});
  expect_invalid([] { parse_quantity("1.5 kPa", "Pa.s"); }, {"Pa.s"});
  expect_invalid([] { parse_quantity("9.81 m/s", "m/s^2"); }, {"m/s^2"});
  expect_invalid([] { parse_quantity("3 m", ""); }, {"no unit"});
  expect_invalid([] { parse_quantity("22 degC", "m"); }, {"m"});
  expect_invalid([] { parse_quantity("45 kJ", "J/mol"); }, {"J/mol"});
}

TEST(Units, UnknownUnit) {
  expect_invalid([] { parse_quantity("4 furlong", "m"); }, {"unknown unit", "furlong"});
  // A unit that is one unknown token is named once; the known units listed are all of the table's.
  std::string message;
  try {
    parse_quantity("4 furlong", "m");
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  EXPECT_EQ(message.rfind("unknown unit 'furlong' (known: ", 0), 0u) << message;
  for (const char* known : {"mPa", "ms", "km", "kN", "GPa", "mg", "um", "kJ", "degC"})
    EXPECT_NE(message.find(std::string(" ") + known + ","), std::string::npos) << known << ": " << message;
  expect_invalid([] { parse_quantity("4 mm/furlong", "m"); }, {"unknown unit 'furlong' in 'mm/furlong'"});
  expect_invalid([] { parse_quantity("4 mm/fortnight", "m/s"); }, {"fortnight"});
  expect_invalid([] { parse_quantity("4 MM", "m"); }, {"MM"});  // symbols are case-sensitive
  expect_invalid([] { parse_quantity("4 mm extra", "m"); }, {"unknown unit"});
  expect_invalid([] { parse_quantity("4 m^x", "m"); }, {"bad power"});
  expect_invalid([] { cf::parse_unit("m^"); }, {"bad power"});
}

TEST(Units, BadNumber) {
  expect_invalid([] { parse_quantity("mm", "m"); }, {"not a number"});
  expect_invalid([] { parse_quantity("", "m"); }, {"not a number"});
  expect_invalid([] { parse_quantity("   ", ""); }, {"not a number"});
  expect_invalid([] { parse_quantity("four mm", "m"); }, {"four mm"});
}

}  // namespace
