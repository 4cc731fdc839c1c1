// Error types the command line maps to exit codes: InputError → 2, UnstableError → 3, other → 1.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace cf {

// Where in the user's input something is: a file, a 1-based line and column, and the key path.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key_path;

  std::string str() const;  // "file:line:col: key.path"
};

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& what);
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

class UnstableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Levenshtein distance, for "did you mean" suggestions.
int edit_distance(const std::string& a, const std::string& b);
// The candidate nearest to `word` (empty if none is reasonably close).
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace cf
