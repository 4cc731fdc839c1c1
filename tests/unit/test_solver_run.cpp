// What a run does with its linear solves and its threads: an unconverged implicit solve is a
// warning, a run of them stops the run (exit 3) with the state before them; the OpenMP wait policy
// is the user's when set, else cfsim's choice, and summary.json says which.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

const std::string kLflow = "configs/lflow/series5_vgm_slip.yaml --variant quick";

TEST(SolverRun, UnconvergedSolvesWarnAndARunOfThemStopsWithTheStateBefore) {
  const std::string dir = scratch_dir("solver_unconverged");
  // Two CG iterations never reach 1e-6 on this scene: every step is unconverged from the first.
  Result r = run_cfsim("run " + source_path(kLflow) + " -o " + dir +
                       " -q --threads 1 --set sph.implicit.max_iterations=2 --set sph.implicit.max_unconverged_steps=4");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("warning: step 1 "), std::string::npos) << r.output;
  const auto s = read_json(dir + "/summary.json");
  EXPECT_EQ(s["status"], "unstable");
  EXPECT_NE(s["diagnostic"].get<std::string>().find("for 4 steps in a row"), std::string::npos) << s["diagnostic"];
  // The first of them was step 1: the state kept is the start.
  EXPECT_EQ(s["steps"], 0);
  EXPECT_EQ(s["simulated_time_s"], 0.0);
  ASSERT_EQ(s["warnings"].size(), 1u);
  EXPECT_NE(s["warnings"][0].get<std::string>().find("did not reach its tolerance"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/last_good.vtp"));
}

TEST(SolverRun, ConvergedSolvesNeitherWarnNorStop) {
  const std::string dir = scratch_dir("solver_converged");
  Result r = run_cfsim("run " + source_path(kLflow) + " -o " + dir + " -q --threads 1 --set time.max_steps=50");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/summary.json");
  EXPECT_EQ(s["implicit_viscosity"]["unconverged_steps"], 0);
  EXPECT_EQ(s["implicit_viscosity"]["preconditioner"], "incomplete_cholesky");
  EXPECT_EQ(s["steps"], 50);
}

TEST(SolverRun, WaitPolicyIsTheUsersWhenSetAndCfsimsOtherwise) {
  const std::string scene = source_path("configs/verification/still_water.yaml");
  const std::string mine = scratch_dir("wait_policy_cfsim"), users = scratch_dir("wait_policy_user");
  ASSERT_EQ(run_shell("env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT " + std::string(CFSIM_BINARY) + " run " + scene + " -o " + mine +
                      " -q --set time.max_steps=5")
                .exit_code,
            0);
  EXPECT_NE(read_json(mine + "/summary.json")["openmp_wait_policy"].get<std::string>().find("chosen by cfsim"), std::string::npos);
  ASSERT_EQ(run_shell("env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=passive " + std::string(CFSIM_BINARY) + " run " + scene + " -o " +
                      users + " -q --set time.max_steps=5")
                .exit_code,
            0);
  EXPECT_EQ(read_json(users + "/summary.json")["openmp_wait_policy"], "OMP_WAIT_POLICY=passive (set by the user)");
}

}  // namespace
}  // namespace cf::test
