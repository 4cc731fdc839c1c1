#include "app/wait_policy.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>

#include <fmt/format.h>

namespace cf {

namespace {

constexpr const char* kChoice = "CFSIM_OPENMP_WAIT";  // cfsim's own choice, for the re-executed run
constexpr int kBoundedSpin = 20000;

// Tasks runnable now besides this one (procs_running of /proc/stat counts it), the least of a few
// samples so that a kernel thread's blip is not taken for load; -1 where it cannot be read.
int other_runnable_tasks() {
  int least = -1;
  for (int k = 0; k < 5; ++k) {
    std::ifstream stat("/proc/stat");
    std::string key;
    long running = -1;
    while (stat >> key)
      if (key == "procs_running") {
        stat >> running;
        break;
      }
    if (running < 1) return -1;
    least = least < 0 ? static_cast<int>(running - 1) : std::min(least, static_cast<int>(running - 1));
    usleep(2000);
  }
  return least;
}

}  // namespace

void choose_openmp_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  const int others = other_runnable_tasks();
  std::string why;
  if (others > 0) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    why = fmt::format("passive, chosen by cfsim: {} other task{} runnable at the start", others, others > 1 ? "s" : "");
  } else {
    setenv("GOMP_SPINCOUNT", std::to_string(kBoundedSpin).c_str(), 1);
    why = fmt::format("spin for {} pauses, then sleep (chosen by cfsim: no other runnable task at the start)", kBoundedSpin);
  }
  setenv(kChoice, why.c_str(), 1);
  execv("/proc/self/exe", argv);
  // Not re-executed (no /proc): libgomp keeps its default.
  unsetenv(kChoice);
}

std::string openmp_wait_policy() {
  if (const char* choice = std::getenv(kChoice)) return choice;
  std::string set;
  if (const char* p = std::getenv("OMP_WAIT_POLICY")) set += fmt::format("OMP_WAIT_POLICY={}", p);
  if (const char* s = std::getenv("GOMP_SPINCOUNT")) set += fmt::format("{}GOMP_SPINCOUNT={}", set.empty() ? "" : " ", s);
  return set.empty() ? "libgomp's default" : set + " (set by the user)";
}

}  // namespace cf
