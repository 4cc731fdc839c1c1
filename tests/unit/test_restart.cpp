// Restart: a deterministic run killed with SIGKILL mid-way and resumed from its checkpoint ends
// bit-identical to an uninterrupted run; checkpoints are written atomically beside the previous one.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "support/support.hpp"

namespace cf::test {
namespace {

namespace fs = std::filesystem;

const std::string kScene = source_path("configs/verification/dam_break.yaml");
const std::string kSmall =
    " --set sph.spacing=0.04 --set time.end=1.0 --set run.deterministic=true --set output.vtk_interval=0.1"
    " --set output.checkpoint_interval=0.2 -q";

TEST(Restart, DeterministicRunsAreBitIdentical) {
  const std::string a = scratch_dir("restart_det_a"), b = scratch_dir("restart_det_b");
  ASSERT_EQ(run_cfsim("run " + kScene + " -o " + a + kSmall + " --set time.end=0.1").exit_code, 0);
  ASSERT_EQ(run_cfsim("run " + kScene + " -o " + b + kSmall + " --set time.end=0.1").exit_code, 0);
  EXPECT_EQ(read_json(a + "/summary.json")["state_hash"], read_json(b + "/summary.json")["state_hash"]);
  EXPECT_EQ(read_text(a + "/front.csv"), read_text(b + "/front.csv"));
}

// Runs `scene` once through, once killed with SIGKILL after its first checkpoint and resumed; the
// two must end bit-identical, with the same probe rows (csv, if not empty) and VTK index.
// `tag` keeps the scratch folders of tests that ctest runs at the same time apart.
void kill_and_resume(const std::string& tag, const std::string& scene, const std::string& args, const std::string& csv) {
  const std::string ref = scratch_dir("restart_ref_" + tag);
  const auto t0 = std::chrono::steady_clock::now();
  Result r = run_cfsim("run " + scene + " -o " + ref + args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double full_wall = read_json(ref + "/summary.json")["wall_s"].get<double>();
  ASSERT_GT(full_wall, 1.0) << "the reference run must last long enough to be killed mid-way";
  // The set-up before the time loop (a settle stage, above all) is not in wall_s: the kill waits it out.
  const double lead = std::max(0.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - full_wall);

  // Kill the second run once it has written a checkpoint and before it ends.
  std::string run;
  bool killed_mid_way = false;
  for (int attempt = 0; attempt < 5 && !killed_mid_way; ++attempt) {
    run = scratch_dir("restart_killed_" + tag);
    const double delay = lead + 0.5 * full_wall * (1 + 0.2 * attempt);
    Result k = run_shell(std::string(CFSIM_BINARY) + " run " + scene + " -o " + run + args + " & pid=$!; sleep " +
                         std::to_string(delay) + "; kill -9 $pid; wait $pid; echo exit=$?");
    killed_mid_way = fs::exists(run + "/checkpoint.bin") && !fs::exists(run + "/summary.json") &&
                     k.output.find("exit=137") != std::string::npos;
  }
  ASSERT_TRUE(killed_mid_way) << "could not kill the run between its first checkpoint and its end";
  // A kill may land while a file is written: only its .tmp can be cut short, never the file itself.
  // Plant one as such a kill would leave it, so that case is tried on every run.
  write_text(run + "/checkpoint.bin.tmp", "CFSIMCK3 cut short");
  Result resumed = run_cfsim("run --resume " + run + " -q");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  for (const auto& f : fs::directory_iterator(run)) EXPECT_NE(f.path().extension(), ".tmp") << "a half-written file was left";
  const auto a = read_json(ref + "/summary.json"), b = read_json(run + "/summary.json");
  EXPECT_EQ(a["steps"], b["steps"]);
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
  EXPECT_EQ(a["metrics"], b["metrics"]);
  EXPECT_EQ(a["dt_min_s"], b["dt_min_s"]);
  EXPECT_EQ(a["dt_limiter_steps"], b["dt_limiter_steps"]);
  if (!csv.empty()) {
    EXPECT_EQ(read_text(ref + "/" + csv), read_text(run + "/" + csv));
  }
  EXPECT_EQ(read_text(ref + "/particles.pvd"), read_text(run + "/particles.pvd"));
}

TEST(Restart, KilledAndResumedEndsBitIdentical) { kill_and_resume("dam_break", kScene, kSmall, "front.csv"); }

// A column at rest hardly ever rebuilds its neighbour list, and its probe measures drift from its
// first sample: the checkpoint must carry both.
TEST(Restart, KilledAndResumedAtRestEndsBitIdentical) {
  kill_and_resume("at_rest", source_path("configs/verification/still_water.yaml"),
                  " --set time.end=3 --set run.deterministic=true --set output.checkpoint_interval=0.2 -q",
                  "hydrostatic.csv");
}

// A DEM run after its settle stage: the checkpoint holds the settled, struck-off bed with its clumps
// and bonds; the resumed run skips the stage, rebuilds the clumps from the checkpoint and reports
// the stage's figures as the run would.
TEST(Restart, KilledAfterTheSettleStageAndResumedEndsBitIdentical) {
  kill_and_resume("settle", source_path("configs/verification/dem_settle_fill.yaml"),
                  " --set time.end=0.6 --set run.deterministic=true --set output.checkpoint_interval=0.2 --set output.vtk=true"
                  " --set output.vtk_interval=0.1 -q",
                  "spread.csv");
}

// The implicit viscous solve starts from the last step's viscous acceleration, a restart field. To
// t = 5 s: the run must last over a second of wall time to be killed mid-way (2.5 s measured).
TEST(Restart, KilledAndResumedImplicitViscosityEndsBitIdentical) {
  kill_and_resume("implicit", source_path("configs/verification/gravity_current.yaml"),
                  " --set time.end=5 --set run.deterministic=true --set output.checkpoint_interval=0.2 -q", "front.csv");
}

// The implicit pressure step (its solve starts from the pressure of the step's density) killed and
// resumed: 25 x 25 particles to t = 20 s, a few seconds of wall time (at 8 s an idle machine took 0.95 s).
TEST(Restart, KilledAndResumedImplicitPressureEndsBitIdentical) {
  kill_and_resume("implicit_pressure", source_path("configs/verification/still_water.yaml"),
                  " --variant implicit --set time.end=20 --set run.deterministic=true --set output.checkpoint_interval=0.2 -q",
                  "hydrostatic.csv");
}

// A standing-time scene (clumps and bonds made at the start) killed and resumed: first checks on a
// short run that it has at least `clumps` clumps and `bonds` bonds, so the resume has both to rebuild.
void expect_standing_time_scene_resumes(const std::string& tag, const std::string& text, double clumps, double bonds) {
  const std::string scene = scratch_dir("restart_scene_" + tag) + "/" + tag + ".yaml";
  write_text(scene, text);
  const std::string probe = scratch_dir("restart_probe_" + tag);
  ASSERT_EQ(run_cfsim("run " + scene + " -o " + probe + " -q --threads 1 --set time.end=1e-4").exit_code, 0);
  const auto before = read_json(probe + "/summary.json");
  ASSERT_GE(before["metrics"]["standing_time.clumps_made"].get<double>(), clumps) << "the scene must have clumps";
  ASSERT_GE(before["metrics"]["standing_time.bonds_placed"].get<double>(), bonds) << "the scene must have bonds";
  kill_and_resume(tag, scene, " --threads 1 --set run.deterministic=true --set output.checkpoint_interval=0.2 -q", "");
}

// DEM with rigid clumps and parallel bonds: the standing-time set-up of
// configs/verification/dem_standing_time.yaml (1331 spheres, clumps of 5, bonds between the free
// touching pairs) falling onto a floor under gravity. The clumps' bodies are rebuilt from their
// members' fields at resume, the bonds and contact springs come back from the slots.
TEST(Restart, KilledAndResumedDemWithClumpsAndBondsEndsBitIdentical) {
  expect_standing_time_scene_resumes("dem_clumps_bonds", R"(name: dem-clumps-bonds-falling
method: dem
dimension: 3
domain: {min: [-0.001, -0.001, -0.003], max: [0.025, 0.025, 0.025]}
gravity: [0, 0, -9.81]
dem:
  standing_time: {preset: series_1, time: 26 min, clump_size: 5, clump_gap: 0.05 mm}
  walls:
    floor: {plane: {point: [0, 0, 0.0002], normal: [0, 0, 1]}}
  contacts:
    - {between: [paste, paste], law: parallel_bond, preset: cao2018, stiffness_radius: 1 mm, bond_gap: 0.05 mm}
    - {between: [paste, floor], law: linear, normal_stiffness: 5000, shear_stiffness: 1500, friction: 0.4, damping: restitution, restitution: 0.3}
materials:
  paste: {density: 2000}
regions:
  - {name: bed, material: paste, radius: 1 mm, spacing: 2 mm, box: {min: [0.0005, 0.0005, 0.0005], max: [0.0235, 0.0235, 0.0235]}}
time: {end: 0.03}
output: {vtk: true, vtk_interval: 0.01}
run: {seed: 1}
)", 10, 1000);
}

// The same with discs (2D; 341 discs, 10 clumps of 5, 503 bonds): clumps turn about z, their bodies
// come back from the members' fields.
TEST(Restart, KilledAndResumedDiscDemWithClumpsAndBondsEndsBitIdentical) {
  expect_standing_time_scene_resumes("dem_clumps_bonds_2d", R"(name: dem-clumps-bonds-falling-2d
method: dem
dimension: 2
domain: {min: [-0.06, -0.003], max: [0.125, 0.025]}
gravity: [0, -9.81]
dem:
  standing_time: {preset: series_1, time: 46 min, clump_size: 5, clump_gap: 0.05 mm}
  walls:
    floor: {plane: {point: [0, 0.0002], normal: [0, 1]}}
  contacts:
    - {between: [paste, paste], law: parallel_bond, add: true, preset: cao2018, stiffness_radius: 1 mm, bond_gap: 0.05 mm, section: rectangle}
    - {between: [paste, floor], law: linear, normal_stiffness: 5e6, shear_stiffness: 1.5e6, friction: 0.4, damping: restitution, restitution: 0.3}
materials:
  paste: {density: 2000, law: linear, normal_stiffness: 5e5, shear_stiffness: 1.5e5, friction: 0.3, normal_damping: 0.3}
regions:
  - {name: bed, material: paste, radius: 1 mm, spacing: 2 mm, box: {min: [0.0005, 0.0005], max: [0.0635, 0.0235]}}
time: {end: 0.2}
output: {vtk: true, vtk_interval: 0.05}
run: {seed: 1}
)", 8, 300);
}

TEST(Restart, ResumeWithoutCheckpointIsAnInputError) {
  const std::string empty = scratch_dir("restart_empty");
  Result r = run_cfsim("run --resume " + empty);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a run folder"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace cf::test
