// A validated scene description: what the YAML file says, in SI, with every value's source
// recorded. The schema is documented in docs/scenes.md; parse_scene_file() checks structure, keys,
// units and ranges (each method's own section through the method registry); the run model
// (run_model.hpp) loads the plugins it names and checks their parameters. Immutable from then on.
#pragma once

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/errors.hpp"
#include "geometry/fill.hpp"
#include "geometry/shapes.hpp"
#include "methods/dem/standing_time.hpp"
#include "neighbors/domain.hpp"
#include "plugin/plugin_api.hpp"
#include "scene/yaml_cursor.hpp"
#include "solvers/linear_solver.hpp"

namespace cf {

// One resolved number, for --explain and summary.json.
struct ResolvedValue {
  std::string path;
  double value = 0;
  std::string unit;
  std::string source;  // "file:line:col", "default", "--set", "derived", "preset NAME"
};

// A plugin named by the scene with its parameters as written; the run model loads it and checks them.
struct PluginUse {
  PluginKind kind = PluginKind::constitutive;
  std::string name;
  std::string key_path;     // e.g. materials.mortar
  SourceLocation where;     // of the law/plugin name
  YAML::Node params;        // the mapping holding the parameters (other keys excluded below)
  std::vector<std::string> reserved;  // keys of that mapping that are not plugin parameters
  std::string preset;
  SourceLocation preset_where;
};

struct MaterialSpec {
  std::string name;
  double density = 0;
  PluginUse law;  // DEM: the material's contact properties; name empty when it gives none
  // sigma_n handed to a law that asks for it: max(p, 0), or rho0 |g| times the depth below the free
  // surface above the particle (the hydrostatic alternative).
  bool hydrostatic_normal_stress = false;
  SourceLocation normal_stress_where;
};

struct BoundarySpec {
  std::string name;
  bool no_slip = true;  // viscous coupling with the wall's velocity; false: free slip
  std::optional<SourceLocation> viscous_where;  // where `viscous:` is written, if it is
  // false: the wall only pushes. A fluid particle's tension (p < 0) is not felt across the pair, so
  // mortar can part from a wall that moves away (a lifted cone) instead of being sucked along.
  bool adhesion = true;
  VelocityProgram motion;
  std::optional<PluginUse> law;  // extra wall force (repulsive, murata_slip)
};

struct RegionSpec {
  std::string name;
  SourceLocation where;
  int material = -1;  // index into materials (fluid), or
  int boundary = -1;  // index into boundaries (boundary particles)
  std::shared_ptr<Shape> shape;
  std::vector<std::shared_ptr<Shape>> minus;
  bool walls = false;  // shape is unused; wall layers around [walls_lo, walls_hi]
  Vec3 walls_lo{0, 0, 0}, walls_hi{0, 0, 0};
  std::vector<std::string> walls_sides;
  int walls_layers = 0;  // 0: auto, enough to fill the kernel support
  Vec3 offset{0, 0, 0};  // lattice offset, in spacings
  Vec3 velocity{0, 0, 0};
  bool hydrostatic = false;
  // DEM particles: radii uniform in [radius_min, radius_max]; on a lattice of `spacing` (0: 2.1
  // radius_max) jittered by up to ±jitter per axis, or at given centres (`points`).
  double radius_min = 0, radius_max = 0;
  double spacing = 0, jitter = 0;
  std::vector<Vec3> points;
  bool has_points = false;
  // Radii given with the points (a file of "x y z r" lines): they replace `radius`.
  std::vector<double> point_radii;
  bool point_radii_given = false;
  Vec3 angular_velocity{0, 0, 0};
};

// DEM: a wall is the surface of a solid from the shared geometry, with prescribed motion.
struct WallSpec {
  std::string name;
  SourceLocation where;
  std::shared_ptr<Shape> shape;
  bool inside = false;  // particles inside the solid (a container) rather than outside it
  VelocityProgram motion;
  PluginUse law;  // contact properties of the wall; name empty when it gives none
  double active_until = std::numeric_limits<double>::infinity();  // the wall exists while t < active_until
  // When the wall is there: both stages, or only the settle stage (a fill collar) or the flow.
  enum class Stage { both, settle, flow } stage = Stage::both;
};

// DEM: contact parameters given for one pair of entities (two materials, or a material and a wall).
struct ContactPairSpec {
  SourceLocation where;
  std::string a, b;
  PluginUse law;
  bool add = false;  // acts in parallel with the pair's law (a parallel bond beside the linear contact)
};

// DEM: a rigid clump made of the particles with these ids (ids count the particles from 0 in
// region order, as the regions create them).
struct ClumpSpec {
  SourceLocation where;
  std::vector<std::int64_t> members;
};

// DEM: the standing-time set-up (dem.standing_time; framework/methods/dem/STANDING_TIME.md).
struct StandingTimeSpec {
  bool given = false;
  SourceLocation where;
  std::string preset;           // empty: every input given
  dem::StandingTimeInputs inputs;  // kn0, ks0 are the bonding law's stiffnesses (RunModel)
  double time = 0;              // standing time t after mixing, s
  std::size_t clump_size = 10;
  double clump_gap = 0;         // m: particles this close count as touching when clumps and flocs grow
  // Which pairs get a parallel bond (bond_placement.hpp): the default, every pair of free
  // particles; every pair not inside one clump; or only pairs of flocculated particles (Fig. 4.2 b),
  // N_f of them in flocs of floc_size.
  enum class BondPlacement { free_pairs, across_clumps, flocculated } bond_placement = BondPlacement::free_pairs;
  std::size_t floc_size = 10;
};

struct DemSpec {
  double safety_factor = 0.2;  // of the critical step sqrt(m_min / k_max)
  double skin = 0;             // neighbour skin, m; 0: a tenth of the largest diameter
  double damping = 0;          // Cundall's local damping coefficient (0: none)
  bool per_pair = false;       // combine: per_pair (every pair given) or series_min
  std::vector<WallSpec> walls;
  std::vector<ContactPairSpec> contacts;
  std::vector<ClumpSpec> clumps;
  PluginUse clump_law;  // the rigid-link plugin the clumps name (dem.clumps.law)
  StandingTimeSpec standing_time;
};

struct ProbeSpec {
  std::string type;
  std::string name;
  SourceLocation where;
  std::map<std::string, SourceLocation> key_where;  // where each given key is written, for its errors
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> words;
  std::map<std::string, std::vector<double>> lists;
  std::map<std::string, std::vector<std::string>> word_lists;  // e.g. fields: [tau_f_star, eta_t]
  // The probe's mapping as written, for reading its values with their units ("0.5 s").
  YAML::Node node;
  std::string key_path;  // probes.N
};

// Backward-Euler viscous solve (sph.viscosity: implicit): conjugate gradients with a Jacobi
// preconditioner, stopped at |r| <= tolerance |b|; Picard iterations re-evaluate the laws at the new
// velocities (1: viscosity lagged from the corrector), stopped early when the velocity changes by
// less than picard_tolerance, relative.
struct ImplicitViscositySpec {
  double tolerance = 1e-6;
  int max_iterations = 2000;
  int picard_iterations = 1;
  double picard_tolerance = 1e-3;
  Preconditioner preconditioner = Preconditioner::incomplete_cholesky;
  // A run whose linear solve stays unconverged for this many steps in a row stops (exit 3).
  int max_unconverged_steps = 10;
};

// Implicit pressure (sph.pressure: implicit): the pressure at the end of the step from the
// linearised equation of state, one conjugate-gradient solve per step to |r| <= tolerance |b|.
// 1e-4: the still column's and the dam break's errors and the quick L-flow's front within 1 % of
// 1e-6's, in 0.4-0.6 times the iterations (docs/scenes.md).
struct ImplicitPressureSpec {
  double tolerance = 1e-4;
  int max_iterations = 2000;
  int max_unconverged_steps = 10;
};

enum class PressureSolver { weakly_compressible, implicit };

struct SphSpec {
  double spacing = 0;
  double smoothing_ratio = 1.3;
  double sound_speed = 0;
  double artificial_viscosity = 0.1;
  // delta of the density-diffusion term in the continuity equation (0: none; Molteni & Colagrossi
  // 2009, less the hydrostatic density difference, Fourtakas et al. 2019).
  double density_diffusion = 0;
  double cfl = 0.3;
  double max_density_error = 0.2;
  double skin = 0.25;  // fraction of the support radius (0.25 was fastest on the dam break)
  bool implicit_viscosity = false;
  ImplicitViscositySpec implicit;
  PressureSolver pressure = PressureSolver::weakly_compressible;
  ImplicitPressureSpec implicit_pressure;
};

// A pre-stage (top-level `settle:`, any method that implements it): the particles fall under gravity
// with every wall held at its start position until the mean kinetic energy per particle falls below
// `kinetic_energy` (after having risen above it) or `max_time` has passed; then those whose centre
// lies above `strike_height` (along -gravity) are removed, the clock is reset to 0 and the run
// proper starts: walls move, set-up that needs the packed bed (clumps, bonds) happens then.
struct SettleSpec {
  bool given = false;
  SourceLocation where;
  double kinetic_energy = 0;  // J per particle
  double max_time = 0;        // s
  double damping = 0;         // DEM: Cundall's local damping during the stage only
  bool strike = false;
  double strike_height = 0;  // m, along -gravity from the origin
};

struct TimeSpec {
  double end = 0;
  double dt_max = 0;  // 0: none
  long max_steps = 0;  // 0: none
};

struct OutputSpec {
  double vtk_interval = 0;     // simulated seconds; 0: first and last state only
  double probe_interval = 0;   // simulated seconds; 0: every step
  double checkpoint_interval = 0;  // wall seconds; 0: none
  bool vtk = true;
  // DEM: the end state as points.txt ("x y z r" per particle), the input of a following run's
  // points region (a settled bed).
  bool points = false;
};

struct Scene {
  std::string file;  // path of the YAML file
  std::string name;
  std::string description;
  std::string method;
  Domain domain;
  Vec3 gravity{0, 0, 0};
  SphSpec sph;
  DemSpec dem;
  std::vector<MaterialSpec> materials;
  std::vector<BoundarySpec> boundaries;
  std::vector<RegionSpec> regions;
  std::vector<ProbeSpec> probes;
  SettleSpec settle;
  TimeSpec time;
  OutputSpec output;
  std::uint64_t seed = 1;
  bool deterministic = false;
  std::vector<std::string> plugin_paths;
  std::vector<std::string> overridden;  // key paths set with --set: their errors say "--set"
  std::map<std::string, SourceLocation> from_variant;  // key paths the variant set, and where
  std::vector<ResolvedValue> values;
  std::string variant;                  // the `variants:` entry applied, empty if none
  std::string text;  // the YAML after the variant and --set overrides, for checkpoints and summaries

  std::vector<const PluginUse*> plugin_uses() const;
  // Where the scene's values come from, for reading the YAML it keeps (plugin parameters, probes)
  // with errors located as the parser locates them.
  YamlContext yaml_context() const;
};

// |g|, m/s².
inline double gravity_magnitude(const Scene& s) {
  return std::sqrt(s.gravity[0] * s.gravity[0] + s.gravity[1] * s.gravity[1] + s.gravity[2] * s.gravity[2]);
}

// Overrides from the command line: "key.path=value" (value parsed as YAML).
using Overrides = std::vector<std::string>;

// `variant` selects one of the scene's `variants:` (applied before the overrides); empty: none.
Scene parse_scene_file(const std::string& path, const Overrides& overrides = {}, const std::string& variant = "");
Scene parse_scene_text(const std::string& text, const std::string& file_name, const Overrides& overrides = {},
                       const std::string& variant = "");

}  // namespace cf
