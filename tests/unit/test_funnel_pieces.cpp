// The pieces of the funnel scene: open frustum walls (a shell with no end caps), walls
// holding particles on the inside of a closed frustum and cylinder, a wall removed at a given time
// (the plug, active_until), the balance probe against free fall, points files with radii and the
// strike-off of given points by `minus` (a bed resting on a wall is accepted), output.points, and
// several contact laws on one pair.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/shapes.hpp"
#include "support/support.hpp"

namespace {

using cf::Vec3;
using cf::test::read_json;
using cf::test::read_text;
using cf::test::run_cfsim;
using cf::test::scratch_dir;
using cf::test::write_text;

struct Sphere {
  double x, y, z, r;
};
std::vector<Sphere> read_points(const std::string& path) {
  std::vector<Sphere> out;
  std::istringstream in(read_text(path));
  Sphere s;
  while (in >> s.x >> s.y >> s.z >> s.r) out.push_back(s);
  return out;
}

// Runs `text` as a scene in a scratch folder; returns the folder.
std::string run_scene(const std::string& name, const std::string& text, const std::string& extra = "") {
  const std::string dir = scratch_dir(name);
  write_text(dir + "/scene.yaml", text);
  auto r = run_cfsim("run " + dir + "/scene.yaml -o " + dir + "/out -q --threads 1 " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir + "/out";
}

const char* const kWall = "law: linear, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1";
const char* const kPaste =
    "materials:\n  paste: {density: 2088, law: linear, normal_stiffness: 500, shear_stiffness: 200, friction: 0.2, "
    "normal_damping: 0.3, shear_damping: 0.1}\n";

}  // namespace

// The funnel's cone, open: distance to its lateral surface only, unsigned, on either side; closed,
// the caps count and the inside is negative. Half-angle θ with tan θ = 40/71.
TEST(FunnelGeometry, OpenFrustumIsItsLateralSurface) {
  auto open = cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 0.071, 0.010, 0.050, true);
  auto closed = cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 0.071, 0.010, 0.050, false);
  const double c = 0.071 / std::hypot(0.071, 0.040);  // cos θ
  // On the axis half way up: 30 mm from the wall radially, 35.5 mm from either cap.
  EXPECT_NEAR(open->signed_distance({0, 0, 0.0355}), 0.030 * c, 1e-12);
  EXPECT_NEAR(closed->signed_distance({0, 0, 0.0355}), -0.030 * c, 1e-12);
  // Near the outlet, on the axis: the closed cone's base cap is 1 mm away, the open cone has none.
  EXPECT_NEAR(closed->signed_distance({0, 0, 0.001}), -0.001, 1e-12);
  // The foot of the perpendicular lies below the outlet's end: the distance is to the outlet's rim.
  EXPECT_NEAR(open->signed_distance({0, 0, 0.001}), std::hypot(0.010, 0.001), 1e-12);
  EXPECT_NEAR(open->signed_distance({0, 0, 0.02}), (0.010 + 0.040 * 0.02 / 0.071) * c, 1e-12);
  // Below the outlet on the axis: to the outlet's rim.
  EXPECT_NEAR(open->signed_distance({0, 0, -0.010}), std::hypot(0.010, 0.010), 1e-12);
  // Outside the wall, 1 mm off it along its normal: +1 mm for both.
  const Vec3 n{c, 0, -0.040 / std::hypot(0.071, 0.040)};  // outward normal of the lateral surface
  const Vec3 p{0.030 + 0.001 * n[0], 0, 0.0355 + 0.001 * n[2]};
  EXPECT_NEAR(open->signed_distance(p), 0.001, 1e-12);
  EXPECT_NEAR(closed->signed_distance(p), 0.001, 1e-12);
  auto tube = cf::make_frustum(3, {0, 0, -0.02}, {0, 0, 1}, 0.02, 0.010, 0.010, true);
  EXPECT_NEAR(tube->signed_distance({0.004, 0, -0.01}), 0.006, 1e-12);
  EXPECT_NEAR(tube->signed_distance({0.004, 0, -0.03}), std::hypot(0.006, 0.010), 1e-12);
}

// Spheres shaken inside a closed cone frustum and a closed cylinder (side: inside) under gravity
// along an oblique direction stay inside: every centre at least its radius (less 10 % of it, the
// soft contact's overlap bound here) from the surface, and no particle lost.
TEST(FunnelWalls, ClosedFrustumAndCylinderHoldParticlesInside) {
  for (const std::string shape : {"cone: {base: [0, 0, 0], axis: [0, 0, 1], height: 0.04, base_radius: 0.02, top_radius: 0.01}",
                                  "cylinder: {base: [0, 0, 0], axis: [0, 0, 1], height: 0.04, radius: 0.015}"}) {
    SCOPED_TRACE(shape);
    const std::string text = std::string("name: held\nmethod: dem\ndimension: 3\n") +
                             "domain: {min: [-0.03, -0.03, -0.01], max: [0.03, 0.03, 0.05]}\ngravity: [4, 3, -12.25]\n"
                             "dem:\n  walls:\n    box: {" + shape + ", side: inside, " + kWall + "}\n" + kPaste +
                             "regions:\n  - {material: paste, radius: {min: 1 mm, max: 2 mm}, spacing: 4 mm, velocity: [0.3, -0.2, 0.5],\n"
                             "     cylinder: {base: [0, 0, 0.004], axis: [0, 0, 1], height: 0.03, radius: 0.0075}}\n"
                             "time: {end: 0.3}\noutput: {vtk: false, points: true}\n";
    const std::string out = run_scene("funnel_held", text);
    const auto pts = read_points(out + "/points.txt");
    ASSERT_GT(pts.size(), 50u);
    const bool cone = shape.rfind("cone", 0) == 0;
    auto s = cone ? cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 0.04, 0.02, 0.01) : cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 0.04, 0.015, 0.015);
    double worst = 1;
    for (const auto& p : pts) worst = std::min(worst, -s->signed_distance({p.x, p.y, p.z}) / p.r);
    EXPECT_GT(worst, 0.9) << "smallest distance from the wall, in radii";
    EXPECT_EQ(read_json(out + "/summary.json")["particles"]["total"], pts.size());
  }
}

namespace {

// A small funnel (open cone on an open tube, outlet 8 particle diameters across) closed by a plug
// until `plug_until`, weighed below the outlet, over a closed bin; particles on a lattice in the cone.
std::string small_funnel(double plug_until) {
  return std::string("name: small-funnel\nmethod: dem\ndimension: 3\n") +
         "domain: {min: [-0.05, -0.05, 0], max: [0.05, 0.05, 0.1]}\ngravity: [0, 0, -12.25]\n"
         "dem:\n  walls:\n"
         "    tube: {cylinder: {base: [0, 0, 0.04], axis: [0, 0, 1], height: 0.01, radius: 0.012, open: true}, " + kWall + "}\n"
         "    cone: {cone: {base: [0, 0, 0.05], axis: [0, 0, 1], height: 0.03, base_radius: 0.012, top_radius: 0.030, open: true}, " + kWall + "}\n"
         "    plug: {plane: {point: [0, 0, 0.04], normal: [0, 0, 1]}, active_until: " + std::to_string(plug_until) + ", " + kWall + "}\n"
         "    bin: {box: {min: [-0.045, -0.045, 0.002], max: [0.045, 0.045, 0.2]}, side: inside, " + kWall + "}\n" +
         kPaste +
         "regions:\n  - {material: paste, radius: 1.5 mm, spacing: 4 mm,\n"
         "     cone: {base: [0, 0, 0.046], axis: [0, 0, 1], height: 0.032, base_radius: 0.008, top_radius: 0.025}}\n"
         "probes:\n  - {type: balance, level: 0.04, start: " + std::to_string(plug_until) + ", stall_time: 0.3, empty_fraction: 0}\n"
         "time: {end: 3}\noutput: {vtk: false, probe_interval: 0.005, points: true}\n";
}

}  // namespace

// The plug holds the bed until active_until, then the funnel empties through the outlet: nothing
// below the outlet before, every particle weighed after (the balance's mass is the bed's exactly),
// and the run ends when the funnel is empty.
TEST(FunnelWalls, PlugHoldsUntilItIsPulledThenTheFunnelEmpties) {
  const std::string out = run_scene("funnel_plug", small_funnel(0.3));
  const auto s = read_json(out + "/summary.json");
  const auto& m = s["metrics"];
  const double n = s["particles"]["total"];
  const double mass = n * 2088 * 4.0 / 3.0 * M_PI * std::pow(1.5e-3, 3);
  EXPECT_NEAR(m["initial_mass_kg"].get<double>(), mass, 1e-12 * mass);
  EXPECT_NEAR(m["outflow_mass_kg"].get<double>(), mass, 1e-12 * mass);
  EXPECT_EQ(m["emptied"], true);
  EXPECT_EQ(m["no_flow"], false);
  EXPECT_EQ(s["ended_by"], "balance: emptied (at most 0 of the initial mass above the level)");
  EXPECT_LT(s["simulated_time_s"].get<double>(), 3.0);
  std::istringstream csv(read_text(out + "/balance.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t,outflow_kg,held_kg");
  double t, o, h;
  char c1, c2;
  int before = 0;
  while (csv >> t >> c1 >> o >> c2 >> h)
    if (t < 0.3) {
      EXPECT_EQ(o, 0) << "at t = " << t;
      ++before;
    }
  EXPECT_GE(before, 50);
  // Every particle passed the outlet: all on the floor now.
  for (const auto& p : read_points(out + "/points.txt")) EXPECT_LT(p.z, 0.04);
}

// The balance's flow time against free fall: a column of spheres 10 mm apart with nothing to
// touch falls; sphere k (height h_k above the level) crosses at sqrt(2 h_k / g). With 20 spheres,
// 95 % of the mass has passed when the 19th has crossed.
TEST(FunnelBalance, FlowTimeAndRateOfAFreeFallingColumn) {
  const double g = 10, dz = 0.01;
  std::string pts = "[";
  for (int k = 0; k < 20; ++k) pts += (k ? ", " : "") + std::string("[0, 0, ") + std::to_string(0.105 + k * dz) + "]";
  pts += "]";
  const std::string text = std::string("name: fall\nmethod: dem\ndimension: 3\n") +
                           "domain: {min: [-0.01, -0.01, -0.5], max: [0.01, 0.01, 0.4]}\ngravity: [0, 0, -10]\ndem: {}\n" + kPaste +
                           "regions:\n  - {material: paste, radius: 1 mm, points: " + pts + "}\n"
                           "probes:\n  - {type: balance, level: 0.1, flow_fraction: 0.95, stall_time: 0.5}\n"
                           "time: {end: 0.5, dt_max: 1e-5}\noutput: {vtk: false, probe_interval: 0.001}\n";
  const std::string out = run_scene("funnel_fall", text);
  const auto m = read_json(out + "/summary.json")["metrics"];
  const double m1 = 2088 * 4.0 / 3.0 * M_PI * 1e-9;
  EXPECT_NEAR(m["outflow_mass_kg"].get<double>(), 20 * m1, 1e-12);
  EXPECT_EQ(m["emptied"], true);
  // The 19th sphere (k = 18) crosses at sqrt(2 (0.005 + 0.18) / g); the balance interpolates
  // between samples 1 ms apart, within which the step of one sphere's mass falls.
  const double t19 = std::sqrt(2 * (0.005 + 18 * dz) / g);
  EXPECT_NEAR(m["flow_time_s"].get<double>(), t19, 1.001e-3);
  EXPECT_NEAR(m["mean_outflow_rate_kg_s"].get<double>(), 20 * m1 / t19, 20 * m1 / t19 * 0.01);
  EXPECT_NEAR(m["last_outflow_time_s"].get<double>(), std::sqrt(2 * (0.005 + 19 * dz) / g), 1.001e-3);
}

// No flow: a plug that stays (active_until beyond the end) is a stopped flow with the whole mass
// left; the balance ends the run after stall_time.
TEST(FunnelBalance, NoFlowEndsTheRun) {
  const std::string out = run_scene("funnel_noflow", small_funnel(100), "--set probes.0.start=0");
  const auto s = read_json(out + "/summary.json");
  EXPECT_EQ(s["metrics"]["no_flow"], true);
  EXPECT_EQ(s["metrics"]["outflow_mass_kg"], 0.0);
  EXPECT_NEAR(s["simulated_time_s"].get<double>(), 0.3, 0.006);  // stall_time, to a probe interval
  EXPECT_NE(s["ended_by"].get<std::string>().find("balance: no flow"), std::string::npos) << s["ended_by"];
}

// A bed written by output.points comes back with its radii, and `minus` strikes it off.
TEST(FunnelPoints, PointsFileWithRadiiAndStrikeOff) {
  const std::string dir = scratch_dir("funnel_points");
  write_text(dir + "/bed.txt", "0 0 0.002 0.001\n0 0 0.006 0.0015\n0 0 0.012 0.002\n");
  const std::string text = std::string("name: bed\nmethod: dem\ndimension: 3\n") +
                           "domain: {min: [-0.01, -0.01, 0], max: [0.01, 0.01, 0.02]}\n"
                           // The lowest sphere rests 0.1 mm into the floor: a resting contact, accepted.
                           "dem:\n  walls:\n    floor: {plane: {point: [0, 0, 0.0011], normal: [0, 0, 1]}, " + kWall + "}\n" + kPaste +
                           "regions:\n  - {material: paste, points: bed.txt, minus: [{box: {min: [-1, -1, 0.01], max: [1, 1, 1]}}]}\n"
                           "time: {end: 1e-4}\noutput: {vtk: false, points: true}\n";
  write_text(dir + "/scene.yaml", text);
  auto r = run_cfsim("run " + dir + "/scene.yaml -o " + dir + "/out -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto pts = read_points(dir + "/out/points.txt");
  ASSERT_EQ(pts.size(), 2u);
  std::sort(pts.begin(), pts.end(), [](const Sphere& a, const Sphere& b) { return a.z < b.z; });
  EXPECT_EQ(pts[0].r, 0.001);
  EXPECT_EQ(pts[1].r, 0.0015);
  // 0.6 of its radius into the floor is not a resting contact: refused.
  std::string deep = text;
  deep.replace(deep.find("0.0011]"), 7, "0.0016]");
  write_text(dir + "/deep.yaml", deep);
  r = run_cfsim("run " + dir + "/deep.yaml -o " + dir + "/deep -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("distance 0.0004 m < half its radius, 0.0005 m"), std::string::npos) << r.output;
  // A radius on some lines only, and a radius beside the file's, are refused.
  write_text(dir + "/bad.txt", "0 0 0.002 0.001\n0 0 0.006\n");
  write_text(dir + "/bad.yaml", text.substr(0, text.find("regions:")) + "regions:\n  - {material: paste, points: bad.txt}\ntime: {end: 1e-4}\n");
  r = run_cfsim("run " + dir + "/bad.yaml -o " + dir + "/bad -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.txt:2:1: regions.0.points: expected 3 coordinates and a radius (m), as on the first line"), std::string::npos)
      << r.output;
  write_text(dir + "/both.yaml", text.substr(0, text.find("regions:")) + "regions:\n  - {material: paste, radius: 1 mm, points: bed.txt}\ntime: {end: 1e-4}\n");
  r = run_cfsim("run " + dir + "/both.yaml -o " + dir + "/both -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("the points file gives each particle's radius: drop radius"), std::string::npos) << r.output;
}

// Located errors: `open` on a region, `side: inside` with an open wall, two balances.
TEST(FunnelErrors, OpenShapesAndBalancesAreCheckedAtParse) {
  const std::string base = small_funnel(0.3);
  auto fails = [&](const std::string& find, const std::string& repl, const std::string& message) {
    std::string t = base;
    const auto at = t.find(find);
    ASSERT_NE(at, std::string::npos) << find;
    t.replace(at, find.size(), repl);
    const std::string dir = scratch_dir("funnel_errors");
    write_text(dir + "/s.yaml", t);
    auto r = run_cfsim("validate " + dir + "/s.yaml");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  };
  fails("top_radius: 0.025}", "top_radius: 0.025, open: true}", "an open surface has no inside to fill: 'open' is for walls (dem.walls)");
  fails("radius: 0.012, open: true}, ", "radius: 0.012, open: true}, side: inside, ",
        "an open surface holds particles on both sides: drop 'side'");
  fails("probes:\n", "probes:\n  - {type: balance, name: second, level: 0.02}\n", "a scene has at most one balance probe");
  fails("stall_time: 0.3", "stall_time: 0", "stall_time must be > 0 s, got 0");
}

// Two laws on one pair act in parallel: --explain names both and the time step sees the springs
// added (linear 250 N/m + bond k_n A with A = π (0.5 · 2 mm)²).
TEST(FunnelContacts, LinearAndParallelBondOnOnePair) {
  const std::string text = std::string("name: pair\nmethod: dem\ndimension: 3\n") +
                           "domain: {min: [-0.01, -0.01, -0.01], max: [0.02, 0.02, 0.02]}\n"
                           "dem:\n  contacts:\n"
                           "    - {between: [paste, paste], law: linear, normal_stiffness: 250, shear_stiffness: 100, friction: 0.2}\n"
                           "    - {between: [paste, paste], law: parallel_bond, radius_multiplier: 0.5, normal_stiffness: 1e8, "
                           "shear_stiffness: 600, tensile_strength: 550, shear_strength: 22, stiffness_radius: 2 mm}\n" +
                           kPaste + "regions:\n  - {material: paste, radius: 1 mm, box: {min: [0, 0, 0], max: [0.004, 0.004, 0.004]}}\n"
                           "time: {end: 1e-4}\n";
  const std::string dir = scratch_dir("funnel_pair");
  write_text(dir + "/s.yaml", text);
  auto r = run_cfsim("run --explain " + dir + "/s.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double kn = 250 + 1e8 * M_PI * 1e-6;
  std::ostringstream want;
  want << "contact paste-paste (particle-particle): linear + parallel_bond, k_n = " << kn << " N/m";
  EXPECT_NE(r.output.find(want.str()), std::string::npos) << r.output;
  std::string twice = text;
  const std::string linear = "    - {between: [paste, paste], law: linear, normal_stiffness: 250, shear_stiffness: 100, friction: 0.2}\n";
  twice.insert(twice.find(linear), linear);
  write_text(dir + "/t.yaml", twice);
  r = run_cfsim("validate " + dir + "/t.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("the pair [paste, paste] is given twice with the law linear under dem.contacts"), std::string::npos) << r.output;
}
