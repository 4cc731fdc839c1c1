// The field_means probe: means of per-particle fields over the moving fluid particles against time
// (the dissertation's Figs. 5.6-5.8: mean tau_f* and eta_t of VGM against flow time), through the
// cfsim program; and with it the hydrostatic normal stress of a material (ρ0 |g| times the depth).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/support.hpp"

namespace cf::test {
namespace {

// The CSV a probe wrote: header and rows.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    throw std::runtime_error("no column " + name);
  }
};

Csv read_csv(const std::string& path) {
  Csv c;
  std::stringstream in(read_text(path));
  std::string line, cell;
  std::getline(in, line);
  for (std::stringstream h(line); std::getline(h, cell, ',');) c.header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (std::stringstream r(line); std::getline(r, cell, ',');) row.push_back(std::strtod(cell.c_str(), nullptr));
    c.rows.push_back(row);
  }
  return c;
}

// The CSV holds 10 significant digits.
constexpr double kCsv = 1e-9;

// Two blocks far apart, no gravity: a VGM block (mortar No.7) translating at 0.1 m/s and a Newtonian
// block of density 2000 at rest. Nothing deforms, so the density stays rho0, p = sigma_n = 0,
// gamma_dot = 0 and the VGM particles stay on the pre-failure line: tau_f* = C_w1 = 90 Pa and
// eta_t = eta / cos(theta_f) after the first step, exactly.
const char* kTwoBlocks = R"(name: field_means_two_blocks
method: sph
dimension: 2
domain: {min: [-0.1, -0.1], max: [0.6, 0.2]}
sph: {spacing: 0.01, sound_speed: 10}
materials:
  mortar: {law: vgm, density: 1000, preset: mortar_no7}
  water: {law: newtonian, density: 2000, viscosity: 1}
regions:
  - {name: moving, material: mortar, box: {min: [0, 0], max: [0.1, 0.05]}, velocity: [0.1, 0]}
  - {name: still, material: water, box: {min: [0.3, 0], max: [0.36, 0.1]}}
time: {end: 1.0e-3}
output: {vtk: false, probe_interval: 0}
probes:
  - {type: field_means, name: fast, fields: [density, tau_f_star, vgm.eta_t], min_speed: 0.05}
  - {type: field_means, name: all, fields: [density, tau_f_star], min_speed: 0}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the scene");
  return text.replace(at, from.size(), to);
}

// Two columns of VGM mortar at rest, 5 x 20 and 5 x 5 particles on the lattice (k + 1/2) dx, far
// enough apart to lie in different columns of width 2H. One step from rest: the laws see the initial
// positions (the predictor moves nothing), rho = rho0 and p = 0 exactly.
const char* kTwoColumns = R"(name: hydrostatic_sigma_n
method: sph
dimension: 2
domain: {min: [-0.05, -0.05], max: [0.5, 0.3]}
gravity: [0, -9.81]
sph: {spacing: 0.01, sound_speed: 20}
materials:
  mortar: {law: vgm, density: 2000, preset: mortar_no7, normal_stress: hydrostatic}
regions:
  - {name: tall, material: mortar, box: {min: [0, 0], max: [0.05, 0.2]}, offset: [0.5, 0.5]}
  - {name: low, material: mortar, box: {min: [0.2, 0], max: [0.25, 0.05]}, offset: [0.5, 0.5]}
time: {end: 1, max_steps: 1}
output: {vtk: false, probe_interval: 0}
probes:
  - {type: field_means, name: sn, fields: [normal_stress], min_speed: 0}
)";

}  // namespace

TEST(HydrostaticNormalStress, IsRhoGTimesTheDepthBelowTheSurfaceOfTheParticlesColumn) {
  const std::string dir = scratch_dir("hydrostatic_sigma_n");
  for (const char* option : {"hydrostatic", "pressure"}) {
    write_text(dir + "/scene.yaml", replaced(kTwoColumns, "normal_stress: hydrostatic", std::string("normal_stress: ") + option));
    Result r = run_cfsim("run " + dir + "/scene.yaml -o " + dir + "/" + option + " -q --threads 1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Csv c = read_csv(dir + "/" + option + "/sn.csv");
    ASSERT_EQ(c.rows.size(), 2u);
    ASSERT_EQ(c.rows[1][1], 125) << "5 x 20 + 5 x 5 particles";
    const double mean = c.rows[1][2];
    if (std::string(option) == "pressure") {
      EXPECT_EQ(mean, 0) << "max(p, 0) with p = 0 at rest";
      continue;
    }
    // Surface half a spacing above each column's top row: mean depths 0.1 m (tall) and 0.025 m (low).
    // (One surface for the whole scene would put the low column 0.175 m deep.)
    const double rho_g = 2000 * 9.81, expected = rho_g * (100 * 0.1 + 25 * 0.025) / 125;
    EXPECT_NEAR(mean, expected, kCsv * expected + 1e-9);
  }
  // A law that takes no normal stress, or gravity off the axes: refused, located.
  write_text(dir + "/newtonian.yaml",
             replaced(kTwoColumns, "law: vgm, density: 2000, preset: mortar_no7", "law: newtonian, density: 2000, viscosity: 1"));
  Result r = run_cfsim("validate " + dir + "/newtonian.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(":8:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("law 'newtonian' of material 'mortar' uses no normal stress"), std::string::npos) << r.output;
  write_text(dir + "/tilted.yaml", replaced(kTwoColumns, "gravity: [0, -9.81]", "gravity: [1, -9.81]"));
  r = run_cfsim("validate " + dir + "/tilted.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("needs gravity along one coordinate axis"), std::string::npos) << r.output;
}

TEST(FieldMeansProbe, AveragesOverTheMovingParticlesOfTheMaterialsThatHaveTheField) {
  const std::string dir = scratch_dir("field_means_two_blocks");
  write_text(dir + "/scene.yaml", kTwoBlocks);
  Result r = run_cfsim("run " + dir + "/scene.yaml -o " + dir + "/out -q --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = read_json(dir + "/out/summary.json");
  const double n_fluid = summary["particles"]["fluid"].get<double>();
  const Csv fast = read_csv(dir + "/out/fast.csv"), all = read_csv(dir + "/out/all.csv");
  ASSERT_EQ(fast.header, (std::vector<std::string>{"t", "moving", "density", "tau_f_star", "vgm.eta_t"}));
  ASSERT_EQ(all.header, (std::vector<std::string>{"t", "moving", "density", "tau_f_star"}));
  ASSERT_GE(fast.rows.size(), 3u);
  ASSERT_EQ(fast.rows.size(), all.rows.size());
  const double n_mortar = fast.rows[0][1];
  EXPECT_GT(n_mortar, 10);
  EXPECT_LT(n_mortar, n_fluid);
  const double eta_t = 455 / std::cos(0.062);
  for (std::size_t k = 0; k < fast.rows.size(); ++k) {
    const auto& f = fast.rows[k];
    const auto& a = all.rows[k];
    EXPECT_EQ(f[1], n_mortar) << "row " << k;                 // only the translating block moves
    EXPECT_NEAR(f[2], 1000, kCsv * 1000) << "row " << k;       // its density alone
    EXPECT_NEAR(f[4], eta_t, kCsv * eta_t) << "row " << k;     // init_state, then every step
    EXPECT_EQ(a[1], n_fluid) << "row " << k;                   // min_speed 0: every fluid particle
    // Both blocks' densities, weighted by their counts.
    const double weighted = (n_mortar * 1000 + (n_fluid - n_mortar) * 2000) / n_fluid;
    EXPECT_NEAR(a[2], weighted, kCsv * weighted) << "row " << k;
    if (k == 0) {
      EXPECT_TRUE(std::isnan(f[3])) << "tau_f* is not a number before the first step";
    } else {
      // The law's field over the VGM particles only: the Newtonian block has none.
      EXPECT_NEAR(f[3], 90, kCsv * 90) << "row " << k;
      EXPECT_NEAR(a[3], 90, kCsv * 90) << "row " << k;
    }
  }
  EXPECT_NEAR(summary["metrics"]["fast_tau_f_star_last"].get<double>(), 90, 1e-12);
  EXPECT_NEAR(summary["metrics"]["all_density_first"].get<double>(), all.rows[0][2], kCsv * all.rows[0][2]);
}

TEST(FieldMeansProbe, VgmColumnEndToEnd) {
  // configs/verification/vgm_column.yaml: mortar No.7 (preset) collapsing. The contact angle and
  // eta_t of the moving particles fall as they accumulate shear strain (Figs. 5.6-5.8); their mean
  // tau_f* need not (the moving set changes, and with it sigma_n), but it stays between the bounds
  // (5-23) sets at the same mean sigma_n, which is linear in sigma_n: C_w1 + sigma_n tan(phi) (theta
  // = 0) and C_w1 + sigma_n tan(theta_f + phi) (theta = theta_f).
  const std::string dir = scratch_dir("field_means_vgm_column");
  Result r = run_cfsim("run " + source_path("configs/verification/vgm_column.yaml") + " -o " + dir + " -q --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = read_json(dir + "/summary.json");
  EXPECT_EQ(summary["status"], "completed");
  const auto& m = summary["metrics"];
  EXPECT_LT(m["vgm_means_eta_t_last"].get<double>(), m["vgm_means_eta_t_first"].get<double>());
  EXPECT_LT(m["vgm_means_theta_last"].get<double>(), 0.9 * m["vgm_means_theta_first"].get<double>());
  EXPECT_GT(m["vgm_means_shear_strain_last"].get<double>(), 0.1);
  EXPECT_GT(m["front_distance_mm"].get<double>(), 105) << "the front leaves the column's 100 mm";
  const Csv c = read_csv(dir + "/vgm_means.csv");
  ASSERT_EQ(c.header, (std::vector<std::string>{"t", "moving", "tau_f_star", "eta_t", "theta", "shear_strain", "normal_stress"}));
  EXPECT_EQ(c.rows.front()[1], 0) << "nothing moves at t = 0";
  const double c_w1 = 90, phi = 0.030, theta_f = 0.062, eta = 455;
  int rows_moving = 0;
  for (const auto& row : c.rows) {
    if (row[1] == 0) continue;
    ++rows_moving;
    const double tau = row[c.col("tau_f_star")], sn = row[c.col("normal_stress")];
    EXPECT_GT(tau, c_w1 + sn * std::tan(phi)) << "t = " << row[0];
    EXPECT_LT(tau, c_w1 + sn * std::tan(theta_f + phi)) << "t = " << row[0];
    EXPECT_GT(row[c.col("eta_t")], eta) << "t = " << row[0];
    EXPECT_LT(row[c.col("eta_t")], eta / std::cos(theta_f)) << "t = " << row[0];
    EXPECT_GT(row[c.col("theta")], 0) << "t = " << row[0];
    EXPECT_LT(row[c.col("theta")], theta_f) << "t = " << row[0];
  }
  EXPECT_GT(rows_moving, 20);
}

TEST(FieldMeansProbe, UnknownOrAbsentFieldsAreInputErrors) {
  const std::string dir = scratch_dir("field_means_errors");
  const std::string typo = replaced(kTwoBlocks, "tau_f_star, vgm.eta_t", "tau_f_str, vgm.eta_t");
  write_text(dir + "/typo.yaml", typo);
  Result r = run_cfsim("validate " + dir + "/typo.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no per-particle field 'tau_f_str' to average (did you mean 'tau_f_star'?)"), std::string::npos)
      << r.output;
  // An inviscid scene has no mu_app: said before the run.
  std::string inviscid = replaced(kTwoBlocks, "law: vgm, density: 1000, preset: mortar_no7", "law: newtonian, density: 1000, viscosity: 0");
  inviscid = replaced(inviscid, "viscosity: 1}", "viscosity: 0}");
  inviscid = replaced(inviscid, "[density, tau_f_star, vgm.eta_t]", "[mu_app]");
  inviscid = replaced(inviscid, "[density, tau_f_star]", "[density]");
  write_text(dir + "/inviscid.yaml", inviscid);
  r = run_cfsim("validate " + dir + "/inviscid.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("this scene has no 'mu_app' field to average"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(":15:"), std::string::npos) << "the error names the probe's line\n" << r.output;
}

}  // namespace cf::test
