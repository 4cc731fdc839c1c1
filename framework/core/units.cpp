#include "core/units.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace cf {
namespace {

constexpr Dimension kNone{0, 0, 0, 0, 0};
constexpr Dimension kLength{1, 0, 0, 0, 0};
constexpr Dimension kMass{0, 1, 0, 0, 0};
constexpr Dimension kTime{0, 0, 1, 0, 0};
constexpr Dimension kTemp{0, 0, 0, 1, 0};
constexpr Dimension kAmount{0, 0, 0, 0, 1};
constexpr Dimension kForce{1, 1, -2, 0, 0};
constexpr Dimension kPressure{-1, 1, -2, 0, 0};
constexpr Dimension kEnergy{2, 1, -2, 0, 0};

// In the order the unknown-unit message lists them.
const std::vector<std::pair<std::string, Unit>>& symbols() {
  static const std::vector<std::pair<std::string, Unit>> table = {
      {"m", {1, 0, kLength}},        {"cm", {1e-2, 0, kLength}},
      {"mm", {1e-3, 0, kLength}},    {"um", {1e-6, 0, kLength}},
      {"km", {1e3, 0, kLength}},     {"kg", {1, 0, kMass}},
      {"g", {1e-3, 0, kMass}},       {"mg", {1e-6, 0, kMass}},
      {"s", {1, 0, kTime}},          {"ms", {1e-3, 0, kTime}},
      {"min", {60, 0, kTime}},       {"h", {3600, 0, kTime}},
      {"K", {1, 0, kTemp}},          {"mol", {1, 0, kAmount}},
      {"N", {1, 0, kForce}},         {"kN", {1e3, 0, kForce}},
      {"Pa", {1, 0, kPressure}},     {"mPa", {1e-3, 0, kPressure}},
      {"kPa", {1e3, 0, kPressure}},  {"MPa", {1e6, 0, kPressure}},
      {"GPa", {1e9, 0, kPressure}},  {"J", {1, 0, kEnergy}},
      {"kJ", {1e3, 0, kEnergy}},     {"rad", {1, 0, kNone}},
      {"deg", {M_PI / 180, 0, kNone}}, {"%", {0.01, 0, kNone}},
      {"1", {1, 0, kNone}},
  };
  return table;
}

void accumulate(Unit& u, const Unit& factor, int power) {
  u.scale *= std::pow(factor.scale, power);
  for (size_t i = 0; i < u.dim.size(); ++i) u.dim[i] += factor.dim[i] * power;
}

}  // namespace

Unit parse_unit(const std::string& text) {
  if (text == "degC") return {1, 273.15, kTemp};
  Unit u{1, 0, kNone};
  if (text.empty()) return u;
  size_t pos = 0;
  int sign = 1;  // +1 after '.', '*' or at start; −1 after '/'
  while (pos < text.size()) {
    size_t end = pos;
    while (end < text.size() && text[end] != '.' && text[end] != '*' && text[end] != '/') ++end;
    std::string token = text.substr(pos, end - pos);
    int power = 1;
    if (auto caret = token.find('^'); caret != std::string::npos) {
      std::string p = token.substr(caret + 1);
      char* stop = nullptr;
      long v = std::strtol(p.c_str(), &stop, 10);
      if (p.empty() || *stop != '\0') throw std::invalid_argument(fmt::format("bad power in unit '{}'", text));
      power = static_cast<int>(v);
      token = token.substr(0, caret);
    }
    auto it = std::find_if(symbols().begin(), symbols().end(), [&](const auto& s) { return s.first == token; });
    if (it == symbols().end()) {
      std::vector<std::string> known;
      for (const auto& s : symbols()) known.push_back(s.first);
      throw std::invalid_argument(fmt::format("unknown unit '{}'{} (known: {}, degC, combined with '.', '/' and '^')", token,
                                              token == text ? "" : fmt::format(" in '{}'", text), fmt::join(known, ", ")));
    }
    accumulate(u, it->second, sign * power);
    if (end < text.size()) sign = text[end] == '/' ? -1 : 1;
    pos = end + 1;
  }
  return u;
}

std::string dimension_str(const Dimension& d) {
  static const char* names[] = {"m", "kg", "s", "K", "mol"};
  std::string s;
  for (size_t i = 0; i < d.size(); ++i)
    if (d[i] != 0) s += fmt::format("{}{}{}", s.empty() ? "" : ".", names[i], d[i] == 1 ? std::string() : fmt::format("^{}", d[i]));
  return s.empty() ? "dimensionless" : s;
}

double parse_quantity(const std::string& text, const std::string& si_unit) {
  size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  const char* begin = text.c_str() + i;
  char* stop = nullptr;
  double value = std::strtod(begin, &stop);
  if (stop == begin) throw std::invalid_argument(fmt::format("'{}' is not a number or a quantity such as \"4 mm\"", text));
  std::string rest(stop);
  size_t a = rest.find_first_not_of(" \t"), b = rest.find_last_not_of(" \t");
  std::string unit_text = a == std::string::npos ? std::string() : rest.substr(a, b - a + 1);
  Unit given = parse_unit(unit_text);
  Unit expected = parse_unit(si_unit);
  if (given.dim != expected.dim)
    throw std::invalid_argument(fmt::format("'{}' has dimension {}, expected {} (a quantity in {})", text,
                                            dimension_str(given.dim), dimension_str(expected.dim),
                                            si_unit.empty() ? "no unit" : si_unit));
  return (value * given.scale + given.offset - expected.offset) / expected.scale;
}

}  // namespace cf
