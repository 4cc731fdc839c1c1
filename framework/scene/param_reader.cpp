#include "scene/param_reader.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace cf {

std::string range_text(const ParamSpec& p) { return Range{p.min, p.max, p.min_inclusive, p.max_inclusive}.str(); }

bool in_range(const ParamSpec& p, double v) { return Range{p.min, p.max, p.min_inclusive, p.max_inclusive}.contains(v); }

double read_param(const YamlCursor& v, const ParamSpec& p) {
  if (!p.choices.empty()) return static_cast<double>(v.choice(p.choices));
  const double value = v.quantity(p.unit, Range{});
  if (!in_range(p, value))
    v.fail(fmt::format("{} must be {}{}, got {} ({})", p.name, range_text(p), p.unit.empty() ? "" : " " + p.unit, v.node().Scalar(),
                       p.description));
  return value;
}

}  // namespace cf
