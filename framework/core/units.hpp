// Quantities in scene files: plain SI numbers, or strings "value unit" ("4 mm", "26 min",
// "1.5 kPa", "800 Pa.s", "22 degC"). Units are products of symbols joined by '.', '*' or '/', each
// with an optional integer power ("m/s^2", "kg/m^3", "1/s").
#pragma once

#include <array>
#include <string>

namespace cf {

// Exponents of m, kg, s, K, mol.
using Dimension = std::array<int, 5>;

struct Unit {
  double scale = 1;   // SI value of one of this unit
  double offset = 0;  // added after scaling (degC only)
  Dimension dim{};
};

// Throws std::invalid_argument with a readable message on an unknown symbol.
Unit parse_unit(const std::string& text);
std::string dimension_str(const Dimension& d);

// Converts "value unit" to SI, checking that the unit has the dimension of `si_unit`
// (e.g. "Pa.s"; "" for dimensionless). Throws std::invalid_argument on a bad number, unit or
// dimension; the message names what was expected.
double parse_quantity(const std::string& text, const std::string& si_unit);

}  // namespace cf
