// The DEM verification probes (impact, separation, acceleration, conservation, bed; framework/probes/probes.cpp)
// refuse bad inputs where they are written: file:line, the key and its valid range. What they
// measure is checked against analytic values by tests/verification/test_dem_verification.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

// Validates configs/verification/<scene> with `from` replaced by `to`: the run is refused (exit
// 2) with `message`, at the line of the replaced text (or of `line_of`, the probe, where the error
// is the probe's with another section).
void expect_refused(const std::string& scene, const std::string& from, const std::string& to, const std::string& message,
                    const std::string& line_of = "") {
  std::string text = read_text(source_path("configs/verification/" + scene));
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  // One folder per test: ctest runs the tests of this file at the same time.
  const std::string dir = scratch_dir(std::string("dem_probes_errors_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  const std::string file = dir + "/bad.yaml";
  write_text(file, text);
  const std::size_t where = line_of.empty() ? at : text.find(line_of);
  ASSERT_NE(where, std::string::npos) << line_of;
  const auto line = std::count(text.begin(), text.begin() + static_cast<long>(where), '\n') + 1;
  Result r = run_cfsim("validate " + file);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:" + std::to_string(line) + ":"), std::string::npos) << "line " << line << ": " << r.output;
}

TEST(DemProbes, TheVerificationScenesValidate) {
  for (const char* scene : {"dem_impact.yaml", "dem_impact_wall.yaml", "dem_incline.yaml", "dem_incline_block.yaml", "dem_clump_rotor.yaml",
                            "dem_settle_bed.yaml", "dem_bond.yaml", "dem_bond_shear.yaml", "dem_bond_twist.yaml",
                            "dem_bond_bending.yaml", "dem_bond_bending_2d.yaml", "dem_clump_rotor_2d.yaml", "dem_clump_impact_2d.yaml",
                            "dem_incline_block_2d.yaml"}) {
    Result r = run_cfsim("validate " + source_path("configs/verification/") + scene);
    EXPECT_EQ(r.exit_code, 0) << scene << ": " << r.output;
  }
}

TEST(DemProbes, ImpactInputsAreCheckedWhereTheyAreWritten) {
  expect_refused("dem_impact.yaml", "reference_restitution: 0.3723261049", "reference_restitution: 1.5",
                 "reference_restitution must be in [0, 1], got 1.5");
  expect_refused("dem_impact.yaml", "reference_duration: 2.829082559e-4", "reference_duration: 0",
                 "reference_duration must be > 0 s, got 0");
  expect_refused("dem_impact.yaml", "other: 1,", "other: 7,", "no particle with id 7 in this run (its ids run from 0 to 1)");
  expect_refused("dem_impact.yaml", "other: 1,", "other: 0,", "other is the particle itself (0)");
  expect_refused("dem_impact.yaml", "particle: 0,", "particle: 0.5,", "particle is a particle id, a whole number >= 0, got 0.5");
  expect_refused("dem_impact.yaml", "other: 1,", "other: 1, wall: floor,", "an impact probe needs one partner for 'particle'");
  expect_refused("dem_impact_wall.yaml", "wall: floor,", "wall: flor,", "no wall 'flor' under dem.walls (did you mean 'floor'?); walls: floor");
  expect_refused("dem_impact.yaml", "output: {vtk: false}", "output: {vtk: false, probe_interval: 0.001}",
                 "an impact probe times the contact within a step: it needs output.probe_interval: 0", "{type: impact");
  expect_refused("dem_impact.yaml", "reference_duration:", "reference_duratoin:", "unknown key 'reference_duratoin'");
}

TEST(DemProbes, SeparationAccelerationConservationAndBedInputsAreChecked) {
  expect_refused("dem_incline.yaml", "to: 0.06,", "to: 0.02,", "to must be after from = 0.03 s, got 0.02");
  expect_refused("dem_incline.yaml", "particles: [0],", "particles: [3],", "no particle with id 3 in this run (its ids run from 0 to 0)");
  expect_refused("dem_incline_block.yaml", "from: 0.03,", "from: 0.03, wall: floor,", "the slip on a wall is of one particle");
  expect_refused("dem_incline_block.yaml", "reference: 0.5538063306", "reference: 0.5538063306, reference_spin: 1",
                 "reference_spin needs spin_axis");
  expect_refused("dem_clump_rotor.yaml", "{type: conservation, name: clump}", "{type: conservation, name: clump, particles: [-1]}",
                 "particles lists particle ids, whole numbers >= 0, got -1");
  expect_refused("dem_bond.yaml", "reference_speed_ratio: 0.7288689869", "reference_speed_ratio: -1",
                 "reference_speed_ratio must be >= 0, got -1");
  expect_refused("dem_bond.yaml", "other: 1,", "other: 2,", "no particle with id 2 in this run (its ids run from 0 to 1)");
  expect_refused("dem_bond_twist.yaml", "motion: twisting", "motion: twist", "'twist' is not one of opening, sliding, twisting, bending");
  expect_refused("dem_bond_bending_2d.yaml", "motion: bending", "motion: twisting",
                 "discs (2D) spin about z alone and cannot twist about their line of centres; use bending");
  expect_refused("dem_settle_bed.yaml", "packing_max: 0.64", "packing_max: 0.5",
                 "the packing bounds need 0 < packing_min < packing_max <= 1, got 0.55 and 0.5");
  expect_refused("dem_settle_bed.yaml", "grid: 40", "grid: 1", "grid is a whole number of points per side in 2..200, got 1");
  expect_refused("dem_settle_bed.yaml", "max: [0.0385, 0.0385, 0.1]", "max: [0.0385, 0.0385]", "'max' is a corner of the container: 3 coordinates, got 2");
}

}  // namespace
}  // namespace cf::test
