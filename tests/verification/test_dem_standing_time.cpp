// The standing-time set-up of the DEM (dem.standing_time): on the 343-sphere bed of
// configs/verification/dem_standing_time.yaml (series_1 mortar, clumps of 5) the set-up makes
// round(N_h / 5) disjoint clumps of 5 touching particles with N_h from (4-23) for that N, bonds
// exactly the pairs of free particles within the bond gap, gives the bonds k_n(t), k_s(t) of
// (4-27, 4-28), and reports all of it in summary.json; the seed sets the realisation; bad inputs
// are refused with their file:line:col. The closed forms are written out here, not taken from
// standing_time.cpp.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/particle_store.hpp"
#include "methods/dem/dem.hpp"
#include "plugin/registry.hpp"
#include "scene/run_model.hpp"
#include "support/support.hpp"

namespace {

using cf::test::read_json;
using cf::test::read_text;
using cf::test::run_cfsim;
using cf::test::scratch_dir;
using cf::test::source_path;
using cf::test::write_text;

const std::string kScene = "configs/verification/dem_standing_time.yaml";
constexpr double kRadius = 1e-3, kGap = 5e-5, kSize = 5;

// Series 1 (Table 4.3): E = 44977 J/mol, t_i = 360 min, T = 22 °C; (4-23) with the printed 273 offset.
double clumped_fraction(double t_min) {
  return std::min(1.0, t_min / 360.0 * std::exp(44977.0 / 8.3144 * (1.0 / 293.0 - 1.0 / 295.0)));
}
// (4-25..4-27) with η = 1 mPa s, N = 1e13 1/m³, T = 295.15 K, Δk_n = 2000, k_n0 = 5500 N/m³ (cao2018).
double kn_closed_form(double t_min, double growth_scale = 1) {
  const double t = 60 * t_min, eta = 1e-3;
  const double nd = 3 * eta / (8 * 1.380649e-23 * 295.15 * t * 1e13 + 3 * eta);
  const double nf = std::max(0.0, 1 - clumped_fraction(t_min) - nd);
  return nf * 2000 * growth_scale + 5500;
}

// The bed set up in-process (one thread), with the store's fields at hand.
struct Bed {
  std::unique_ptr<cf::PluginLoader> loader;  // before the model, which points into it
  std::unique_ptr<const cf::RunModel> model;
  std::unique_ptr<cf::Method> method;
  cf::ParticleStore store;
  std::size_t n = 0;

  Bed(double minutes, int seed, std::vector<std::string> more = {}) {
    omp_set_num_threads(1);
    more.push_back("dem.standing_time.time=" + std::to_string(minutes) + " min");
    more.push_back("run.seed=" + std::to_string(seed));
    loader = std::make_unique<cf::PluginLoader>(std::vector<std::string>{CFSIM_PLUGIN_DIR});
    model = std::make_unique<const cf::RunModel>(cf::parse_scene_file(source_path(kScene), more), *loader);
    method = cf::make_dem(*model);
    method->setup(store);
    n = store.size();
  }
  double distance(std::size_t i, std::size_t j) const {
    const double* x = store.f64("position");
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += (x[i * 3 + a] - x[j * 3 + a]) * (x[i * 3 + a] - x[j * 3 + a]);
    return std::sqrt(d2);
  }
  bool near(std::size_t i, std::size_t j) const { return distance(i, j) <= 2 * kRadius + kGap; }
  // The bonded pairs (store indices), each once: the method's contact records (owner and partner
  // ids, flags with bit 2 for a bond), as its checkpoints hold them.
  std::vector<std::pair<std::size_t, std::size_t>> bonded_pairs() const {
    const auto arrays = method->saved_arrays();
    const std::string &owner = arrays.at("contacts.owner"), &partner = arrays.at("contacts.partner");
    const std::string& flags = arrays.at("contacts.flags");
    std::map<std::int64_t, std::size_t> index;
    for (std::size_t i = 0; i < n; ++i) index[store.ids()[i]] = i;
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t k = 0; k < flags.size(); ++k) {
      std::int64_t o = 0, p = 0;
      std::memcpy(&o, owner.data() + 8 * k, 8), std::memcpy(&p, partner.data() + 8 * k, 8);
      if (p >= 0 && (flags[k] & 2)) pairs.emplace_back(index.at(o), index.at(p));
    }
    return pairs;
  }
  // Persistent particle id → its clump (−1: free).
  std::map<std::int64_t, int> clump_of_id() const {
    std::map<std::int64_t, int> m;
    for (std::size_t i = 0; i < n; ++i) m[store.ids()[i]] = store.i32("clump")[i];
    return m;
  }
};

class StandingTimeBed : public ::testing::TestWithParam<double> {};

TEST_P(StandingTimeBed, ClumpsOfTheFormulaCountAndBondsOnlyBetweenFreeParticles) {
  const double minutes = GetParam();
  Bed bed(minutes, 1);
  ASSERT_EQ(bed.n, 343u);  // 7 x 7 x 7 touching spheres
  const double nh = clumped_fraction(minutes) * bed.n;
  const auto requested = static_cast<std::size_t>(std::floor(nh / kSize + 0.5));
  ASSERT_GT(requested, 0u);

  // Disjoint clumps (one clump index per particle) numbered 0..requested-1, of 5 touching particles each.
  const std::int32_t* clump = bed.store.i32("clump");
  std::map<int, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < bed.n; ++i)
    if (clump[i] >= 0) members[clump[i]].push_back(i);
  ASSERT_EQ(members.size(), requested);
  EXPECT_EQ(members.begin()->first, 0);
  EXPECT_EQ(members.rbegin()->first, static_cast<int>(requested) - 1);
  for (const auto& [c, ms] : members) {
    EXPECT_EQ(ms.size(), static_cast<std::size_t>(kSize)) << "clump " << c;
    // Connected over touching pairs.
    std::set<std::size_t> reached{ms[0]};
    for (bool grew = true; grew;) {
      grew = false;
      for (std::size_t a : ms)
        if (!reached.count(a))
          for (std::size_t b : std::set<std::size_t>(reached))
            if (bed.near(a, b)) {
              reached.insert(a), grew = true;
              break;
            }
    }
    EXPECT_EQ(reached.size(), ms.size()) << "clump " << c << " is not one touching cluster";
  }

  // Every bond joins two free particles, and every pair of free particles within the bond gap is bonded.
  const auto pairs = bed.bonded_pairs();
  const std::size_t bonds = pairs.size();
  for (const auto& [i, j] : pairs) EXPECT_TRUE(clump[i] < 0 && clump[j] < 0) << "bond between particles " << i << " and " << j;
  std::size_t free_pairs = 0;
  for (std::size_t i = 0; i < bed.n; ++i)
    for (std::size_t j = i + 1; j < bed.n; ++j) free_pairs += clump[i] < 0 && clump[j] < 0 && bed.near(i, j);
  EXPECT_EQ(bonds, free_pairs);
  EXPECT_GT(bonds, 0u);

  auto m = bed.method->metrics();
  EXPECT_EQ(m.at("standing_time.clumps_requested"), requested);
  EXPECT_EQ(m.at("standing_time.clumps_made"), requested);
  EXPECT_EQ(m.at("standing_time.bonds_placed"), bonds);
  EXPECT_NEAR(m.at("standing_time.clumped_particles_target"), nh, 1e-9 * nh);
  EXPECT_NEAR(m.at("standing_time.kn_N_per_m3.paste-paste"), kn_closed_form(minutes), 1e-9 * 5500);
}

INSTANTIATE_TEST_SUITE_P(Series1, StandingTimeBed, ::testing::Values(26.0, 46.0),
                         [](const auto& info) { return std::to_string(static_cast<int>(info.param)) + "min"; });

// bond_placement: flocculated (Fig. 4.2 b): round(N_f / 5) flocs of 5 touching free particles
// (floc_size defaults to the clump size), a bond between every pair of them within the bond gap,
// and no bond on any other particle.
TEST(DemStandingTime, FlocculatedPlacementBondsOnlyTheFlocs) {
  const double minutes = 46;
  Bed bed(minutes, 1, {"dem.standing_time.bond_placement=flocculated"});
  ASSERT_EQ(bed.n, 343u);
  const double t = 60 * minutes, eta = 1e-3;
  const double nf = 1 - clumped_fraction(minutes) - 3 * eta / (8 * 1.380649e-23 * 295.15 * t * 1e13 + 3 * eta);
  const auto requested = static_cast<std::size_t>(std::floor(nf * bed.n / kSize + 0.5));
  ASSERT_GE(requested, 2u);
  const std::int32_t* clump = bed.store.i32("clump");
  const auto pairs = bed.bonded_pairs();
  const std::size_t bonds = pairs.size();
  std::set<std::size_t> bonded_particles;
  for (const auto& [i, j] : pairs) {
    EXPECT_TRUE(clump[i] < 0 && clump[j] < 0) << "bond on a clumped particle " << i << " or " << j;
    bonded_particles.insert(i), bonded_particles.insert(j);
  }
  // Every floc member touches another, so the bonded particles are the flocculated ones.
  EXPECT_EQ(bonded_particles.size(), requested * static_cast<std::size_t>(kSize));
  std::size_t floc_pairs = 0, free_pairs = 0;
  for (std::size_t i = 0; i < bed.n; ++i)
    for (std::size_t j = i + 1; j < bed.n; ++j) {
      floc_pairs += bonded_particles.count(i) && bonded_particles.count(j) && bed.near(i, j);
      free_pairs += clump[i] < 0 && clump[j] < 0 && bed.near(i, j);
    }
  EXPECT_EQ(bonds, floc_pairs);
  EXPECT_LT(bonds, free_pairs / 5);  // 30 of 343 particles flocculated against every free one
  auto m = bed.method->metrics();
  EXPECT_EQ(m.at("standing_time.flocs_requested"), requested);
  EXPECT_EQ(m.at("standing_time.flocs_made"), requested);
  EXPECT_EQ(m.at("standing_time.floc_size"), kSize);
  EXPECT_NEAR(m.at("standing_time.flocculated_particles_target"), nf * bed.n, 1e-9 * bed.n);
  EXPECT_EQ(m.at("standing_time.bonds_placed"), bonds);
  // Flocs grow in the same bed as the clumps and leave them as they are.
  EXPECT_EQ(m.at("standing_time.clumps_made"), Bed(minutes, 1).method->metrics().at("standing_time.clumps_made"));
}

// bond_placement: across_clumps: every pair within the bond gap that is not inside one clump is
// bonded, clumped particles included, so the clumps take no bond away from the net.
TEST(DemStandingTime, AcrossClumpsPlacementKeepsTheClumpsBonds) {
  Bed bed(46, 1, {"dem.standing_time.bond_placement=across_clumps"});
  const std::int32_t* clump = bed.store.i32("clump");
  const auto pairs = bed.bonded_pairs();
  const std::size_t bonds = pairs.size();
  std::size_t on_clumps = 0;
  for (const auto& [i, j] : pairs) {
    EXPECT_FALSE(clump[i] >= 0 && clump[i] == clump[j]) << "bond inside clump " << clump[i];
    on_clumps += clump[i] >= 0 || clump[j] >= 0;
  }
  std::size_t expected = 0;
  for (std::size_t i = 0; i < bed.n; ++i)
    for (std::size_t j = i + 1; j < bed.n; ++j) expected += !(clump[i] >= 0 && clump[i] == clump[j]) && bed.near(i, j);
  EXPECT_EQ(bonds, expected);
  EXPECT_GT(on_clumps, 0u);
  EXPECT_GT(bonds, Bed(46, 1).method->metrics().at("standing_time.bonds_placed"));
}

TEST(DemStandingTime, MoreClumpsAt46ThanAt26Minutes) {
  const auto a = Bed(26, 1).method->metrics(), b = Bed(46, 1).method->metrics();
  EXPECT_GT(b.at("standing_time.clumps_made"), a.at("standing_time.clumps_made"));
  EXPECT_GT(b.at("standing_time.clumped_fraction"), a.at("standing_time.clumped_fraction"));
}

TEST(DemStandingTime, TheSeedSetsTheRealisation) {
  const auto first = Bed(26, 1).clump_of_id(), again = Bed(26, 1).clump_of_id(), other = Bed(26, 2).clump_of_id();
  EXPECT_EQ(first, again);
  auto clumped = [](const std::map<std::int64_t, int>& m) {
    std::set<std::int64_t> s;
    for (const auto& [id, c] : m)
      if (c >= 0) s.insert(id);
    return s;
  };
  EXPECT_EQ(clumped(other).size(), clumped(first).size());
  EXPECT_NE(clumped(other), clumped(first));
}

TEST(DemStandingTime, SummaryAndExplainCarryTheFiguresAndTheBondStiffnesses) {
  const std::string out = scratch_dir("dem_standing_time_summary");
  auto r = run_cfsim("run " + source_path(kScene) + " -o " + out + " -q --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(out + "/summary.json");
  const auto& m = j["metrics"];
  EXPECT_NEAR(m["standing_time.clumped_fraction"].get<double>(), 0.0819, 5e-5);  // (4-23) check value
  EXPECT_NEAR(m["standing_time.kn_N_per_m3.paste-paste"].get<double>(), kn_closed_form(26), 1e-6);
  EXPECT_GT(m["standing_time.flocculated_fraction"].get<double>(), 0);
  EXPECT_GT(m["standing_time.equivalent_age_s"].get<double>(), 26 * 60);  // 22 °C ages faster than 20 °C
  EXPECT_EQ(m["standing_time.clumps_made"], m["standing_time.clumps_requested"]);
  EXPECT_EQ(m["bonds_intact"], m["standing_time.bonds_placed"]);  // a bed at rest breaks none
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"].dump();
  bool found = false;
  for (const auto& p : j["parameters"])
    if (p["key"] == "contacts.paste-paste.normal_stiffness") {
      found = true;
      EXPECT_EQ(p["source"], "standing_time");
      EXPECT_NEAR(p["value"].get<double>(), kn_closed_form(26), 1e-6);
    }
  EXPECT_TRUE(found) << j["parameters"].dump();
  auto e = run_cfsim("run " + source_path(kScene) + " --explain");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_NE(e.output.find("[standing_time]"), std::string::npos) << e.output;
  EXPECT_NE(e.output.find("6 of 6 clumps of 5 particles"), std::string::npos) << e.output;
}

// A unit factor on the bonds (the first base set of docs/calibration_dem.md used 45) scales the
// preset's growth only; k_n0 is the bond law's own value.
TEST(DemStandingTime, TheGrowthScaleMultipliesThePresetGrowth) {
  const std::string out = scratch_dir("dem_standing_time_growth_scale");
  auto r = run_cfsim("run " + source_path(kScene) + " -o " + out + " -q --threads 1 --set dem.standing_time.bond_stiffness_growth_scale=45");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(out + "/summary.json");
  EXPECT_NEAR(j["metrics"]["standing_time.kn_N_per_m3.paste-paste"].get<double>(), kn_closed_form(26, 45), 1e-6);
  bool found = false;
  for (const auto& p : j["parameters"])
    if (p["key"] == "dem.standing_time.bond_stiffness_growth.normal") {
      found = true;
      EXPECT_EQ(p["value"].get<double>(), 90000);
      EXPECT_EQ(p["source"], "preset series_1 x 45");
    }
  EXPECT_TRUE(found) << j["parameters"].dump();
  auto e = run_cfsim("validate " + source_path(kScene) + " --set dem.standing_time.bond_stiffness_growth_scale=0");
  EXPECT_EQ(e.exit_code, 2) << e.output;
  EXPECT_NE(e.output.find("dem.standing_time.bond_stiffness_growth_scale: bond_stiffness_growth_scale must be > 0"), std::string::npos) << e.output;
  // With the growth written out the scale would make the explained growth differ from the one used.
  auto both = run_cfsim("validate " + source_path(kScene) +
                        " --set dem.standing_time.bond_stiffness_growth_scale=45 --set dem.standing_time.bond_stiffness_growth.normal=2000");
  EXPECT_EQ(both.exit_code, 2) << both.output;
  EXPECT_NE(both.output.find("bond_stiffness_growth_scale: scales a preset's bond_stiffness_growth"), std::string::npos) << both.output;
}

TEST(DemStandingTime, AShortfallOfClumpsIsReported) {
  // On a 2.2 mm lattice no sphere touches another: no clump can grow.
  const std::string out = scratch_dir("dem_standing_time_shortfall");
  auto r = run_cfsim("run " + source_path(kScene) + " -o " + out + " -q --threads 1 --set regions.0.spacing=2.2mm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: dem.standing_time: made 0 of the"), std::string::npos) << r.output;
  const auto j = read_json(out + "/summary.json");
  EXPECT_EQ(j["metrics"]["standing_time.clumps_made"].get<double>(), 0);
  EXPECT_GT(j["metrics"]["standing_time.clumps_requested"].get<double>(), 0);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("made 0 of the"), std::string::npos);
}

TEST(DemStandingTime, BadInputsAreRefusedWhereTheyAreWritten) {
  const std::string dir = scratch_dir("dem_standing_time_errors");
  const std::string text = read_text(source_path(kScene));
  auto refused = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    const std::string file = dir + "/scene.yaml";
    write_text(file, t);
    auto r = run_cfsim("validate " + file);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    return r.output.substr(0, r.output.find_last_not_of('\n') + 1);
  };
  const std::string f = dir + "/scene.yaml";
  EXPECT_EQ(refused("clump_size: 5", "clump_size: 1"),
            "cfsim: " + f + ":15:17: dem.standing_time.clump_size: a clump links at least two particles, got clump_size 1; a clump "
            "of one particle is a plain particle");
  EXPECT_EQ(refused("clump_gap: 0.05 mm", "clump_gap: 0.05 mm\n    floc_size: 4"),
            "cfsim: " + f + ":17:16: dem.standing_time.floc_size: floc_size sizes the flocs of bond_placement: flocculated; "
            "with free_pairs there are none");
  EXPECT_EQ(refused("clump_gap: 0.05 mm", "clump_gap: 0.05 mm\n    bond_placement: flocculated\n    floc_size: 1"),
            "cfsim: " + f + ":18:16: dem.standing_time.floc_size: a floc links at least two particles, got floc_size 1; a "
            "flocculated particle is bonded to flocculated neighbours");
  EXPECT_EQ(refused("time: 26 min", "time: -5 min"),
            "cfsim: " + f + ":14:11: dem.standing_time.time: time must be >= 0 s, got -5 min (standing time t after mixing)");
  EXPECT_EQ(refused("preset: series_1", "preset: series_9"),
            "cfsim: " + f + ":13:13: dem.standing_time.preset: standing-time model: unknown mortar preset 'series_9' (did you "
            "mean 'series_1'?); valid: series_1, series_2, series_3, series_4");
  EXPECT_EQ(refused("law: parallel_bond, preset: cao2018, stiffness_radius: 1 mm, bond_gap: 0.05 mm",
                    "law: linear, normal_stiffness: 1, shear_stiffness: 1, friction: 0.5"),
            "cfsim: " + f + ":13:5: dem.standing_time: the standing-time model sets the stiffnesses of parallel bonds, but no "
            "contact pair uses a bonding law (such as parallel_bond): give one (its stiffnesses are k_n0, k_s0)");
}

}  // namespace
