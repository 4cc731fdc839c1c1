// Reading YAML with the error messages a user can act on: every read knows its key path and its
// file:line:column, unknown keys get a "did you mean", and quantities are converted to SI and
// recorded with their source.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/errors.hpp"
#include "geometry/shapes.hpp"

namespace cf {

struct ResolvedValue;

struct YamlContext {
  std::string file;
  std::set<std::string> overridden;  // key paths set from the command line
  std::map<std::string, SourceLocation> from_variant;  // key paths a scene variant set, and where
  std::vector<ResolvedValue>* values = nullptr;
};

// Valid range of a number, for checks and messages.
struct Range {
  double min = -1e308, max = 1e308;
  bool min_inclusive = true, max_inclusive = true;
  static Range positive() { return {0, 1e308, false, true}; }
  static Range non_negative() { return {0, 1e308, true, true}; }
  static Range closed(double a, double b) { return {a, b, true, true}; }
  bool contains(double v) const;
  std::string str() const;  // "> 0", ">= 0", "in [0, 1]", ...
};

class YamlCursor {
 public:
  YamlCursor(YAML::Node node, std::string path, const YamlContext* ctx) : node_(node), path_(std::move(path)), ctx_(ctx) {}

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  SourceLocation loc() const;
  SourceLocation key_loc(const std::string& key) const;  // the key itself, or this map if absent
  std::optional<SourceLocation> variant_loc(const std::string& key_path) const;
  [[noreturn]] void fail(const std::string& message) const;

  bool has(const std::string& key) const;
  YamlCursor child(const std::string& key) const;  // throws if absent
  YamlCursor element(std::size_t i) const;
  std::size_t size() const { return node_.size(); }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  std::vector<std::string> keys() const;

  void expect_map() const;
  void expect_sequence() const;
  // Every key must be one of `allowed`; the error names the nearest valid key.
  void allow_keys(const std::vector<std::string>& allowed) const;

  // Scalars. A quantity is a number in SI or a string with a unit (units.hpp).
  double quantity(const std::string& unit, const Range& range) const;
  double quantity(const std::string& key, const std::string& unit, const Range& range,
                  std::optional<double> fallback = std::nullopt) const;
  long integer(const std::string& key, const Range& range, std::optional<long> fallback = std::nullopt) const;
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt) const;
  std::string text(const std::string& key, std::optional<std::string> fallback = std::nullopt) const;
  std::string word(const std::string& key, const std::vector<std::string>& choices,
                   std::optional<std::string> fallback = std::nullopt) const;
  // This scalar as the index of one of `choices` (an error names the nearest).
  std::size_t choice(const std::vector<std::string>& choices) const;
  // A list of `dim` quantities.
  Vec3 vector(const std::string& key, const std::string& unit, int dim) const;
  std::vector<double> list(const std::string& unit, const Range& range) const;

 private:
  void check_unique_keys() const;  // throws on a key given twice
  void record(const std::string& path, double v, const std::string& unit, const std::string& source) const;
  std::string source() const;
  YAML::Node node_;
  std::string path_;
  const YamlContext* ctx_;
};

}  // namespace cf
