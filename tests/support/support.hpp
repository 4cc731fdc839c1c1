// Helpers shared by the tests: run the cfsim program, read its outputs, make scratch folders.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace cf::test {

// A fresh, empty folder under the build tree (removed at the start of the next run of the test).
std::string scratch_dir(const std::string& name);
// Path of a file in the source tree, e.g. source_path("configs/verification/dam_break.yaml").
std::string source_path(const std::string& relative);

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs `cfsim <args>` through the shell and captures what it prints.
Result run_cfsim(const std::string& args);
// Runs any shell command the same way.
Result run_shell(const std::string& command);

nlohmann::json read_json(const std::string& path);
// The value of the error named `name` in a summary's "errors" (a test failure, and 1e300, if none).
double error_named(const nlohmann::json& summary, const std::string& name);
std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);

}  // namespace cf::test
