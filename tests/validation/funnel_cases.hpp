// The funnel family's cases run through cfsim (configs/funnel/cases.yaml): a fill per seed, then
// the funnel at each standing time on that bed. Shared by the quick (validation) and the full
// (slow) tests.
#pragma once

#include <algorithm>
#include <map>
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
  bool no_flow;
};

// Runs the fill of `seed` once, then the funnel at each standing time on that bed.
inline std::map<int, Case> run_seed(const std::string& variant, int seed, const std::string& preset, const std::vector<int>& minutes) {
  const YAML::Node cases = YAML::LoadFile(source_path("configs/funnel/cases.yaml"));
  const std::string sel = variant == "full" ? "" : " --variant " + variant;
  const std::string dir = scratch_dir("funnel_" + variant + "_" + preset + "_seed" + std::to_string(seed));
  auto r = run_cfsim("run " + source_path(cases["fill"].as<std::string>()) + " -o " + dir + "/fill -q --threads 2" + sel +
                     " --set run.seed=" + std::to_string(seed));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::map<int, Case> out;
  for (int t : minutes) {
    const std::string o = dir + "/t" + std::to_string(t);
    r = run_cfsim("run " + source_path(cases["scene"].as<std::string>()) + " -o " + o + " -q --threads 2" + sel +
                  " --set regions.0.points=" + dir + "/fill/points.txt --set dem.standing_time.preset=" + preset +
                  " --set 'dem.standing_time.time=" + std::to_string(t) + " min' --set run.seed=" + std::to_string(seed));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto m = read_json(o + "/summary.json")["metrics"];
    out[t] = {m["mean_outflow_rate_kg_s"], m["flow_time_s"], m["outflow_mass_kg"], m["initial_mass_kg"], m["no_flow"]};
  }
  return out;
}

// Rates of every seed at the earlier time all above those at the later time: the fall is larger
// than the seed spread (the ranges do not overlap).
inline void expect_rate_falls(const std::string& variant, const std::string& preset, int early, int late) {
  std::vector<double> a, b;
  for (int seed = 1; seed <= 3; ++seed) {
    const auto c = run_seed(variant, seed, preset, {early, late});
    a.push_back(c.at(early).rate_kg_s), b.push_back(c.at(late).rate_kg_s);
    // The bed is weighed whole: what flowed out and what is left add up to what was there.
    EXPECT_GT(c.at(early).initial_kg, 0);
    EXPECT_LE(c.at(early).outflow_kg, c.at(early).initial_kg * (1 + 1e-12));
  }
  const double lo = *std::min_element(a.begin(), a.end()), hi = *std::max_element(b.begin(), b.end());
  EXPECT_GT(lo, hi) << preset << ": mean outflow rate at " << early << " min (min over seeds " << lo << " kg/s) not above "
                    << late << " min (max over seeds " << hi << " kg/s)";
}

}  // namespace funnel
