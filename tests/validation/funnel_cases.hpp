// The funnel family's cases run through cfsim as configs/funnel/compare.yaml defines them: one fill
// (the family's `prepare` scene), then the funnel at each standing time on that bed with three clump
// seeds. Shared by the quick (validation) and the full (slow) tests.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "support/support.hpp"

namespace funnel {

using cf::test::read_json;
using cf::test::run_cfsim;
using cf::test::scratch_dir;
using cf::test::source_path;

struct Case {
  double rate_kg_s, flow_time_s, outflow_kg, initial_kg;
  bool no_flow, emptied;
};

inline YAML::Node family() { return YAML::LoadFile(source_path("configs/funnel/compare.yaml")); }

inline std::string variant_flag(const std::string& variant) { return variant == "full" ? "" : " --variant " + variant; }

// One thread per quick run: ctest runs the quick tests side by side on CI's two cores, and more
// threads than cores make OpenMP's waiting threads spin against each other (two quick tests at two
// threads each took 1 000 s instead of 60-170 s). The full runs (slow label) run alone, on two.
inline std::string threads_flag(const std::string& variant) { return variant == "full" ? " --threads 2" : " --threads 1"; }

// The bed of fill seed 1, settled for one test (`owner`) and reused by its cases. Each test settles
// its own: ctest runs tests at once, and two writing one folder would clobber each other's bed.
inline std::string bed(const std::string& variant, const std::string& owner) {
  const std::string dir = scratch_dir("funnel_fill_" + variant + "_" + owner);
  auto r = run_cfsim("run " + source_path("configs/funnel/" + family()["prepare"]["scene"].as<std::string>()) + " -o " + dir +
                     " -q" + threads_flag(variant) + variant_flag(variant) + " --set run.seed=1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir + "/points.txt";
}

// One case on `points`: the standing-time model with clump seed `seed` (the source's random
// realisations: the clumps are drawn at random, the bed is the same).
inline Case run_case(const std::string& variant, const std::string& points, const std::string& preset, int minutes, int seed) {
  const std::string o = scratch_dir("funnel_" + variant + "_" + preset + "_" + std::to_string(minutes) + "min_seed" + std::to_string(seed));
  std::string sets = " --set regions.0.points=" + points + " --set dem.standing_time.preset=" + preset +
                     " --set 'dem.standing_time.time=" + std::to_string(minutes) + " min' --set run.seed=" + std::to_string(seed);
  auto r = run_cfsim("run " + source_path("configs/funnel/funnel.yaml") + " -o " + o + " -q" + threads_flag(variant) + variant_flag(variant) + sets);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto m = read_json(o + "/summary.json")["metrics"];
  return {m["mean_outflow_rate_kg_s"], m["flow_time_s"], m["outflow_mass_kg"], m["initial_mass_kg"], m["no_flow"], m["emptied"]};
}

// Rates of every seed at the earlier time all above those at the later time: the fall is larger
// than the spread of the three realisations (the ranges do not overlap).
inline void expect_rate_falls(const std::string& variant, const std::string& preset, int early, int late) {
  const std::string points = bed(variant, preset);
  std::vector<double> a, b;
  for (int seed = 1; seed <= 3; ++seed) {
    const Case e = run_case(variant, points, preset, early, seed), l = run_case(variant, points, preset, late, seed);
    a.push_back(e.rate_kg_s), b.push_back(l.rate_kg_s);
    // Both flows ran: a bed was weighed, and no more came out than was there.
    EXPECT_GT(e.initial_kg, 0);
    EXPECT_LE(e.outflow_kg, e.initial_kg * (1 + 1e-12));
    EXPECT_LE(l.outflow_kg, l.initial_kg * (1 + 1e-12));
  }
  const double lo = *std::min_element(a.begin(), a.end()), hi = *std::max_element(b.begin(), b.end());
  EXPECT_GT(lo, hi) << preset << ": mean outflow rate at " << early << " min (min over seeds " << lo << " kg/s) not above "
                    << late << " min (max over seeds " << hi << " kg/s)";
}

}  // namespace funnel
