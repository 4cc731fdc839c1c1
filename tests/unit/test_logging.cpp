// The run's log: warnings at their level in the output folder's cfsim.log and in summary.json, the
// terminal's level set by -q, -v and --log-level, no progress line in the file.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

std::string still_water(const std::string& out, const std::string& extra) {
  return "run " + source_path("configs/verification/still_water.yaml") + " -o " + out +
         " --threads 1 --set time.max_steps=5 --set output.vtk=false " + extra;
}

}  // namespace

TEST(Logging, ARunWritesItsWarningsIntoCfsimLogAtTheirLevelAndIntoTheSummary) {
  const std::string dir = scratch_dir("logging_warning");
  // c0 = 15 m/s is below the Morris et al. criterion for the 0.49 m column (21.9 m/s): a warning,
  // and the run still completes its 5 steps.
  Result r = run_cfsim(still_water(dir + "/out", "--set sph.sound_speed=15 -q"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string log = read_text(dir + "/out/cfsim.log");
  EXPECT_NE(log.find("] [info] running still_water_2d (sph, 2D, "), std::string::npos) << log;
  const std::string warning = "sph.sound_speed (--set): c0 = 15 m/s is below the Morris et al. criterion";
  EXPECT_NE(log.find("] [warning] " + warning), std::string::npos) << log;
  EXPECT_EQ(log.find("ETA"), std::string::npos) << "the progress line is never in the log";
  const auto s = read_json(dir + "/out/summary.json");
  ASSERT_EQ(s["warnings"].size(), 1u) << s["warnings"];
  EXPECT_EQ(s["warnings"][0].get<std::string>().rfind(warning, 0), 0u) << s["warnings"];
  // -q: warnings on the terminal, info lines not.
  EXPECT_NE(r.output.find("cfsim: warning: " + warning), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("running still_water_2d"), std::string::npos) << r.output;
}

TEST(Logging, VerboseShowsDebugLinesAndAnUnknownLevelIsRefusedWithTheValidOnes) {
  const std::string dir = scratch_dir("logging_levels");
  // A checkpoint after every step logs a debug line each.
  Result r = run_cfsim(still_water(dir + "/v", "--set output.checkpoint_interval=1e-9 -v"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cfsim: debug: checkpoint at step 1 "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("running still_water_2d"), std::string::npos) << r.output;
  EXPECT_NE(read_text(dir + "/v/cfsim.log").find("] [debug] checkpoint at step"), std::string::npos);
  // The default level keeps debug lines off the terminal and out of the file.
  r = run_cfsim(still_water(dir + "/d", "--set output.checkpoint_interval=1e-9"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("debug"), std::string::npos) << r.output;
  EXPECT_EQ(read_text(dir + "/d/cfsim.log").find("[debug]"), std::string::npos);

  r = run_cfsim(still_water(dir + "/x", "--log-level loud"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--log-level: unknown log level 'loud': one of trace, debug, info, warning, error, off"), std::string::npos)
      << r.output;
}

TEST(Logging, AnErrorOfTheSetUpIsRecordedInTheLogAndABadSceneMakesNoFolder) {
  const std::string dir = scratch_dir("logging_set_up_error");
  // Two fluid lattices 0.3 spacings apart: the set-up finds the overlap once the particles exist.
  write_text(dir + "/overlap.yaml", R"(name: overlap
method: sph
dimension: 2
domain: {min: [-0.1, -0.1], max: [0.4, 0.2]}
sph: {spacing: 0.01, sound_speed: 10}
materials:
  water: {law: newtonian, density: 1000, viscosity: 1}
regions:
  - {name: a, material: water, box: {min: [0, 0], max: [0.1, 0.05]}}
  - {name: b, material: water, box: {min: [0.05, 0], max: [0.15, 0.05]}, offset: [0.2, 0.2]}
time: {end: 0.1}
)");
  Result r = run_cfsim("run " + dir + "/overlap.yaml -o " + dir + "/out --threads 1");
  ASSERT_EQ(r.exit_code, 2) << r.output;
  const std::string log = read_text(dir + "/out/cfsim.log");
  EXPECT_NE(log.find("] [error] " + dir + "/overlap.yaml: regions: regions overlap: particles of '"), std::string::npos) << log;
  // An error the scene's checks find before any particle exists leaves no folder (and no log).
  r = run_cfsim(still_water(dir + "/bad", "--set sph.cfl=7"));
  ASSERT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cfsim: --set: sph.cfl: cfl must be in (0, 1], got 7"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(dir + "/bad/cfsim.log").good());
}

}  // namespace cf::test
