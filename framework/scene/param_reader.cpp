#include "scene/param_reader.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace cf {

std::string range_text(const ParamSpec& p) { return Range{p.min, p.max, p.min_inclusive, p.max_inclusive}.str(); }

bool in_range(const ParamSpec& p, double v) { return Range{p.min, p.max, p.min_inclusive, p.max_inclusive}.contains(v); }

double read_param(const YamlCursor& v, const ParamSpec& p) {
  if (!p.choices.empty()) {
    const std::string w = v.node().IsScalar() ? v.node().Scalar() : "";
    auto it = std::find(p.choices.begin(), p.choices.end(), w);
    if (it == p.choices.end()) {
      const std::string near = nearest(w, p.choices);
      v.fail(fmt::format("'{}' is not one of {}{}", w, fmt::join(p.choices, ", "),
                         near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
    }
    return static_cast<double>(it - p.choices.begin());
  }
  const double value = v.quantity(p.unit, Range{});
  if (!in_range(p, value))
    v.fail(fmt::format("{} must be {}{}, got {} ({})", p.name, range_text(p), p.unit.empty() ? "" : " " + p.unit, v.node().Scalar(),
                       p.description));
  return value;
}

}  // namespace cf
