#include "methods/sph/sph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "methods/make_method.hpp"
#include "methods/sph/equation_of_state.hpp"
#include "methods/sph/implicit_viscosity.hpp"
#include "methods/sph/integrator.hpp"
#include "methods/sph/law_batches.hpp"
#include "methods/sph/normal_stress.hpp"
#include "methods/sph/pair_pass.hpp"
#include "methods/sph/particles.hpp"
#include "methods/sph/implicit_pressure.hpp"
#include "methods/sph/seeding.hpp"
#include "methods/sph/velocity_gradient.hpp"
#include "neighbors/neighbor_search.hpp"
#include "plugin/registry.hpp"

namespace cf {

namespace {

// The boundaries' groups, with the method's own instance of each boundary law (kept in `laws`).
std::vector<BoundaryGroup> boundary_groups(const RunModel& model, std::vector<std::unique_ptr<BoundaryLaw>>& laws) {
  std::vector<BoundaryGroup> groups;
  for (std::size_t k = 0; k < model.scene().boundaries.size(); ++k) {
    const BoundarySpec& b = model.scene().boundaries[k];
    BoundaryGroup g;
    g.spec = &b;
    if (b.law) {
      const ResolvedPlugin& law = model.law(*b.law);
      laws.push_back(law.info().make_boundary(law.values));
      g.law = laws.back().get();
    }
    g.no_slip = model.no_slip(k);
    groups.push_back(g);
  }
  return groups;
}

// Reference densities per group (materials, then boundaries, which take the first material's).
std::vector<TaitEquationOfState> equations_of_state(const Scene& scene) {
  std::vector<TaitEquationOfState> eos;
  for (const auto& m : scene.materials) eos.emplace_back(scene.sph.sound_speed, m.density);
  for (std::size_t b = 0; b < scene.boundaries.size(); ++b) eos.emplace_back(scene.sph.sound_speed, scene.materials[0].density);
  return eos;
}

// Morris et al. 1997: the density of a weakly compressible fluid stays within delta of
// rho0 if c0^2 >= max(g L, V^2) / delta; delta = 1 %. L is the depth of the deepest fluid particle
// below the top of the fluid, along gravity (its hydrostatic density error is g L / c0^2), V the
// fastest speed the scene prescribes (initial velocities, wall motions). A softer c0 is warned
// about, not refused: it is a legitimate trade of accuracy for a larger step in a quick run, and a
// density error that actually grows too large still stops the run (sph.max_density_error).
std::optional<std::string> compressibility_warning(const RunModel& model, const double* x, std::size_t n_fluid) {
  const Scene& s = model.scene();
  constexpr double kDelta = 0.01;
  const int dim = s.domain.dim;
  const double g = gravity_magnitude(s);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < n_fluid && g > 0; ++i) {
    double up = 0;
    for (int a = 0; a < dim; ++a) up -= x[i * dim + a] * s.gravity[a] / g;
    lo = std::min(lo, up), hi = std::max(hi, up);
  }
  const double depth = g > 0 && n_fluid > 0 ? hi - lo + 0.5 * s.sph.spacing : 0;
  double v2 = 0;
  auto speed2 = [&](const Vec3& v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; };
  for (const auto& r : s.regions) v2 = std::max(v2, speed2(r.velocity));
  for (const auto& b : s.boundaries)
    for (const auto& v : b.motion.velocity) v2 = std::max(v2, speed2(v));
  const double c0 = s.sph.sound_speed, expected = std::max(g * depth, v2) / (c0 * c0);
  if (expected <= kDelta) return std::nullopt;
  std::string where = "sph.sound_speed";
  for (const auto& v : model.values())
    if (v.path == "sph.sound_speed") where = fmt::format("{} ({})", v.path, v.source);
  return fmt::format("{}: c0 = {:g} m/s is below the Morris et al. criterion c0^2 >= max(g L, V^2) / delta for delta = 1 % "
                     "(g L = {:.3g} m^2/s^2 with L = {:.3g} m, V = {:.3g} m/s: needs c0 >= {:.3g} m/s); expect a density "
                     "error |rho/rho0 - 1| of about {:.2g} % (max(g L, V^2) / c0^2)",
                     where, c0, g * depth, depth, std::sqrt(v2), std::sqrt(std::max(g * depth, v2) / kDelta), 100 * expected);
}

double min_reference_density(const std::vector<TaitEquationOfState>& eos) {
  double r = std::numeric_limits<double>::infinity();
  for (const auto& e : eos) r = std::min(r, e.rho0);
  return r;
}

// Runs of unconverged implicit solves warned about one by one; later ones are only counted.
constexpr std::size_t kMaxUnconvergedWarnings = 20;

template <int D>
class Sph final : public Method {
 public:
  explicit Sph(const RunModel& model);
  void setup(ParticleStore& store) override;
  bool begin_step(ParticleStore& store) override;
  StepStats advance(ParticleStore& store) override;
  void resume(ParticleStore& store) override;
  MethodClock& clock() override { return clock_; }
  void explain(std::ostream& out) const override;
  std::map<std::string, std::size_t> memory_parts() const override;
  std::size_t material_particle_count() const override { return p_.fluid; }
  std::map<std::string, std::size_t> particle_counts() const override {
    return {{"fluid", p_.fluid}, {"boundary", p_.n - p_.fluid}};
  }
  std::map<std::string, std::int64_t> counters() const override { return solver_counters_; }
  void restore_counters(const std::map<std::string, std::int64_t>& saved) override { solver_counters_ = saved; }
  void report(nlohmann::json& summary) const override;
  std::vector<std::string> warnings() const override {
    if (auto w = compressibility_warning(model_, p_.x, p_.fluid)) return {*w};
    return {};
  }

 private:
  void declare(ParticleStore& store);
  void bind(ParticleStore& store);
  void update_fluid_count();
  void build_list();
  StepRates evaluate(bool commit, double dt);
  void viscosity(bool commit, double dt);
  void pressures() { tait_pressures(eos_, p_.group, p_.rho, p_.p, p_.n); }
  StepStats advance_implicit_pressure();
  void count_pressure_solve(const PressureSolveStats& solve, double t, double dt, StepStats& st);
  void viscous_solve_done(const ViscousSolveStats& solve, double t, double dt, StepStats& st);
  void finish_step(const ViscousSolveStats& solve, const PressureSolveStats* pressure, double t, double dt, StepStats& st);
  void check(double dt);
  void restore_last_good();
  void check_overlaps() const;
  void prepare_wall_laws();
  void keep_last_converged(std::size_t fluid_values);
  void restore_last_converged();
  void count_solves(const ViscousSolveStats& solve, double t_end, StepStats& st);

  const RunModel& model_;
  const Scene& scene_;
  CubicSpline kernel_;
  NeighborSearch search_;
  MethodClock clock_;
  double dx_, h_;
  std::vector<TaitEquationOfState> eos_;  // per group
  std::vector<std::unique_ptr<BoundaryLaw>> boundary_laws_;
  std::vector<BoundaryGroup> groups_;
  bool viscous_ = false, needs_normal_stress_ = false;
  bool wall_geometry_ = false;  // boundary particles know their wall's normal and distance
  bool implicit_ = false;       // backward-Euler viscous solve instead of the explicit term
  bool implicit_pressure_ = false;  // the pressure at the step's end, no acoustic limit
  SphParticles<D> p_;
  VelocityGradient<D> velocity_gradient_;
  NormalStress<D> normal_stress_;
  ConstitutiveBatches<D> laws_;
  WallLawBatches<D> wall_laws_;
  PairPass<D> pair_pass_;
  ImplicitViscosity<D> implicit_viscosity_;
  ImplicitPressure<D> pressure_solver_;
  int unconverged_pressure_steps_ = 0;
  bool pressure_unconverged_before_ = false;
  std::size_t pressure_unconverged_runs_ = 0;
  PredictorCorrector<D> integrator_;
  // The implicit solve's unconverged steps in a row, and the state at the start of the first of
  // them: where a run that cannot get its solve to converge stops.
  int unconverged_steps_ = 0;
  // Over the run (a checkpoint carries them): steps with a solve, solves, linear iterations (sum and
  // largest), unconverged steps; and how many runs of unconverged steps were warned about.
  std::map<std::string, std::int64_t> solver_counters_;
  bool unconverged_before_ = false;
  std::size_t unconverged_runs_ = 0;
  struct Converged {
    MethodClock clock;
    std::vector<std::int64_t> id;
    std::vector<double> x, v, rho, visc_acc;
    std::vector<std::vector<double>> law_state;
  } last_converged_;
};

template <int D>
Sph<D>::Sph(const RunModel& model)
    : model_(model),
      scene_(model.scene()),
      kernel_(D, scene_.sph.smoothing_ratio * scene_.sph.spacing),
      search_(scene_.domain, 2 * scene_.sph.smoothing_ratio * scene_.sph.spacing,
              scene_.sph.skin * 2 * scene_.sph.smoothing_ratio * scene_.sph.spacing, NeighborSearch::Pairs::half),
      dx_(scene_.sph.spacing),
      h_(scene_.sph.smoothing_ratio * scene_.sph.spacing),
      eos_(equations_of_state(scene_)),
      groups_(boundary_groups(model, boundary_laws_)),
      velocity_gradient_(scene_.domain, kernel_, groups_),
      normal_stress_(model),
      laws_(model),
      wall_laws_(model, groups_),
      pair_pass_(scene_, kernel_, groups_),
      implicit_viscosity_(scene_, kernel_, groups_),
      pressure_solver_(scene_, kernel_, groups_, eos_),
      integrator_(scene_, groups_, min_reference_density(eos_)) {
  const Scene& scene = scene_;
  for (const auto& m : scene.materials) {
    const ResolvedPlugin& law = model.law(m.law);
    if (law.info().needs_shear_rate || law.constitutive->max_viscosity() > 0) viscous_ = true;
    needs_normal_stress_ |= law.info().needs_normal_stress;
  }
  p_.materials = static_cast<int>(scene.materials.size());
  wall_geometry_ = !scene.boundaries.empty() && (viscous_ || wall_laws_.any());
  implicit_ = viscous_ && scene.sph.implicit_viscosity;
  implicit_pressure_ = scene.sph.pressure == PressureSolver::implicit;
}

template <int D>
void Sph<D>::declare(ParticleStore& s) {
  auto f = [&](const std::string& name, int comps, bool out, bool restart, FieldType t = FieldType::f64) {
    s.declare({name, t, comps, out, restart, "sph"});
  };
  f("position", D, true, true);
  f("velocity", D, true, true);
  f("density", 1, true, true);
  f("pressure", 1, true, false);
  f("mass", 1, false, true);
  f("group", 1, true, true, FieldType::i32);
  // Predictor–corrector: the state at the start of the step, and the rates.
  f("position_n", D, false, false);
  f("velocity_n", D, false, false);
  f("density_n", 1, false, false);
  f("acceleration", D, false, false);
  f("density_rate", 1, false, false);
  f("pressure_over_density2", 1, false, false);
  // Where the neighbour list was built: a resumed run rebuilds the very same list from it, so a
  // checkpoint can be taken at any step.
  f("position_at_build", D, false, true);
  if (viscous_) {
    // Every viscous law reports γ̇ with μ_app (also a Newtonian one, whose μ does not need it).
    f("shear_rate", 1, true, false);
    f("mu_app", 1, true, false);
    f("yielded", 1, true, false, FieldType::u8);
  }
  if (needs_normal_stress_) f("normal_stress", 1, true, false);
  // The predictor of the next step applies it: a resumed run needs it to continue bit for bit.
  if (implicit_) f("viscous_acceleration", D, false, true);
  if (wall_geometry_) {
    f("wall_normal", D, false, true);
    f("wall_distance", 1, false, true);
  }
  laws_.declare(s);
}

template <int D>
void Sph<D>::bind(ParticleStore& s) {
  p_.x = s.f64("position"), p_.v = s.f64("velocity"), p_.rho = s.f64("density"), p_.p = s.f64("pressure");
  p_.m = s.f64("mass"), p_.xn = s.f64("position_n"), p_.vn = s.f64("velocity_n"), p_.rhon = s.f64("density_n");
  p_.acc = s.f64("acceleration"), p_.drho = s.f64("density_rate");
  p_.p_rho2 = s.f64("pressure_over_density2");
  p_.x_build = s.f64("position_at_build");
  p_.group = s.i32("group"), p_.id = s.ids();
  if (viscous_) p_.gamma = s.f64("shear_rate"), p_.mu = s.f64("mu_app"), p_.yielded = s.u8("yielded");
  if (needs_normal_stress_) p_.sigma_n = s.f64("normal_stress");
  if (wall_geometry_) p_.normal = s.f64("wall_normal"), p_.wall_dist = s.f64("wall_distance");
  if (implicit_) p_.visc_acc = s.f64("viscous_acceleration");
  laws_.bind(s);
}

template <int D>
void Sph<D>::update_fluid_count() {
  p_.fluid = 0;
  for (std::size_t i = 0; i < p_.n; ++i)
    if (p_.group[i] < p_.materials) p_.fluid = i + 1;
  laws_.update_spans(p_);
}

template <int D>
void Sph<D>::setup(ParticleStore& store) {
  declare(store);
  const std::vector<SphSeed> seeds = seed_sph_particles(scene_, D, dx_, h_);
  p_.n = seeds.size();
  store.resize(p_.n);
  bind(store);
  const double g = gravity_magnitude(scene_);
  // Hydrostatic start: depth below each region's free surface, along gravity.
  std::vector<double> surface(scene_.regions.size(), std::numeric_limits<double>::infinity());
  auto along_g = [&](const Vec3& x) {
    double s = 0;
    for (int a = 0; a < D; ++a) s += x[a] * (g > 0 ? scene_.gravity[a] / g : 0);
    return s;
  };
  for (const auto& sd : seeds) surface[sd.region] = std::min(surface[sd.region], along_g(sd.x) - 0.5 * dx_);
  const double volume = std::pow(dx_, D);
  for (std::size_t i = 0; i < p_.n; ++i) {
    const SphSeed& sd = seeds[i];
    for (int a = 0; a < D; ++a) p_.x[i * D + a] = sd.x[a], p_.v[i * D + a] = sd.v[a];
    p_.group[i] = sd.group;
    const TaitEquationOfState& eos = eos_[sd.group];
    p_.m[i] = eos.rho0 * volume;
    p_.rho[i] = eos.rho0;
    if (scene_.regions[sd.region].hydrostatic) p_.rho[i] = eos.density(eos.rho0 * g * (along_g(sd.x) - surface[sd.region]));
    if (p_.normal) {
      for (int a = 0; a < D; ++a) p_.normal[i * D + a] = sd.n[a];
      p_.wall_dist[i] = sd.wall_distance;
    }
  }
  auto order = search_.sorted_order(p_.x, p_.n, p_.group);
  store.reorder(order);
  bind(store);
  update_fluid_count();
  if (p_.fluid == 0) throw InputError(SourceLocation{scene_.file, 0, 0, "regions"}, "the scene has no fluid particles");
  laws_.init_state();
  build_list();
  {
    // Boundary particles within the kernel support of a column that starts hydrostatic start at
    // the pressure of their own depth below that column's surface: the wall then carries the
    // column from the first step instead of being pressed in (which costs a transient of several
    // per cent of rho0 g H in the pressure). Walls out of the column's reach start at rho0.
    std::vector<double> column_surface(p_.n, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p_.fluid; ++i) {
      const SphSeed& sd = seeds[order[i]];
      if (!scene_.regions[sd.region].hydrostatic) continue;
      for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it)
        if (*it >= p_.fluid) column_surface[*it] = std::min(column_surface[*it], surface[sd.region]);
    }
    for (std::size_t j = p_.fluid; j < p_.n; ++j) {
      if (!std::isfinite(column_surface[j])) continue;
      const double depth = along_g({p_.x[j * D], p_.x[j * D + 1], D == 3 ? p_.x[j * D + 2] : 0}) - column_surface[j];
      const TaitEquationOfState& eos = eos_[p_.group[j]];
      if (depth > 0) p_.rho[j] = eos.density(eos.rho0 * g * depth);
    }
  }
  check_overlaps();
  prepare_wall_laws();
  pressures();
}

// Two particles closer than half a spacing: regions overlap (a fluid region reaching into a wall).
template <int D>
void Sph<D>::check_overlaps() const {
  const int nm = p_.materials;
  for (std::size_t i = 0; i < p_.n; ++i)
    for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it) {
      double d[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) d[a] = p_.x[i * D + a] - p_.x[*it * D + a];
      scene_.domain.min_image(d);
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < 0.25 * dx_ * dx_) {
        auto region_of = [&](std::int32_t grp) {
          for (const auto& reg : scene_.regions)
            if ((grp < nm && reg.material == grp) || (grp >= nm && reg.boundary == grp - nm)) return reg.name;
          return std::string("?");
        };
        throw InputError(SourceLocation{scene_.file, 0, 0, "regions"},
                         fmt::format("regions overlap: particles of '{}' and '{}' closer than half a spacing at [{:g}, {:g}]",
                                     region_of(p_.group[i]), region_of(p_.group[*it]), p_.x[i * D], p_.x[i * D + 1]));
      }
    }
}

template <int D>
void Sph<D>::prepare_wall_laws() {
  const int nm = p_.materials;
  const double g = gravity_magnitude(scene_);
  BoundaryContext ctx;
  ctx.dim = D;
  ctx.spacing = dx_;
  ctx.smoothing_length = h_;
  ctx.gravity = g;
  auto height = [&](std::size_t i) {
    double s = 0;
    for (int a = 0; a < D; ++a) s += p_.x[i * D + a] * (g > 0 ? scene_.gravity[a] / g : 0);
    return -s;
  };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < p_.fluid; ++i) lo = std::min(lo, height(i)), hi = std::max(hi, height(i));
  ctx.fluid_height = hi - lo + dx_;
  ctx.fluid_density = std::numeric_limits<double>::infinity();
  for (int m = 0; m < nm; ++m) ctx.fluid_density = std::min(ctx.fluid_density, eos_[m].rho0);
  // Implicit pressure has no acoustic limit: the force limit under gravity alone bounds its step.
  ctx.max_time_step = implicit_pressure_ ? (g > 0 ? scene_.sph.cfl * std::sqrt(h_ / g) : std::numeric_limits<double>::infinity())
                                 : scene_.sph.cfl * h_ / scene_.sph.sound_speed;
  if (scene_.time.dt_max > 0) ctx.max_time_step = std::min(ctx.max_time_step, scene_.time.dt_max);
  ctx.explicit_viscosity = viscous_ && !implicit_;
  ctx.implicit_traction = implicit_;
  wall_laws_.prepare(ctx, search_.radius(), implicit_);
  // A per-particle wall law measures the distance to the wall surface from the wall particles'
  // normals, which only walls: regions provide.
  for (std::size_t j = p_.fluid; j < p_.n; ++j) {
    const BoundaryGroup& grp = groups_[p_.group[j] - nm];
    if (!grp.per_particle) continue;
    double n2 = 0;
    for (int a = 0; a < D; ++a) n2 += p_.normal[j * D + a] * p_.normal[j * D + a];
    if (n2 == 0)
      throw InputError(grp.spec->law->where,
                       fmt::format("boundary '{}': law '{}' needs the wall's surface, which a walls: region gives (min, max, "
                                   "sides); its particle at [{:g}, {:g}] comes from a region without one",
                                   grp.spec->name, grp.spec->law->name, p_.x[j * D], p_.x[j * D + 1]));
  }
}

template <int D>
bool Sph<D>::begin_step(ParticleStore& store) {
  if (!search_.needs_rebuild(p_.x, p_.n)) return false;
  auto order = search_.sorted_order(p_.x, p_.n, p_.group);
  store.reorder(order);
  bind(store);
  build_list();
  return true;
}

template <int D>
void Sph<D>::build_list() {
  std::copy(p_.x, p_.x + p_.n * D, p_.x_build);
  search_.build(p_.x_build, p_.n, p_.fluid);
}

template <int D>
void Sph<D>::resume(ParticleStore& store) {
  p_.n = store.size();
  bind(store);
  update_fluid_count();
  search_.build(p_.x_build, p_.n, p_.fluid);
  pressures();
}

// γ̇, σ_n and μ_app at the current velocities (commit: the laws advance their state by dt).
template <int D>
void Sph<D>::viscosity(bool commit, double dt) {
  velocity_gradient_.shear_rates(p_, search_);
  if (p_.sigma_n) normal_stress_.compute(p_);
  laws_.evaluate(p_, commit, dt);
}

template <int D>
StepRates Sph<D>::evaluate(bool commit, double dt) {
  // The predictor's state is the step's start, whose pressures the previous step left current.
  if (commit) pressures();
  // Implicit viscosity needs μ only for the corrector's solve; the predictor applies the last
  // solve's viscous acceleration instead.
  if (viscous_ && (commit || !implicit_)) viscosity(commit, dt);
  StepRates rates;
  // The corrector's pair pass also gives the implicit viscous operator its pair weights.
  ViscousWeights weights;
  if (implicit_ && commit) weights = implicit_viscosity_.weights(p_, search_, dt);
  rates.max_vterm = pair_pass_.run(p_, search_, viscous_ && !implicit_, implicit_ && commit ? &weights : nullptr);
  if (wall_laws_.any()) wall_laws_.apply(p_, search_, commit);
  if (implicit_ && !commit)
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < p_.fluid * D; ++i) p_.acc[i] += p_.visc_acc[i];
  double max_acc2 = 0, max_mu = 0;
#pragma omp parallel for schedule(static) reduction(max : max_acc2, max_mu)
  for (std::size_t i = 0; i < p_.fluid; ++i) {
    double a2 = 0;
    for (int a = 0; a < D; ++a) a2 += p_.acc[i * D + a] * p_.acc[i * D + a];
    max_acc2 = std::max(max_acc2, a2);
    if (p_.mu) max_mu = std::max(max_mu, p_.mu[i]);
  }
  rates.max_accel = std::sqrt(max_acc2);
  rates.max_mu = max_mu;
  return rates;
}

template <int D>
std::map<std::string, std::size_t> Sph<D>::memory_parts() const {
  return {{"neighbour list", search_.allocated_bytes()},
          {"pair sums", velocity_gradient_.bytes() + pair_pass_.bytes() + normal_stress_.bytes()},
          {"law batches", laws_.bytes() + wall_laws_.bytes()},
          {"implicit solves", (implicit_ ? implicit_viscosity_.bytes() : 0) + (implicit_pressure_ ? pressure_solver_.bytes() : 0)}};
}

template <int D>
StepStats Sph<D>::advance(ParticleStore&) {
  if (implicit_pressure_) return advance_implicit_pressure();
  const double t = clock_.time;
  integrator_.begin(p_);
  laws_.back_up();
  const StepRates r = evaluate(false, 0);
  StepStats st = integrator_.step_size(r, t, clock_.step, viscous_ && !implicit_);
  const double dt = st.dt, half = 0.5 * dt;

  integrator_.predict(p_, half);
  integrator_.move_boundaries(p_, t, t + half, p_.x, p_.xn);

  // Corrector: rates at the half step (the laws commit their state here, once per step).
  evaluate(true, dt);
  ViscousSolveStats solve;
  if (implicit_) {
    // v* from the other forces, then backward Euler for the viscous part at the half-step
    // geometry and μ; positions by the trapezoid rule, as the explicit corrector does.
    const bool drag = wall_laws_.implicit_drag();
    implicit_viscosity_.correct(p_, search_, dt, drag ? wall_laws_.drag() : nullptr, drag ? wall_laws_.drag_velocity() : nullptr,
                                true, solve, [&] {
                                  velocity_gradient_.shear_rates(p_, search_);
                                  laws_.evaluate(p_, false, dt);
                                });
    integrator_.correct_positions(p_, half);
  } else {
    integrator_.correct(p_, half);
  }
  integrator_.correct_densities(p_, half);
  integrator_.move_boundaries(p_, t, t + dt, p_.x, p_.xn);
  integrator_.wrap_periodic(p_);
  finish_step(solve, nullptr, t, dt, st);
  return st;
}

// The step's end under either solver: the stability check, the pressures of the new densities,
// the solves' bookkeeping (a step that stops the run is not counted), the clock.
template <int D>
void Sph<D>::finish_step(const ViscousSolveStats& solve, const PressureSolveStats* pressure, double t, double dt,
                         StepStats& st) {
  check(dt);
  pressures();
  if (implicit_) viscous_solve_done(solve, t, dt, st);
  if (pressure) count_pressure_solve(*pressure, t, dt, st);
  clock_.time = t + dt;
  clock_.dt = dt;
  ++clock_.step;
}

// A run of unconverged viscous solves that grows too long stops the run, with the state at the
// start of its first step; the others are counted (and the first of each run warned about).
template <int D>
void Sph<D>::viscous_solve_done(const ViscousSolveStats& solve, double t, double dt, StepStats& st) {
  if (solve.converged) {
    unconverged_steps_ = 0;
  } else {
    if (unconverged_steps_ == 0) keep_last_converged(p_.fluid * D);
    if (++unconverged_steps_ >= scene_.sph.implicit.max_unconverged_steps) {
      const MethodClock now{t + dt, dt, clock_.step + 1};
      restore_last_converged();
      throw UnstableError(fmt::format(
          "step {} (t = {:.6g} s): the implicit viscous solve has not reached its tolerance {:g} within {} iterations for "
          "{} steps in a row (sph.implicit.max_unconverged_steps); the state at the start of the first of them (step {}, "
          "t = {:.6g} s) is kept",
          now.step, now.time, scene_.sph.implicit.tolerance, scene_.sph.implicit.max_iterations, unconverged_steps_,
          clock_.step + 1, clock_.time));
    }
  }
  count_solves(solve, t + dt, st);  // a step that stops the run is not counted, as it is not taken
}

// Implicit pressure, semi-implicit Euler: every force at the step's start, the start's pressure
// included, gives the velocity (with implicit viscosity, through its solve); the pressure solve
// replaces the start's pressure by the end's in it and advances the densities; the fluid moves by
// Δt v.
template <int D>
StepStats Sph<D>::advance_implicit_pressure() {
  const double t = clock_.time;
  integrator_.begin(p_);
  laws_.back_up();
  if (viscous_) viscosity(false, 0);
  StepRates r;
  r.max_vterm = pair_pass_.run(p_, search_, viscous_ && !implicit_);
  if (wall_laws_.any()) wall_laws_.apply(p_, search_, true);
  // The force limit counts the start's pressure too: without it the L-flow of No.5 (quick) ran to
  // 246 mm against WCSPH's 122 (117 with it), its steps twice as long.
  pressure_solver_.begin_step(p_, search_);
  double max_acc2 = 0, max_v2 = 0, max_mu = 0;
#pragma omp parallel for schedule(static) reduction(max : max_acc2, max_v2, max_mu)
  for (std::size_t i = 0; i < p_.fluid; ++i) {
    double a2 = 0, v2 = 0;
    for (int a = 0; a < D; ++a) a2 += p_.acc[i * D + a] * p_.acc[i * D + a], v2 += p_.v[i * D + a] * p_.v[i * D + a];
    max_acc2 = std::max(max_acc2, a2), max_v2 = std::max(max_v2, v2);
    if (p_.mu) max_mu = std::max(max_mu, p_.mu[i]);
  }
  r.max_accel = std::sqrt(max_acc2), r.max_mu = max_mu;
  r.max_speed = std::max(std::sqrt(max_v2), integrator_.max_wall_speed());
  StepStats st = integrator_.step_size(r, t, clock_.step, viscous_ && !implicit_, false);
  const double dt = st.dt;
  if (viscous_) laws_.evaluate(p_, true, dt);  // the laws' state advances once per step

  ViscousSolveStats solve;
  if (implicit_) {
    const bool drag = wall_laws_.implicit_drag();
    implicit_viscosity_.correct(p_, search_, dt, drag ? wall_laws_.drag() : nullptr, drag ? wall_laws_.drag_velocity() : nullptr,
                                false, solve, [&] {
                                  velocity_gradient_.shear_rates(p_, search_);
                                  laws_.evaluate(p_, false, dt);
                                });
  } else {
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < p_.fluid * D; ++q) p_.v[q] = p_.vn[q] + dt * p_.acc[q];
  }
  integrator_.step_velocities(p_, t, t + dt);
  const PressureSolveStats pressure = pressure_solver_.project(p_, search_, dt);
  integrator_.advance_positions(p_, dt);
  integrator_.move_boundaries(p_, t, t + dt, p_.x, p_.xn);
  integrator_.wrap_periodic(p_);
  finish_step(solve, &pressure, t, dt, st);
  return st;
}

template <int D>
void Sph<D>::count_pressure_solve(const PressureSolveStats& solve, double t, double dt, StepStats& st) {
  const ImplicitPressureSpec& ps = scene_.sph.implicit_pressure;
  if (solve.converged) {
    unconverged_pressure_steps_ = 0;
  } else if (++unconverged_pressure_steps_ >= ps.max_unconverged_steps) {
    restore_last_good();
    throw UnstableError(fmt::format("step {} (t = {:.6g} s): the implicit pressure solve has not reached its tolerance {:g} "
                                    "within {} iterations for {} steps in a row (sph.implicit_pressure.max_unconverged_steps); the "
                                    "state of the step before is kept",
                                    clock_.step + 1, t + dt, ps.tolerance, ps.max_iterations, unconverged_pressure_steps_));
  }
  auto& c = solver_counters_;
  c["pressure_steps"] += 1;
  c["pressure_iterations"] += solve.iterations;
  c["pressure_iterations_max"] = std::max<std::int64_t>(c["pressure_iterations_max"], solve.iterations);
  c["pressure_unconverged_steps"] += !solve.converged;
  c["pressure_rows"] += static_cast<std::int64_t>(solve.rows);
  if (!solve.converged && !pressure_unconverged_before_ && ++pressure_unconverged_runs_ <= kMaxUnconvergedWarnings) {
    std::string w = fmt::format("step {} (t = {:.6g} s): the implicit pressure solve did not reach its tolerance {:g} within {} "
                                "iterations (it went on with the last iterate; {} such steps in a row stop the run)",
                                clock_.step + 1, t + dt, ps.tolerance, ps.max_iterations, ps.max_unconverged_steps);
    if (pressure_unconverged_runs_ == kMaxUnconvergedWarnings)
      w += "; later ones are counted in implicit_pressure.unconverged_steps only";
    st.warnings.push_back(std::move(w));
  }
  pressure_unconverged_before_ = !solve.converged;
}

template <int D>
void Sph<D>::count_solves(const ViscousSolveStats& solve, double t_end, StepStats& st) {
  auto& c = solver_counters_;
  c["steps"] += 1;
  c["linear_solves"] += solve.solves;
  c["linear_iterations"] += solve.iterations;
  c["linear_iterations_max"] = std::max<std::int64_t>(c["linear_iterations_max"], solve.iterations_max);
  c["unconverged_steps"] += !solve.converged;
  // The first step of each run of unconverged solves is a warning; the run stops when the run of
  // them grows too long.
  if (!solve.converged && !unconverged_before_ && ++unconverged_runs_ <= kMaxUnconvergedWarnings) {
    const ImplicitViscositySpec& iv = scene_.sph.implicit;
    std::string w = fmt::format("step {} (t = {:.6g} s): the implicit viscous solve did not reach its tolerance {:g} within {} "
                                "iterations (it went on with the last iterate; {} such steps in a row stop the run)",
                                clock_.step + 1, t_end, iv.tolerance, iv.max_iterations, iv.max_unconverged_steps);
    if (unconverged_runs_ == kMaxUnconvergedWarnings) w += "; later ones are counted in implicit_viscosity.unconverged_steps only";
    st.warnings.push_back(std::move(w));
  }
  unconverged_before_ = !solve.converged;
}

template <int D>
void Sph<D>::report(nlohmann::json& summary) const {
  const auto& c = solver_counters_;
  if (implicit_pressure_ && c.count("pressure_steps")) {
    const ImplicitPressureSpec& ps = scene_.sph.implicit_pressure;
    const double steps = double(c.at("pressure_steps"));
    summary["implicit_pressure"] = {
        {"method", "linearised equation of state at the step's end, matrix-free conjugate gradients, Jacobi preconditioner"},
        {"tolerance", ps.tolerance},
        {"max_iterations", ps.max_iterations},
        {"max_unconverged_steps", ps.max_unconverged_steps},
        {"steps", c.at("pressure_steps")},
        {"iterations_mean", double(c.at("pressure_iterations")) / steps},
        {"iterations_max", c.at("pressure_iterations_max")},
        {"rows_mean", double(c.at("pressure_rows")) / steps},
        {"unconverged_steps", c.at("pressure_unconverged_steps")}};
  }
  if (!c.count("steps")) return;
  const ImplicitViscositySpec& iv = scene_.sph.implicit;
  const double solves = double(c.at("linear_solves"));
  summary["implicit_viscosity"] = {{"method", fmt::format("backward Euler, conjugate gradients, {} preconditioner",
                                                          to_string(iv.preconditioner))},
                                   {"preconditioner", to_string(iv.preconditioner)},
                                   {"max_unconverged_steps", iv.max_unconverged_steps},
                                   {"tolerance", iv.tolerance},
                                   {"max_iterations", iv.max_iterations},
                                   {"picard_iterations", iv.picard_iterations},
                                   {"picard_tolerance", iv.picard_tolerance},
                                   {"steps", c.at("steps")},
                                   {"linear_solves", c.at("linear_solves")},
                                   {"linear_iterations_mean", double(c.at("linear_iterations")) / solves},
                                   {"linear_iterations_max", c.at("linear_iterations_max")},
                                   {"picard_iterations_mean", solves / double(c.at("steps"))},
                                   {"unconverged_steps", c.at("unconverged_steps")}};
}

// The state at the start of this step (x_n, v_n, ρ_n, the laws' back-up, the last solve's viscous
// acceleration), with the particles' ids: the list may reorder them before it is put back.
template <int D>
void Sph<D>::keep_last_converged(std::size_t fluid_values) {
  Converged& c = last_converged_;
  c.clock = clock_;
  c.id.assign(p_.id, p_.id + p_.n);
  c.x.assign(p_.xn, p_.xn + p_.n * D);
  c.v.assign(p_.vn, p_.vn + p_.n * D);
  c.rho.assign(p_.rhon, p_.rhon + p_.n);
  const auto& acc = implicit_viscosity_.start_viscous_acceleration();
  c.visc_acc.assign(acc.begin(), acc.begin() + fluid_values);
  c.law_state = laws_.start_state();
}

template <int D>
void Sph<D>::restore_last_converged() {
  const Converged& c = last_converged_;
  std::vector<std::size_t> index_of_id(p_.n), now(p_.n);
  for (std::size_t i = 0; i < p_.n; ++i) index_of_id[p_.id[i]] = i;
  for (std::size_t k = 0; k < p_.n; ++k) now[k] = index_of_id[c.id[k]];
  for (std::size_t k = 0; k < p_.n; ++k) {
    const std::size_t i = now[k];
    for (int a = 0; a < D; ++a) p_.x[i * D + a] = c.x[k * D + a], p_.v[i * D + a] = c.v[k * D + a];
    p_.rho[i] = c.rho[k];
    if (k < p_.fluid)
      for (int a = 0; a < D; ++a) p_.visc_acc[i * D + a] = c.visc_acc[k * D + a];
  }
  laws_.restore_from(c.law_state, now);
  clock_ = c.clock;
  pressures();
}

template <int D>
void Sph<D>::restore_last_good() {
  integrator_.restore(p_);
  laws_.restore();
  pressures();
}

template <int D>
void Sph<D>::check(double dt) {
  const double limit = scene_.sph.max_density_error;
  auto bad = [&](std::size_t i) {
    for (int a = 0; a < D; ++a)
      if (!std::isfinite(p_.x[i * D + a]) || !std::isfinite(p_.v[i * D + a])) return true;
    if (!std::isfinite(p_.rho[i])) return true;
    return i < p_.fluid && (std::abs(p_.rho[i] / eos_[p_.group[i]].rho0 - 1) > limit || !scene_.domain.inside(p_.x + i * D));
  };
  std::size_t first = p_.n;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::size_t i = 0; i < p_.n; ++i)
    if (bad(i)) first = std::min(first, i);
  if (first == p_.n) return;
  const std::size_t i = first;
  std::string what;
  double value = 0;
  for (int a = 0; a < D && what.empty(); ++a) {
    if (!std::isfinite(p_.x[i * D + a])) what = fmt::format("position[{}]", a), value = p_.x[i * D + a];
    else if (!std::isfinite(p_.v[i * D + a])) what = fmt::format("velocity[{}]", a), value = p_.v[i * D + a];
  }
  const double rho0 = eos_[p_.group[i]].rho0;
  if (what.empty() && !std::isfinite(p_.rho[i])) what = "density", value = p_.rho[i];
  if (what.empty() && std::abs(p_.rho[i] / rho0 - 1) > limit)
    what = fmt::format("density error rho/rho0 - 1 (limit {:g})", limit), value = p_.rho[i] / rho0 - 1;
  if (what.empty()) what = "a position outside the domain: coordinate", value = p_.x[i * D + D - 1];
  const bool fluid = i < p_.fluid;
  const std::int64_t pid = p_.id[i];
  restore_last_good();
  throw UnstableError(fmt::format("step {} (t = {:.6g} s, dt = {:.3g} s): particle {} ({}) has {} = {:g}; the state of "
                                  "the step before is kept",
                                  clock_.step + 1, clock_.time + dt, dt, pid, fluid ? "fluid" : "boundary", what, value));
}

template <int D>
void Sph<D>::explain(std::ostream& out) const {
  const double c0 = scene_.sph.sound_speed;
  out << fmt::format("method: sph, {}D, {} particles ({} fluid, {} boundary)\n", D, p_.n, p_.fluid, p_.n - p_.fluid);
  out << fmt::format("  spacing {:g} m, H = {:g} m, support {:g} m, neighbour skin {:g} m\n", dx_, h_, 2 * h_,
                     search_.radius() - 2 * h_);
  double hmax = 0;
  for (std::size_t i = 0; i < p_.fluid; ++i) hmax = std::max(hmax, p_.x[i * D + D - 1]);
  const double g = gravity_magnitude(scene_);
  double lo = hmax;
  for (std::size_t i = 0; i < p_.fluid; ++i) lo = std::min(lo, p_.x[i * D + D - 1]);
  const double height = hmax - lo + dx_;
  out << fmt::format("  sound speed c0 = {:g} m/s; expected density variation g L / c0^2 = {:.3g} (L = {:g} m)\n", c0,
                     g * height / (c0 * c0), height);
  if (implicit_pressure_)
    out << fmt::format("  pressure: implicit (at the step's end, conjugate gradients to {:g}); no acoustic step limit\n",
                       scene_.sph.implicit_pressure.tolerance);
  out << fmt::format("  viscous pass: {}; normal stress: {}; wall laws: {}\n", viscous_ ? "yes" : "no (inviscid)",
                     needs_normal_stress_ ? (normal_stress_.any_hydrostatic() ? "yes (hydrostatic where asked)" : "yes, max(p, 0)")
                                          : "no",
                     wall_laws_.any() ? "yes" : "no");
}

}  // namespace

std::unique_ptr<Method> make_sph(const RunModel& model) { return make_for_dimension<Sph>(model); }

}  // namespace cf
