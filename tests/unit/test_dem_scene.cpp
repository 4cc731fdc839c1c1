// DEM scenes: bad inputs get located, actionable errors; --explain shows only what the scene uses;
// the combination rule gives the contact's values; contact history survives reorders.
#include <omp.h>

#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "methods/dem/dem.hpp"
#include "plugin/registry.hpp"
#include "scene/run_model.hpp"
#include "support/support.hpp"

namespace {

// Line numbers matter: the expected messages below name them.
const char* const kBase =
    "name: grains\n"                                                                                   // 1
    "method: dem\n"                                                                                    // 2
    "dimension: 3\n"                                                                                   // 3
    "domain: {min: [-0.01, -0.01, -0.01], max: [0.02, 0.02, 0.03]}\n"                                  // 4
    "gravity: [0, 0, -9.81]\n"                                                                         // 5
    "dem:\n"                                                                                           // 6
    "  walls:\n"                                                                                       // 7
    "    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, law: linear, normal_stiffness: 4000, "
    "shear_stiffness: 1000, friction: 0.4}\n"                                                          // 8
    "materials:\n"                                                                                     // 9
    "  grains: {density: 2088, law: linear, normal_stiffness: 2000, shear_stiffness: 1000, friction: 0.2}\n"  // 10
    "regions:\n"                                                                                       // 11
    "  - {material: grains, radius: 1 mm, jitter: 0.04 mm, box: {min: [0.002, 0.002, 0.002], max: [0.01, 0.01, 0.01]}}\n"  // 12
    "time: {end: 1}\n";                                                                                // 13

std::string edit(const std::string& find, const std::string& replace) {
  std::string s = kBase;
  auto at = s.find(find);
  EXPECT_NE(at, std::string::npos) << find;
  if (at != std::string::npos) s.replace(at, find.size(), replace);
  return s;
}

struct Prepared {
  std::unique_ptr<cf::PluginLoader> loader;
  std::unique_ptr<const cf::RunModel> model;
  std::unique_ptr<cf::Method> method;
  cf::ParticleStore store;
};

std::unique_ptr<Prepared> prepare(const std::string& text) {
  omp_set_num_threads(1);
  auto p = std::make_unique<Prepared>();
  p->loader = std::make_unique<cf::PluginLoader>(std::vector<std::string>{CFSIM_PLUGIN_DIR});
  p->model = std::make_unique<const cf::RunModel>(cf::parse_scene_text(text, "dem.yaml"), *p->loader);
  p->method = cf::make_dem(*p->model);
  p->method->setup(p->store);
  return p;
}

std::string error_of(const std::string& text) {
  try {
    prepare(text);
  } catch (const cf::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(DemScene, NegativeStiffnessIsRejectedWithItsRange) {
  EXPECT_EQ(error_of(edit("normal_stiffness: 2000", "normal_stiffness: -5")),
            "dem.yaml:10:58: materials.grains.normal_stiffness: normal_stiffness must be > 0 N/m, got -5 (k_n, normal spring)");
}

TEST(DemScene, NegativeFrictionIsRejectedWithItsRange) {
  EXPECT_EQ(error_of(edit("friction: 0.2", "friction: -0.1")),
            "dem.yaml:10:97: materials.grains.friction: friction must be >= 0, got -0.1 (f, Coulomb friction coefficient)");
}

TEST(DemScene, NonPositiveBondRadiusMultiplierIsRejectedWithItsRange) {
  EXPECT_EQ(error_of(edit("  walls:\n", "  contacts:\n    - {between: [grains, grains], law: parallel_bond, preset: cao2018, "
                                        "radius_multiplier: 0}\n  walls:\n")),
            "dem.yaml:8:91: dem.contacts.0.radius_multiplier: radius_multiplier must be > 0, got 0 (lambda: bond radius r = "
            "lambda min(r_i, r_j))");
}

TEST(DemScene, ClumpOfOneParticleIsRejected) {
  EXPECT_EQ(error_of(edit("  walls:\n", "  clumps: {law: clump, members: [[3]]}\n  walls:\n")),
            "dem.yaml:7:34: dem.clumps.members.0: a clump links at least two particles; a clump of one particle is a plain "
            "particle");
}

TEST(DemScene, WallOverlappingParticlesAtTheStartIsRejected) {
  const std::string msg = error_of(edit("point: [0, 0, 0]", "point: [0, 0, 0.0025]"));
  EXPECT_NE(msg.find("dem.yaml:8:12: dem.walls.floor: wall 'floor' overlaps particle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("move the wall or the region"), std::string::npos) << msg;
}

TEST(DemScene, DifferentValuesOfAnUncombinedParameterNeedThePair) {
  EXPECT_EQ(error_of(edit("friction: 0.2}", "friction: 0.2, normal_damping: 0.3}")),
            "dem.yaml:8:59: dem.walls.floor.law: grains and floor give different normal_damping (0.3, 0); this parameter is "
            "not combined: give the pair under dem.contacts");
}

TEST(DemScene, RemovedMaxContactsKeyIsRejectedWithWhy) {
  const std::string msg = error_of(edit("  walls:\n", "  max_contacts: 16\n  walls:\n"));
  EXPECT_NE(msg.find("dem.yaml:7:3: dem.max_contacts: dem.max_contacts is no longer a setting"), std::string::npos) << msg;
  EXPECT_NE(msg.find("remove the key"), std::string::npos) << msg;
}

TEST(DemScene, SphSectionInADemSceneIsRejected) {
  EXPECT_EQ(error_of(edit("dem:\n", "sph: {spacing: 1}\ndem:\n")),
            "dem.yaml:6:6: sph: the sph section belongs to method: sph; this scene is method: dem");
}

TEST(DemScene, SeriesMinCombinesStiffnessInSeriesAndFrictionByTheMinimum) {
  auto p = prepare(kBase);
  ASSERT_EQ(p->model->dem_pairs().size(), 2u);
  const cf::DemPair& pp = p->model->dem_pairs()[0];
  const cf::DemPair& pw = p->model->dem_pairs()[1];
  EXPECT_EQ(pp.label, "grains-grains");
  EXPECT_DOUBLE_EQ(pp.values["normal_stiffness"], 1000);  // 2000 in series with 2000
  EXPECT_DOUBLE_EQ(pp.values["friction"], 0.2);
  EXPECT_EQ(pw.label, "grains-floor");
  EXPECT_DOUBLE_EQ(pw.values["normal_stiffness"], 2000 * 4000.0 / 6000.0);
  EXPECT_DOUBLE_EQ(pw.values["shear_stiffness"], 500);
  EXPECT_DOUBLE_EQ(pw.values["friction"], 0.2);
}

TEST(DemScene, PerPairValuesWinOverTheCombination) {
  auto p = prepare(edit("  walls:\n", "  contacts:\n    - {between: [grains, floor], law: linear, normal_stiffness: 2000, "
                                      "shear_stiffness: 571.4, friction: 0.4}\n  walls:\n"));
  const cf::DemPair& pw = p->model->dem_pairs()[1];
  EXPECT_DOUBLE_EQ(pw.values["normal_stiffness"], 2000);
  EXPECT_DOUBLE_EQ(pw.values["friction"], 0.4);
}

TEST(DemScene, ExplainShowsNoSphFieldsAndOnlyTheNamedContactPlugin) {
  const std::string dir = cf::test::scratch_dir("dem_scene_explain");
  cf::test::write_text(dir + "/dem.yaml", kBase);
  auto r = cf::test::run_cfsim("run --explain " + dir + "/dem.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("contact linear"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("method: dem"), std::string::npos);
  EXPECT_EQ(r.output.find("constitutive"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("boundary "), std::string::npos) << r.output;
  // Only the contact plugin the scene names is loaded and listed: no other contact law.
  for (const char* other : {"parallel_bond", "clump"}) EXPECT_EQ(r.output.find(other), std::string::npos) << other << r.output;
  // The allocated fields: the DEM's and the linear law's contact state, none of the SPH's.
  const auto from = r.output.find("fields ("), to = r.output.find("bytes per particle");
  ASSERT_NE(from, std::string::npos);
  const std::string fields = r.output.substr(from, to - from);
  for (const char* absent : {" density ", " pressure ", " shear_rate ", " mu_app ", " acceleration ", "[sph]"})
    EXPECT_EQ(fields.find(absent), std::string::npos) << absent << " in\n" << fields;
  for (const char* present : {" angular_velocity ", " radius "})
    EXPECT_NE(fields.find(present), std::string::npos) << present << " not in\n" << fields;
  // The linear law's shear springs are kept beside the neighbour list, not per particle.
  EXPECT_EQ(fields.find("shear_spring"), std::string::npos) << fields;
  EXPECT_NE(r.output.find("contact state beside the lists"), std::string::npos) << r.output;
}

TEST(DemScene, ContactHistorySurvivesNeighbourRebuildsAndReorders) {
  // A block of spheres resting on the floor under gravity with friction: tangential springs load up.
  // A forced rebuild (reorder) between two steps must not change the result of the next step.
  auto a = prepare(kBase), b = prepare(kBase);
  for (int s = 0; s < 1500; ++s) {
    a->method->begin_step(a->store), a->method->advance(a->store);
    b->method->begin_step(b->store), b->method->advance(b->store);
  }
  // Reverse b's particle order by hand, as a checkpoint resumed into another order would be: every
  // contact is now seen from its other particle, and resume() must give each listed pair its
  // history (odd fields negated) from the saved contacts.
  const auto contacts = b->method->saved_arrays();
  std::vector<std::size_t> order(b->store.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = order.size() - 1 - i;
  b->store.reorder(order);
  b->method->restore_arrays(contacts);
  b->method->resume(b->store);
  for (int s = 0; s < 50; ++s) {
    a->method->begin_step(a->store), a->method->advance(a->store);
    b->method->begin_step(b->store), b->method->advance(b->store);
  }
  const std::size_t n = a->store.size();
  std::vector<double> va(n * 3), vb(n * 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      va[a->store.ids()[i] * 3 + c] = a->store.f64("velocity")[i * 3 + c];
      vb[b->store.ids()[i] * 3 + c] = b->store.f64("velocity")[i * 3 + c];
    }
  double max_diff = 0, max_v = 0;
  for (std::size_t k = 0; k < n * 3; ++k) max_diff = std::max(max_diff, std::abs(va[k] - vb[k])), max_v = std::max(max_v, std::abs(va[k]));
  EXPECT_GT(max_v, 0);
  EXPECT_LT(max_diff, 1e-9 * max_v + 1e-15);
}
