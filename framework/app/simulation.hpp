// One run of a scene: plugins, particles, the time loop, probes, outputs, checkpoints.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace cf {

struct RunOptions {
  std::string out_dir = "out";
  int threads = 0;  // 0: all cores
  bool quiet = false;  // no progress line (the terminal's log level is set apart: set_log_level)
  Overrides overrides;
  std::string variant;  // one of the scene's `variants:`, applied before the overrides
};

// Runs the scene into opts.out_dir. Returns the exit code: 0 done, 3 unstable. Input errors throw
// InputError.
int run_scene(const std::string& scene_file, const RunOptions& opts);
// Continues the run whose checkpoint is in `dir`.
int resume_run(const std::string& dir, const RunOptions& opts);
// Validates the scene and its plugins' parameters; prints what would be loaded and allocated.
void explain_scene(const std::string& scene_file, const Overrides& overrides, std::ostream& out, const std::string& variant = "");
void validate_scene(const std::string& scene_file, const Overrides& overrides, const std::string& variant = "");

}  // namespace cf
