#include "support/support.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace cf::test {
namespace fs = std::filesystem;

std::string scratch_dir(const std::string& name) {
  fs::path p = fs::path(CFSIM_BUILD_DIR) / "test-scratch" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string source_path(const std::string& relative) { return (fs::path(CFSIM_SOURCE_DIR) / relative).string(); }

Result run_shell(const std::string& command) {
  Result r;
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run " + command);
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) r.output.append(buf.data(), n);
  int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

Result run_cfsim(const std::string& args) { return run_shell(std::string(CFSIM_BINARY) + " " + args); }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

double error_named(const nlohmann::json& summary, const std::string& name) {
  for (const auto& e : summary["errors"])
    if (e["name"] == name) return e["value"].get<double>();
  ADD_FAILURE() << "no error named " << name;
  return 1e300;
}

}  // namespace cf::test
