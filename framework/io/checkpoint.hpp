// Checkpoints: every field declared `restart`, the method's clock, the probes' rows and the output
// schedule, in one binary file written atomically; the previous checkpoint is kept beside it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/particle_store.hpp"
#include "methods/method.hpp"

namespace cf {

struct RunState {
  MethodClock clock;
  std::int64_t vtk_written = 0;
  std::int64_t probe_samples = 0;
  double wall_before = 0;  // wall seconds spent before this (resumed) sitting
  double dt_min = 1e300, dt_max = 0;  // over the steps so far (the final, shortened step excluded)
  std::map<std::string, std::int64_t> limiter_steps;  // which condition limited how many steps
  std::map<std::string, std::int64_t> method_counters;  // Method::counters()
  std::vector<std::vector<std::vector<double>>> probe_rows;
  std::vector<std::pair<double, std::string>> vtk_entries;
  std::map<std::string, double> method_state;  // the method's own figures (Method::saved_state)
  std::map<std::string, std::string> method_arrays;  // Method::saved_arrays
};

void write_checkpoint(const std::string& dir, const ParticleStore& store, const RunState& state);
// Reads DIR/checkpoint.bin into a store whose fields are already declared (same scene).
void read_checkpoint(const std::string& dir, ParticleStore& store, RunState& state);

// FNV-1a over every restart field, in store order, then over the method's arrays in name order:
// equal hashes mean bit-identical states.
std::uint64_t state_hash(const ParticleStore& store, const std::map<std::string, std::string>& method_arrays = {});

}  // namespace cf
