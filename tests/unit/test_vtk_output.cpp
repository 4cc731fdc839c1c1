// The VTK output read back with VTK's own reader: what cfsim writes is what ParaView will see.
// Also a run that goes unstable: exit code 3, a diagnostic naming the step, the particle and the
// quantity, status "unstable" in summary.json, and the last good state kept as last_good.vtp.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using cf::test::read_json;
using cf::test::read_text;
using cf::test::run_cfsim;
using cf::test::scratch_dir;
using cf::test::write_text;

// A 0.2 m x 0.2 m water column in a 0.5 m tank, 100 fluid and 210 wall particles.
std::string tiny_dam_break(const std::string& sph_extra, double end, double vtk_interval, bool hydrostatic) {
  return "name: tiny_dam_break\n"
         "method: sph\n"
         "dimension: 2\n"
         "domain: {min: [-0.1, -0.1], max: [0.6, 0.5]}\n"
         "gravity: [0, -9.81]\n"
         "sph: {spacing: 0.02, " + sph_extra + "}\n"
         "materials:\n"
         "  water: {law: newtonian, density: 1000, viscosity: 0}\n"
         "boundaries:\n"
         "  tank: {}\n"
         "regions:\n"
         "  - {name: column, material: water, box: {min: [0.02, 0.02], max: [0.2, 0.2]}" +
         (hydrostatic ? ", pressure: hydrostatic" : "") + "}\n"
         "  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.5, 0.4], sides: [x-, x+, y-]}}\n"
         "time: {end: " + std::to_string(end) + "}\n"
         "output: {vtk_interval: " + std::to_string(vtk_interval) + "}\n";
}

vtkSmartPointer<vtkPolyData> read_vtp(const std::string& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  if (reader->GetErrorCode() != 0) return nullptr;
  vtkSmartPointer<vtkPolyData> poly = reader->GetOutput();
  return poly;
}

// The DataSet entries of a .pvd: (timestep, file).
std::vector<std::pair<double, std::string>> pvd_entries(const std::string& path) {
  std::vector<std::pair<double, std::string>> out;
  const std::string xml = read_text(path);
  const std::regex entry(R"re(<DataSet timestep="([^"]+)" part="0" file="([^"]+)"/>)re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), entry); it != std::sregex_iterator(); ++it)
    out.emplace_back(std::stod((*it)[1].str()), (*it)[2].str());
  return out;
}

void expect_no_temporaries(const std::string& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    EXPECT_EQ(f.find(".tmp"), std::string::npos) << "left behind: " << e.path();
  }
}

// Checks one snapshot: the arrays, their shapes, and that ids are a permutation of 0..n-1.
void check_snapshot(vtkPolyData* poly, vtkIdType n, int dim) {
  ASSERT_NE(poly, nullptr);
  EXPECT_EQ(poly->GetNumberOfPoints(), n);
  EXPECT_EQ(poly->GetNumberOfVerts(), n);  // one vertex cell per particle, so ParaView draws them
  vtkPointData* pd = poly->GetPointData();
  struct Expected {
    const char* name;
    int components;
  };
  // Vectors have 3 components in 2D too (z = 0), as ParaView's Glyph and Stream Tracer filters expect.
  for (Expected e : {Expected{"velocity", 3}, Expected{"density", 1}, Expected{"pressure", 1}, Expected{"id", 1},
                     Expected{"group", 1}}) {
    vtkDataArray* a = pd->GetArray(e.name);
    ASSERT_NE(a, nullptr) << "no array '" << e.name << "'";
    EXPECT_EQ(a->GetNumberOfComponents(), e.components) << e.name;
    EXPECT_EQ(a->GetNumberOfTuples(), n) << e.name;
  }
  // Positions are the points themselves (z = 0 in 2D), not a second copy as an array.
  EXPECT_EQ(pd->GetArray("position"), nullptr);
  // Work arrays of the integrator stay out of the files.
  for (const char* internal : {"position_n", "velocity_n", "density_n", "acceleration", "density_rate", "mass"})
    EXPECT_EQ(pd->GetArray(internal), nullptr) << internal;
  std::vector<long long> ids;
  vtkDataArray* id = pd->GetArray("id");
  vtkDataArray* rho = pd->GetArray("density");
  vtkDataArray* v = pd->GetArray("velocity");
  for (vtkIdType i = 0; i < n; ++i) {
    ids.push_back(static_cast<long long>(id->GetTuple1(i)));
    EXPECT_TRUE(std::isfinite(rho->GetTuple1(i)) && rho->GetTuple1(i) > 0) << "density of point " << i;
    double x[3];
    poly->GetPoint(i, x);
    EXPECT_TRUE(std::isfinite(x[0]) && std::isfinite(x[1]));
    if (dim == 2) {
      EXPECT_EQ(x[2], 0.0);
      EXPECT_EQ(v->GetComponent(i, 2), 0.0) << "velocity of point " << i;
    }
  }
  std::sort(ids.begin(), ids.end());
  for (vtkIdType i = 0; i < n; ++i) ASSERT_EQ(ids[i], i) << "ids are not a permutation of 0..n-1";
}

TEST(VtkOutput, ReadBackWithVtk) {
  const std::string dir = scratch_dir("vtk_output");
  const std::string scene = dir + "/scene.yaml";
  write_text(scene, tiny_dam_break("sound_speed: 20", 0.01, 0.005, true));
  const std::string out = dir + "/out";
  auto r = run_cfsim("run -q --threads 1 -o " + out + " " + scene);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  auto summary = read_json(out + "/summary.json");
  EXPECT_EQ(summary["status"], "completed");
  const vtkIdType n = summary["particles"]["total"].get<vtkIdType>();
  EXPECT_EQ(n, 310);
  EXPECT_EQ(summary["particles"]["fluid"].get<vtkIdType>(), 100);

  auto entries = pvd_entries(out + "/particles.pvd");
  // t = 0, one at 0.005 s (the first step past it) and the final state at 0.01 s.
  ASSERT_EQ(entries.size(), 3u) << read_text(out + "/particles.pvd");
  EXPECT_EQ(entries.front().first, 0.0);
  EXPECT_NEAR(entries.back().first, summary["simulated_time_s"].get<double>(), 1e-9);
  EXPECT_NEAR(entries.back().first, 0.01, 1e-12);
  for (size_t k = 1; k < entries.size(); ++k) EXPECT_GT(entries[k].first, entries[k - 1].first);
  EXPECT_GE(entries[1].first, 0.005);

  // Every .vtp of the folder is in the series, and every entry of the series is a readable file.
  std::vector<std::string> listed, on_disk;
  for (const auto& [t, f] : entries) listed.push_back(f);
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".vtp") on_disk.push_back(e.path().filename().string());
  std::sort(listed.begin(), listed.end());
  std::sort(on_disk.begin(), on_disk.end());
  EXPECT_EQ(listed, on_disk);
  for (const auto& [t, f] : entries) {
    SCOPED_TRACE(f);
    check_snapshot(read_vtp(out + "/" + f), n, 2);
  }
  expect_no_temporaries(out);

  // The fluid fell: the last snapshot differs from the first (the files are not copies).
  auto first = read_vtp(out + "/" + entries.front().second), last = read_vtp(out + "/" + entries.back().second);
  ASSERT_TRUE(first && last);
  double moved = 0;
  vtkDataArray* v = last->GetPointData()->GetArray("velocity");
  for (vtkIdType i = 0; i < n; ++i) moved = std::max(moved, std::abs(v->GetComponent(i, 1)));
  EXPECT_GT(moved, 0.01);
}

TEST(Unstable, ExitsThreeNamingStepAndParticleAndKeepsLastGoodState) {
  // c0 = 0.5 m/s: the expected density variation g H / c0^2 is about 8, far past the 20 % bound,
  // so the column's collapse exceeds it within a few steps. (No hydrostatic start: at this c0 it
  // would begin beyond the bound.)
  const std::string dir = scratch_dir("unstable");
  const std::string scene = dir + "/scene.yaml";
  write_text(scene, tiny_dam_break("sound_speed: 0.5", 1.0, 0.1, false));
  const std::string out = dir + "/out";
  auto r = run_cfsim("run -q --threads 1 -o " + out + " " + scene);
  ASSERT_EQ(r.exit_code, 3) << r.output;

  const std::regex diagnostic(
      R"(step (\d+) \(t = [0-9.e+-]+ s, dt = [0-9.e+-]+ s\): particle (\d+) \((fluid|boundary)\) has (.+) = ([0-9.e+-]+|nan|inf|-inf); the state of the step before is kept)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, diagnostic)) << r.output;
  EXPECT_EQ(m[4].str(), "density error rho/rho0 - 1 (limit 0.2)") << r.output;
  EXPECT_GT(std::abs(std::stod(m[5].str())), 0.2);
  const long step = std::stol(m[1].str());
  const long particle = std::stol(m[2].str());
  EXPECT_NE(r.output.find("cfsim: error: the simulation went unstable: " + m[0].str()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("last good state: " + out + "/last_good.vtp"), std::string::npos) << r.output;

  auto summary = read_json(out + "/summary.json");
  EXPECT_EQ(summary["status"], "unstable");
  EXPECT_EQ(summary["diagnostic"], m[0].str());
  // The step that failed is the one after the last completed step.
  EXPECT_EQ(summary["steps"].get<long>() + 1, step);
  const vtkIdType n = summary["particles"]["total"].get<vtkIdType>();
  ASSERT_LT(particle, n);

  auto good = read_vtp(out + "/last_good.vtp");
  check_snapshot(good, n, 2);
  // The kept state is the good one: every fluid particle within the density bound.
  vtkDataArray* rho = good->GetPointData()->GetArray("density");
  vtkDataArray* group = good->GetPointData()->GetArray("group");
  int fluid = 0;
  for (vtkIdType i = 0; i < n; ++i) {
    if (group->GetTuple1(i) != 0) continue;
    ++fluid;
    EXPECT_LE(std::abs(rho->GetTuple1(i) / 1000.0 - 1), 0.2) << "point " << i;
  }
  EXPECT_EQ(fluid, 100);
  expect_no_temporaries(out);
}

}  // namespace
