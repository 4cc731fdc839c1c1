#include "scene/yaml_cursor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "core/units.hpp"
#include "scene/scene.hpp"

namespace cf {
namespace {

std::string join_path(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

std::string number_str(double v) {
  if (v >= 1e308) return "inf";
  if (v <= -1e308) return "-inf";
  return fmt::format("{:g}", v);
}

// A scalar that is a plain number (no unit).
bool plain_number(const std::string& s, double& v) {
  const char* b = s.c_str();
  char* e = nullptr;
  v = std::strtod(b, &e);
  if (e == b) return false;
  while (*e == ' ') ++e;
  return *e == '\0';
}

// What a quantity read expects, for messages: "a number or a quantity in m, > 0".
std::string expectation(const std::string& unit, const Range& range) {
  std::string s = unit.empty() ? "a number" : "a number or a quantity in " + unit;
  const std::string r = range.str();
  return r == "any number" ? s : s + ", " + r;
}

const char* kind_of(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// The name a range error gives the value: its key, or "key[i]" for an element of a list.
std::string value_name(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string last = dot == std::string::npos ? path : path.substr(dot + 1);
  if (dot == std::string::npos || last.empty() || last.find_first_not_of("0123456789") != std::string::npos) return last;
  return value_name(path.substr(0, dot)) + "[" + last + "]";
}

}  // namespace

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  bool lo = min_inclusive ? v >= min : v > min;
  bool hi = max_inclusive ? v <= max : v < max;
  return lo && hi;
}

std::string Range::str() const {
  bool has_lo = min > -1e308, has_hi = max < 1e308;
  if (has_lo && !has_hi) return fmt::format("{} {}", min_inclusive ? ">=" : ">", number_str(min));
  if (!has_lo && has_hi) return fmt::format("{} {}", max_inclusive ? "<=" : "<", number_str(max));
  if (!has_lo && !has_hi) return "any number";
  return fmt::format("in {}{}, {}{}", min_inclusive ? "[" : "(", number_str(min), number_str(max), max_inclusive ? "]" : ")");
}

SourceLocation YamlCursor::loc() const {
  SourceLocation l;
  l.key_path = path_;
  for (std::string p = path_;; p = p.substr(0, p.rfind('.'))) {
    if (ctx_->overridden.count(p)) {
      l.file = "--set";
      return l;
    }
    if (p.find('.') == std::string::npos) break;
  }
  l.file = ctx_->file;
  YAML::Mark m = node_.Mark();
  if (m.line >= 0) l.line = m.line + 1, l.column = m.column + 1;
  return l;
}

// A key a variant created has no place in the file's own tree: errors point at the variant entry.
std::optional<SourceLocation> YamlCursor::variant_loc(const std::string& key_path) const {
  auto it = ctx_->from_variant.find(key_path);
  if (it == ctx_->from_variant.end()) return std::nullopt;
  SourceLocation l = it->second;
  l.key_path = key_path;
  return l;
}

SourceLocation YamlCursor::key_loc(const std::string& key) const {
  SourceLocation l = loc();
  l.key_path = join_path(path_, key);
  if (l.file == "--set" || !node_.IsMap()) return l;
  if (ctx_->overridden.count(l.key_path)) {
    l.file = "--set", l.line = l.column = 0;
    return l;
  }
  if (auto v = variant_loc(l.key_path)) return *v;
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.Scalar() == key) {
      YAML::Mark m = it->first.Mark();
      if (m.line >= 0) l.line = m.line + 1, l.column = m.column + 1;
    }
  return l;
}

void YamlCursor::fail(const std::string& message) const { throw InputError(loc(), message); }

bool YamlCursor::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull(); }

YamlCursor YamlCursor::child(const std::string& key) const {
  if (!has(key)) throw InputError(key_loc(key), "missing key");
  return YamlCursor(node_[key], join_path(path_, key), ctx_);
}

YamlCursor YamlCursor::element(std::size_t i) const {
  return YamlCursor(node_[i], join_path(path_, std::to_string(i)), ctx_);
}

std::vector<std::string> YamlCursor::keys() const {
  check_unique_keys();
  std::vector<std::string> k;
  if (node_.IsMap())
    for (auto it = node_.begin(); it != node_.end(); ++it) k.push_back(it->first.Scalar());
  return k;
}

// yaml-cpp keeps both entries of a key given twice and lookups see only the first: the second
// would be ignored without a word.
void YamlCursor::check_unique_keys() const {
  if (!node_.IsMap()) return;
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    for (const auto& [name, mark] : seen)
      if (name == k) {
        SourceLocation l = loc();
        l.key_path = join_path(path_, k);
        YAML::Mark m = it->first.Mark();
        if (l.file != "--set" && m.line >= 0) l.line = m.line + 1, l.column = m.column + 1;
        throw InputError(l, fmt::format("key '{}' given twice (first at line {})", k, mark.line + 1));
      }
    seen.emplace_back(k, it->first.Mark());
  }
}

void YamlCursor::expect_map() const {
  if (!node_.IsMap()) fail("expected a mapping (key: value pairs)");
}

void YamlCursor::expect_sequence() const {
  if (!node_.IsSequence()) fail("expected a list");
}

void YamlCursor::allow_keys(const std::vector<std::string>& allowed) const {
  expect_map();
  check_unique_keys();
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string near = nearest(k, allowed);
    throw InputError(key_loc(k), fmt::format("unknown key '{}'{}; valid keys: {}", k,
                                             near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                             fmt::join(allowed, ", ")));
  }
}

std::string YamlCursor::source() const {
  SourceLocation l = loc();
  return l.line > 0 ? fmt::format("{}:{}:{}", l.file, l.line, l.column) : l.file;
}

void YamlCursor::record(const std::string& path, double v, const std::string& unit, const std::string& src) const {
  if (ctx_->values) ctx_->values->push_back({path, v, unit, src});
}

double YamlCursor::quantity(const std::string& unit, const Range& range) const {
  if (!node_.IsScalar()) fail(fmt::format("expected {}; got {}", expectation(unit, range), kind_of(node_)));
  const std::string s = node_.Scalar();
  double v = 0;
  if (!plain_number(s, v)) {
    try {
      v = parse_quantity(s, unit);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      fail(what.find("expected") != std::string::npos ? what : what + "; expected " + expectation(unit, range));
    }
  }
  if (!range.contains(v))
    fail(fmt::format("{} must be {}{}, got {}", value_name(path_), range.str(), unit.empty() ? "" : " " + unit, s));
  return v;
}

double YamlCursor::quantity(const std::string& key, const std::string& unit, const Range& range,
                            std::optional<double> fallback) const {
  const std::string p = join_path(path_, key);
  if (!has(key)) {
    if (!fallback) throw InputError(key_loc(key), fmt::format("missing key ({})", expectation(unit, range)));
    record(p, *fallback, unit, "default");
    return *fallback;
  }
  YamlCursor c = child(key);
  double v = c.quantity(unit, range);
  record(p, v, unit, c.source());
  return v;
}

long YamlCursor::integer(const std::string& key, const Range& range, std::optional<long> fallback) const {
  if (!has(key)) {
    if (!fallback) throw InputError(key_loc(key), "missing key (an integer)");
    return *fallback;
  }
  YamlCursor c = child(key);
  double v = 0;
  if (!c.node_.IsScalar() || !plain_number(c.node_.Scalar(), v) || v != std::floor(v)) c.fail("expected an integer");
  if (!range.contains(v)) c.fail(fmt::format("{} must be an integer {}, got {}", value_name(c.path_), range.str(), c.node_.Scalar()));
  return static_cast<long>(v);
}

bool YamlCursor::boolean(const std::string& key, std::optional<bool> fallback) const {
  if (!has(key)) {
    if (!fallback) throw InputError(key_loc(key), "missing key (true or false)");
    return *fallback;
  }
  YamlCursor c = child(key);
  const std::string s = c.node_.IsScalar() ? c.node_.Scalar() : "";
  if (s == "true") return true;
  if (s == "false") return false;
  c.fail("expected true or false");
}

std::string YamlCursor::text(const std::string& key, std::optional<std::string> fallback) const {
  if (!has(key)) {
    if (!fallback) throw InputError(key_loc(key), "missing key (a string)");
    return *fallback;
  }
  YamlCursor c = child(key);
  if (!c.node_.IsScalar()) c.fail("expected a string");
  return c.node_.Scalar();
}

std::string YamlCursor::word(const std::string& key, const std::vector<std::string>& choices,
                             std::optional<std::string> fallback) const {
  if (!has(key)) return fallback ? *fallback : text(key);  // text() reports the missing key
  return choices[child(key).choice(choices)];
}

std::size_t YamlCursor::choice(const std::vector<std::string>& choices) const {
  if (!node_.IsScalar()) fail("expected a string");
  const std::string w = node_.Scalar();
  auto it = std::find(choices.begin(), choices.end(), w);
  if (it != choices.end()) return static_cast<std::size_t>(it - choices.begin());
  const std::string near = nearest(w, choices);
  fail(fmt::format("'{}' is not one of {}{}", w, fmt::join(choices, ", "), near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
}

Vec3 YamlCursor::vector(const std::string& key, const std::string& unit, int dim) const {
  YamlCursor c = child(key);
  if (!c.node_.IsSequence() || static_cast<int>(c.node_.size()) != dim)
    c.fail(fmt::format("expected a list of {} numbers{}", dim, unit.empty() ? "" : " (" + unit + ")"));
  Vec3 v{0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    YamlCursor e = c.element(a);
    v[a] = e.quantity(unit, Range{});
    record(e.path(), v[a], unit, e.source());
  }
  return v;
}

std::vector<double> YamlCursor::list(const std::string& unit, const Range& range) const {
  expect_sequence();
  std::vector<double> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back(element(i).quantity(unit, range));
  return out;
}

}  // namespace cf
