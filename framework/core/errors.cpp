#include "core/errors.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace cf {

std::string SourceLocation::str() const {
  const std::string where = line > 0 ? fmt::format("{}:{}:{}", file.empty() ? "<input>" : file, line, column)
                                     : (file.empty() ? std::string("<input>") : file);
  return key_path.empty() ? where : fmt::format("{}: {}", where, key_path);
}

namespace {
// A message with nowhere to point to (no file, line or key) is shown as it is, without "<input>: ".
std::string located(const SourceLocation& where, const std::string& what) {
  if (where.file.empty() && where.line == 0 && where.key_path.empty()) return what;
  return where.str() + ": " + what;
}
}  // namespace

InputError::InputError(SourceLocation where, const std::string& what)
    : std::runtime_error(located(where, what)), where_(std::move(where)) {}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      int sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    int d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  // Accept up to a third of the word's length in edits (at least 2): closer than that is noise.
  int limit = std::max<int>(2, static_cast<int>(word.size()) / 3);
  return best_d <= limit ? best : std::string();
}

}  // namespace cf
