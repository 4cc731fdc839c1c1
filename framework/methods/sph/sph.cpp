#include "methods/sph/sph.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "core/errors.hpp"
#include "core/pair_slabs.hpp"
#include "geometry/fill.hpp"
#include "methods/make_method.hpp"
#include "neighbors/neighbor_search.hpp"
#include "plugin/registry.hpp"

namespace cf {

CubicSpline::CubicSpline(int dim, double H) : h(H) {
  alpha = dim == 2 ? 10.0 / (7.0 * M_PI * H * H) : 1.0 / (M_PI * H * H * H);
}

double CubicSpline::w(double r) const {
  const double q = r / h;
  if (q < 1) return alpha * (1 - 1.5 * q * q + 0.75 * q * q * q);
  if (q < 2) return alpha * 0.25 * (2 - q) * (2 - q) * (2 - q);
  return 0;
}

double CubicSpline::dw_dr(double r) const {
  const double q = r / h;
  if (q < 1) return alpha * (-3 * q + 2.25 * q * q) / h;
  if (q < 2) return -alpha * 0.75 * (2 - q) * (2 - q) / h;
  return 0;
}

namespace {

constexpr double kTaitGamma = 7;  // pressures() expands the power by hand
constexpr std::size_t kBlock = 512;  // particles per plugin batch
// Cap of the no-slip mirror factor 1 + d_B/d_A: within the kernel support of a lattice next to its
// wall it stays ≤ 4 for H/Δx ≤ 1.5 (the default is 1.3), so the mirror is exact there; the cap only bounds it for particles that come
// closer to the wall. (Morris et al. used 1.5, which makes the wall first-order accurate.)
constexpr double kNoSlipCap = 4;

struct MaterialSpan {
  std::size_t begin = 0, end = 0;
};

struct BoundaryGroup {
  const BoundarySpec* spec = nullptr;
  BoundaryLaw* law = nullptr;
  bool per_particle = false;  // the law takes BoundaryParticleBatch (wall-adjacent fluid particles)
  double range = 0;
};

template <int D>
class Sph final : public Method {
 public:
  explicit Sph(Scene& scene);
  void setup(ParticleStore& store) override;
  bool prepare(ParticleStore& store) override;
  StepStats advance(ParticleStore& store) override;
  void resume(ParticleStore& store) override;
  MethodClock& clock() override { return clock_; }
  void explain(std::ostream& out) const override;
  std::size_t auxiliary_bytes() const override;
  std::size_t fluid_count() const override { return n_fluid_; }

 private:
  void declare(ParticleStore& store);
  void bind(ParticleStore& store);
  void update_spans(const ParticleStore& store);
  void build_list();
  struct Rates {
    double max_accel = 0, max_vterm = 0, max_mu = 0;
  };
  Rates evaluate(ParticleStore& store, bool commit, double dt);
  template <bool Periodic, bool Viscous>
  double pair_pass();
  void shear_rates();
  double no_slip_factor(std::size_t j, const double* d) const;
  void laws(bool commit, double dt);
  void viscous_solve(double dt, StepStats& st);
  void assemble_viscous_matrix(double dt);
  void apply_viscous_matrix(const double* x, double* y) const;
  int conjugate_gradients(const double* b, double* x, bool& converged);
  void component_dots(const double* a, const double* b, double* out);
  void normal_stresses();
  std::size_t column_of(const double* x) const;
  void boundary_forces(bool corrector);
  void pressures();
  void check(ParticleStore& store, double dt);
  void restore_last_good();
  void move_boundaries(double t0, double t1, double* x, const double* x_start);

  Scene& scene_;
  CubicSpline kernel_;
  NeighborSearch search_;
  PairSlabs slabs_;
  MethodClock clock_;
  double dx_, h_, c0_;
  std::size_t n_ = 0, n_fluid_ = 0;
  std::vector<double> rho0_;  // per group (materials, then boundaries)
  std::vector<double> tait_b_;
  double rho0_min_ = 0;  // for the viscous step limit
  std::vector<MaterialSpan> spans_;  // per material
  std::vector<BoundaryGroup> groups_;
  bool viscous_ = false, needs_normal_stress_ = false, any_boundary_law_ = false;
  bool wall_geometry_ = false;  // boundary particles know their wall's normal and distance
  bool implicit_ = false;        // backward-Euler viscous solve instead of the explicit term
  std::vector<std::vector<std::string>> law_fields_;  // per material: store names of its state
  // Hydrostatic sigma_n (materials that ask for it): the up axis, columns of width 2H across it.
  std::vector<char> hydrostatic_;  // per material
  bool any_hydrostatic_ = false;
  int up_ = D - 1;
  double up_sign_ = 1, g_ = 0;
  int columns_[2] = {1, 1};
  std::vector<double> column_top_;

  // Field pointers, rebound after every reorder.
  double *x_, *v_, *rho_, *p_, *m_, *xn_, *vn_, *rhon_, *acc_, *drho_;
  double* p_rho2_;
  double* x_build_;
  double *gamma_ = nullptr, *mu_ = nullptr, *sigma_n_ = nullptr, *normal_ = nullptr, *wall_dist_ = nullptr;
  std::uint8_t* yielded_ = nullptr;
  std::int32_t* group_;
  std::int64_t* id_;
  std::vector<std::vector<double*>> state_ptr_;  // per material
  double* visc_acc_ = nullptr;  // implicit: the last solve's viscous acceleration (v − v*)/Δt
  // Law state at the start of the step, put back with x, v and ρ when a step goes unstable.
  std::vector<double> law_state_backup_;

  // Implicit viscosity: (M + Δt L) v = M v* + Δt (wall terms), L the Morris operator as a weighted
  // graph Laplacian over fluid pairs; one matrix for all D components, stored as CSR rows over the
  // fluid particles. pair_w_ is per entry of the half neighbour list.
  std::vector<double> pair_w_, diag_, wall_rhs_, vals_;
  // Implicit viscosity with per-particle wall laws (murata_slip): the corrector turns each law's
  // traction into a drag along the wall, its secant coefficient per unit mass (1/s) per component
  // (the diagonal of f (I − n nᵀ)), and that coefficient times the wall's velocity; both go into
  // the solve, so the stick branch is as stiff as the law makes it.
  std::vector<double> wall_drag_, wall_drag_vel_;
  bool implicit_wall_laws_ = false;
  std::vector<std::uint32_t> row_start_, cols_, row_fill_;
  std::vector<double> vstar_, rhs_, cg_r_, cg_z_, cg_p_, cg_ap_, picard_prev_;
  std::vector<double> dot_partials_;  // per thread and component, reused by every dot product
};

template <int D>
Sph<D>::Sph(Scene& scene)
    : scene_(scene),
      kernel_(D, scene.sph.smoothing_ratio * scene.sph.spacing),
      search_(scene.domain, 2 * scene.sph.smoothing_ratio * scene.sph.spacing,
              scene.sph.skin * 2 * scene.sph.smoothing_ratio * scene.sph.spacing, NeighborSearch::Pairs::half),
      dx_(scene.sph.spacing),
      h_(scene.sph.smoothing_ratio * scene.sph.spacing),
      c0_(scene.sph.sound_speed) {
  for (const auto& m : scene.materials) {
    rho0_.push_back(m.density);
    if (m.law.plugin->info.needs_shear_rate || m.law.constitutive->max_viscosity() > 0) viscous_ = true;
    needs_normal_stress_ |= m.law.plugin->info.needs_normal_stress;
  }
  // Boundary particles take the reference density of the first material.
  for (const auto& b : scene.boundaries) {
    rho0_.push_back(scene.materials[0].density);
    BoundaryGroup g;
    g.spec = &b;
    if (b.law) g.law = b.law->boundary.get(), any_boundary_law_ = true;
    groups_.push_back(g);
  }
  for (double r0 : rho0_) tait_b_.push_back(c0_ * c0_ * r0 / kTaitGamma);
  g_ = std::sqrt(scene.gravity[0] * scene.gravity[0] + scene.gravity[1] * scene.gravity[1] + scene.gravity[2] * scene.gravity[2]);
  for (const auto& m : scene.materials) {
    hydrostatic_.push_back(m.hydrostatic_normal_stress);
    if (!m.hydrostatic_normal_stress) continue;
    any_hydrostatic_ = true;
    if (!m.law.plugin->info.needs_normal_stress)
      throw InputError(m.normal_stress_where, fmt::format("law '{}' of material '{}' uses no normal stress", m.law.name, m.name));
    int axis = -1, nonzero = 0;
    for (int a = 0; a < D; ++a)
      if (scene.gravity[a] != 0) axis = a, ++nonzero;
    if (nonzero != 1)
      throw InputError(m.normal_stress_where, "a hydrostatic normal stress needs gravity along one coordinate axis (it "
                                              "measures depth along it)");
    up_ = axis, up_sign_ = scene.gravity[axis] < 0 ? 1 : -1;
  }
  if (any_hydrostatic_) {
    for (int a = 0, k = 0; a < D; ++a)
      if (a != up_) columns_[k++] = std::max(1, static_cast<int>(std::ceil(scene.domain.length(a) / (2 * h_))));
    column_top_.resize(static_cast<std::size_t>(columns_[0]) * columns_[1]);
  }
  wall_geometry_ = !scene.boundaries.empty() && (viscous_ || any_boundary_law_);
  implicit_ = viscous_ && scene.sph.implicit_viscosity;
  rho0_min_ = *std::min_element(rho0_.begin(), rho0_.end());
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
  law_fields_.assign(scene_.materials.size(), {});
  for (size_t m = 0; m < scene_.materials.size(); ++m) {
    const auto& info = scene_.materials[m].law.plugin->info;
    for (const auto& fs : info.fields) {
      std::string name = info.name + "." + fs.name;
      s.declare({name, FieldType::f64, fs.components, fs.output, fs.restart, info.name});
      law_fields_[m].push_back(name);
    }
  }
}

template <int D>
void Sph<D>::bind(ParticleStore& s) {
  x_ = s.f64("position"), v_ = s.f64("velocity"), rho_ = s.f64("density"), p_ = s.f64("pressure");
  m_ = s.f64("mass"), xn_ = s.f64("position_n"), vn_ = s.f64("velocity_n"), rhon_ = s.f64("density_n");
  acc_ = s.f64("acceleration"), drho_ = s.f64("density_rate");
  p_rho2_ = s.f64("pressure_over_density2");
  x_build_ = s.f64("position_at_build");
  group_ = s.i32("group"), id_ = s.ids();
  if (viscous_) gamma_ = s.f64("shear_rate"), mu_ = s.f64("mu_app"), yielded_ = s.u8("yielded");
  if (needs_normal_stress_) sigma_n_ = s.f64("normal_stress");
  if (wall_geometry_) normal_ = s.f64("wall_normal"), wall_dist_ = s.f64("wall_distance");
  if (implicit_) visc_acc_ = s.f64("viscous_acceleration");
  state_ptr_.assign(scene_.materials.size(), {});
  for (size_t m = 0; m < law_fields_.size(); ++m)
    for (const auto& name : law_fields_[m]) state_ptr_[m].push_back(s.f64(name));
}

template <int D>
void Sph<D>::update_spans(const ParticleStore&) {
  const int nm = static_cast<int>(scene_.materials.size());
  spans_.assign(nm, {});
  n_fluid_ = 0;
  // Particles are sorted by group: the fluid of material 0, of material 1, ..., then boundaries.
  for (std::size_t i = 0; i < n_; ++i)
    if (group_[i] < nm) n_fluid_ = i + 1;
  std::size_t start = 0;
  for (int m = 0; m < nm; ++m) {
    std::size_t end = start;
    while (end < n_fluid_ && group_[end] == m) ++end;
    spans_[m] = {start, end};
    start = end;
  }
}

template <int D>
void Sph<D>::setup(ParticleStore& store) {
  declare(store);
  Lattice lattice;
  lattice.dim = D;
  lattice.spacing = dx_;
  const int auto_layers = static_cast<int>(std::ceil(2 * h_ / dx_ - 1e-9));
  struct Seed {
    Vec3 x, v, n;
    double wall_distance = 0;
    std::int32_t group;
    int region;
  };
  std::vector<Seed> seeds;
  const int nm = static_cast<int>(scene_.materials.size());
  for (size_t r = 0; r < scene_.regions.size(); ++r) {
    const RegionSpec& reg = scene_.regions[r];
    lattice.offset = reg.offset;
    std::vector<Vec3> pts, normals;
    try {
      if (reg.walls) {
        pts = fill_walls(lattice, reg.walls_lo, reg.walls_hi, reg.walls_sides, reg.walls_layers ? reg.walls_layers : auto_layers,
                         &normals);
      } else {
        std::vector<const Shape*> minus;
        for (const auto& m : reg.minus) minus.push_back(m.get());
        pts = fill_region(lattice, *reg.shape, minus);
      }
    } catch (const std::invalid_argument& e) {
      throw InputError(reg.where, fmt::format("region '{}': {}", reg.name, e.what()));
    }
    if (pts.empty())
      throw InputError(reg.where, fmt::format("region '{}' holds no particle at spacing {:g} m: it is empty or smaller than "
                                              "the spacing",
                                              reg.name, dx_));
    for (size_t k = 0; k < pts.size(); ++k) {
      Seed sd;
      sd.x = pts[k];
      sd.n = normals.empty() ? Vec3{0, 0, 0} : normals[k];
      if (reg.walls) {
        // Distance beyond the closed faces: 0 on a face, k·Δx in the k-th layer behind it.
        double d2 = 0;
        for (const auto& side : reg.walls_sides) {
          const int a = side[0] - 'x';
          const double beyond = side[1] == '-' ? reg.walls_lo[a] - sd.x[a] : sd.x[a] - reg.walls_hi[a];
          if (beyond > 0) d2 += beyond * beyond;
        }
        sd.wall_distance = std::sqrt(d2);
      }
      sd.group = reg.material >= 0 ? reg.material : nm + reg.boundary;
      sd.v = reg.material >= 0 ? reg.velocity : scene_.boundaries[reg.boundary].motion.at(0);
      sd.region = static_cast<int>(r);
      if (!scene_.domain.inside(sd.x.data()))
        throw InputError(reg.where, fmt::format("region '{}' has particles outside the domain (at [{:g}, {:g}, {:g}])", reg.name,
                                                sd.x[0], sd.x[1], sd.x[2]));
      seeds.push_back(sd);
    }
  }
  n_ = seeds.size();
  store.resize(n_);
  bind(store);
  const double g = std::sqrt(scene_.gravity[0] * scene_.gravity[0] + scene_.gravity[1] * scene_.gravity[1] +
                             scene_.gravity[2] * scene_.gravity[2]);
  // Hydrostatic start: depth below each region's free surface, along gravity.
  std::vector<double> surface(scene_.regions.size(), std::numeric_limits<double>::infinity());
  auto along_g = [&](const Vec3& x) {
    double s = 0;
    for (int a = 0; a < D; ++a) s += x[a] * (g > 0 ? scene_.gravity[a] / g : 0);
    return s;
  };
  for (const auto& sd : seeds) surface[sd.region] = std::min(surface[sd.region], along_g(sd.x) - 0.5 * dx_);
  const double volume = std::pow(dx_, D);
  for (std::size_t i = 0; i < n_; ++i) {
    const Seed& sd = seeds[i];
    for (int a = 0; a < D; ++a) x_[i * D + a] = sd.x[a], v_[i * D + a] = sd.v[a];
    group_[i] = sd.group;
    const double r0 = rho0_[sd.group];
    m_[i] = r0 * volume;
    rho_[i] = r0;
    const RegionSpec& reg = scene_.regions[sd.region];
    if (reg.hydrostatic) {
      double depth = along_g(sd.x) - surface[sd.region];
      rho_[i] = r0 * std::pow(1 + r0 * g * depth / tait_b_[sd.group], 1 / kTaitGamma);
    }
    if (normal_) {
      for (int a = 0; a < D; ++a) normal_[i * D + a] = sd.n[a];
      wall_dist_[i] = sd.wall_distance;
    }
  }
  auto order = search_.sorted_order(x_, n_, group_);
  store.reorder(order);
  bind(store);
  update_spans(store);
  if (n_fluid_ == 0) throw InputError(SourceLocation{scene_.file, 0, 0, "regions"}, "the scene has no fluid particles");
  for (size_t m = 0; m < spans_.size(); ++m) {
    std::vector<double*> st;
    for (size_t k = 0; k < state_ptr_[m].size(); ++k) {
      int comps = scene_.materials[m].law.plugin->info.fields[k].components;
      st.push_back(state_ptr_[m][k] + spans_[m].begin * comps);
    }
    scene_.materials[m].law.constitutive->init_state(spans_[m].end - spans_[m].begin, st.data());
  }
  build_list();
  {
    // Boundary particles within the kernel support of a column that starts hydrostatic start at
    // the pressure of their own depth below that column's surface: the wall then carries the
    // column from the first step instead of being pressed in (which costs a transient of several
    // per cent of rho0 g H in the pressure). Walls out of the column's reach start at rho0.
    std::vector<double> column_surface(n_, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n_fluid_; ++i) {
      const Seed& sd = seeds[order[i]];
      if (!scene_.regions[sd.region].hydrostatic) continue;
      for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it)
        if (*it >= n_fluid_) column_surface[*it] = std::min(column_surface[*it], surface[sd.region]);
    }
    for (std::size_t j = n_fluid_; j < n_; ++j) {
      if (!std::isfinite(column_surface[j])) continue;
      const double depth = along_g({x_[j * D], x_[j * D + 1], D == 3 ? x_[j * D + 2] : 0}) - column_surface[j];
      if (depth > 0) rho_[j] = rho0_[group_[j]] * std::pow(1 + rho0_[group_[j]] * g * depth / tait_b_[group_[j]], 1 / kTaitGamma);
    }
  }
  // Two particles closer than half a spacing: regions overlap (a fluid region reaching into a wall).
  for (std::size_t i = 0; i < n_; ++i)
    for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it) {
      double d[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) d[a] = x_[i * D + a] - x_[*it * D + a];
      scene_.domain.min_image(d);
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < 0.25 * dx_ * dx_) {
        auto region_of = [&](std::int32_t grp) {
          for (const auto& reg : scene_.regions)
            if ((grp < nm && reg.material == grp) || (grp >= nm && reg.boundary == grp - nm)) return reg.name;
          return std::string("?");
        };
        throw InputError(SourceLocation{scene_.file, 0, 0, "regions"},
                         fmt::format("regions overlap: particles of '{}' and '{}' closer than half a spacing at [{:g}, {:g}]",
                                     region_of(group_[i]), region_of(group_[*it]), x_[i * D], x_[i * D + 1]));
      }
    }
  BoundaryContext ctx;
  ctx.dim = D;
  ctx.spacing = dx_;
  ctx.smoothing_length = h_;
  ctx.gravity = g;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < n_fluid_; ++i) lo = std::min(lo, -along_g({x_[i * D], x_[i * D + 1], D == 3 ? x_[i * D + 2] : 0})),
                                         hi = std::max(hi, -along_g({x_[i * D], x_[i * D + 1], D == 3 ? x_[i * D + 2] : 0}));
  ctx.fluid_height = hi - lo + dx_;
  ctx.fluid_density = *std::min_element(rho0_.begin(), rho0_.begin() + nm);
  ctx.max_time_step = scene_.sph.cfl * h_ / c0_;
  if (scene_.time.dt_max > 0) ctx.max_time_step = std::min(ctx.max_time_step, scene_.time.dt_max);
  ctx.explicit_viscosity = viscous_ && !implicit_;
  ctx.implicit_traction = implicit_;
  for (auto& grp : groups_)
    if (grp.law) {
      grp.law->prepare(ctx);
      grp.per_particle = grp.law->input() == BoundaryInput::particles;
      implicit_wall_laws_ |= grp.per_particle && implicit_;
      grp.range = std::min(grp.law->range(), search_.radius());
    }
  // A per-particle wall law measures the distance to the wall surface from the wall particles'
  // normals, which only walls: regions provide.
  for (std::size_t j = n_fluid_; j < n_; ++j) {
    const BoundaryGroup& grp = groups_[group_[j] - nm];
    if (!grp.per_particle) continue;
    double n2 = 0;
    for (int a = 0; a < D; ++a) n2 += normal_[j * D + a] * normal_[j * D + a];
    if (n2 == 0)
      throw InputError(grp.spec->law->where,
                       fmt::format("boundary '{}': law '{}' needs the wall's surface, which a walls: region gives (min, max, "
                                   "sides); its particle at [{:g}, {:g}] comes from a region without one",
                                   grp.spec->name, grp.spec->law->name, x_[j * D], x_[j * D + 1]));
  }
  pressures();
}

template <int D>
bool Sph<D>::prepare(ParticleStore& store) {
  if (!search_.needs_rebuild(x_, n_)) return false;
  auto order = search_.sorted_order(x_, n_, group_);
  store.reorder(order);
  bind(store);
  build_list();
  return true;
}

template <int D>
void Sph<D>::build_list() {
  std::copy(x_, x_ + n_ * D, x_build_);
  search_.build(x_build_, n_, n_fluid_);
}

template <int D>
void Sph<D>::resume(ParticleStore& store) {
  n_ = store.size();
  bind(store);
  update_spans(store);
  search_.build(x_build_, n_, n_fluid_);
  pressures();
}

template <int D>
void Sph<D>::pressures() {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) {
    const int g = group_[i];
    const double x = rho_[i] / rho0_[g], x2 = x * x;
    p_[i] = tait_b_[g] * (x2 * x2 * x2 * x - 1);  // γ = 7, without pow()
  }
}

// γ̇ from the corrected velocity gradient ∇v = G B⁻¹ with B = Σ V_j (x_j − x_i) ⊗ ∇W and
// G = Σ V_j (v_j − v_i) ⊗ ∇W: exact for any linear velocity field, also at a free surface.
// The trace is removed so that compression adds no shear rate and no bulk viscosity.
// No-slip walls (Morris et al. 1997): the wall particle takes the velocity mirrored across the wall
// face, v_B = v_w − (d_B/d_A)(v_A − v_w), so that the velocity is zero at the face itself rather
// than somewhere inside the wall layers; this returns the factor 1 + d_B/d_A on v_A − v_w, capped
// by kNoSlipCap (and 1 where the wall's geometry is unknown).
template <int D>
double Sph<D>::no_slip_factor(std::size_t j, const double* d) const {
  if (!normal_) return 1;
  double along = 0, n2 = 0;
  for (int a = 0; a < D; ++a) along += d[a] * normal_[j * D + a], n2 += normal_[j * D + a] * normal_[j * D + a];
  if (n2 == 0) return 1;
  const double d_fluid = along - wall_dist_[j];
  return d_fluid > 0 ? std::min(kNoSlipCap, 1 + wall_dist_[j] / d_fluid) : kNoSlipCap;
}

template <int D>
void Sph<D>::shear_rates() {
  using Mat = Eigen::Matrix<double, D, D>;
  constexpr int W = 2 * D * D;  // B then G, row-major
  slabs_.prepare(n_fluid_, W);
  const double support2 = 4 * h_ * h_;
#pragma omp parallel
  {
    slabs_.clear_own();
    double* acc = slabs_.slab();
#pragma omp for schedule(static, 64)
    for (std::size_t i = 0; i < n_fluid_; ++i) {
      for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it) {
        const std::uint32_t j = *it;
        double d[3] = {0, 0, 0};
        for (int a = 0; a < D; ++a) d[a] = x_[i * D + a] - x_[j * D + a];
        scene_.domain.min_image(d);
        const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (r2 >= support2 || r2 == 0) continue;
        const double r = std::sqrt(r2);
        const double fr = kernel_.dw_dr(r) / r;  // ∇_i W = fr (x_i − x_j) = −∇_j W
        const double fi = m_[j] / rho_[j] * fr, fj = m_[i] / rho_[i] * fr;
        const bool j_fluid = j < n_fluid_;
        double wall = 1;  // a no-slip wall particle carries the mirrored velocity
        if (!j_fluid) {
          if (groups_[group_[j] - scene_.materials.size()].spec->no_slip) wall = no_slip_factor(j, d);
          else continue;  // free slip: the wall does not shear the fluid
        }
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) {
            // Both sides get V (x_other − x_self) ⊗ ∇_self W = −V d ⊗ (fr d), and likewise for v.
            const double bb = -d[a] * d[b];
            const double gg = wall * (v_[j * D + a] - v_[i * D + a]) * d[b];
            acc[i * W + a * D + b] += fi * bb;
            acc[i * W + D * D + a * D + b] += fi * gg;
            if (j_fluid) acc[j * W + a * D + b] += fj * bb, acc[j * W + D * D + a * D + b] += fj * gg;
          }
      }
    }
#pragma omp barrier
#pragma omp for schedule(static, 64)
    for (std::size_t i = 0; i < n_fluid_; ++i) {
      Mat B, G;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) B(a, b) = slabs_.sum(i, a * D + b), G(a, b) = slabs_.sum(i, D * D + a * D + b);
      // ∇v = G B⁻¹ is exact for any linear velocity field, also at a free surface; a particle with
      // too few neighbours for B to be invertible keeps the plain sum (B ≈ I in the bulk).
      Mat grad = std::abs(B.determinant()) > 1e-3 ? Mat(G * B.inverse()) : Mat(G);
      Mat strain = grad + grad.transpose();
      // Deviatoric: compression adds no shear rate and no bulk viscosity.
      strain.diagonal().array() -= strain.trace() / D;
      gamma_[i] = std::sqrt(0.5 * (strain.array() * strain.array()).sum());
    }
  }
}

template <int D>
void Sph<D>::laws(bool commit, double dt) {
  for (size_t m = 0; m < spans_.size(); ++m) {
    const MaterialSpan span = spans_[m];
    const ConstitutiveLaw& law = *scene_.materials[m].law.constitutive;
    const auto& fields = scene_.materials[m].law.plugin->info.fields;
    const std::size_t n = span.end - span.begin;
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t s = span.begin + b * kBlock, e = std::min(span.end, s + kBlock);
      std::vector<double*> state(fields.size());
      for (size_t k = 0; k < fields.size(); ++k) state[k] = state_ptr_[m][k] + s * fields[k].components;
      ConstitutiveBatch batch;
      batch.n = e - s;
      batch.dt = dt;
      batch.commit = commit;
      batch.shear_rate = gamma_ + s;
      batch.normal_stress = sigma_n_ ? sigma_n_ + s : nullptr;
      batch.mu_app = mu_ + s;
      batch.yielded = yielded_ + s;
      batch.state = state.data();
      law.evaluate(batch);
    }
  }
}

// The vertical column of width 2H (across the up axis) that holds position x.
template <int D>
std::size_t Sph<D>::column_of(const double* x) const {
  std::size_t index = 0;
  for (int a = 0, k = 0; a < D; ++a) {
    if (a == up_) continue;
    const int c = static_cast<int>(std::floor((x[a] - scene_.domain.lo[a]) / (2 * h_)));
    index = index * columns_[k] + std::clamp(c, 0, columns_[k] - 1);
    ++k;
  }
  return index;
}

// sigma_n = max(p, 0) (SPEC §2 default), or, for a material with `normal_stress: hydrostatic`,
// rho0 |g| (z_free - z): z_free is the free surface above the particle, the highest fluid particle
// of its column plus half a spacing (as for the hydrostatic start).
template <int D>
void Sph<D>::normal_stresses() {
  if (any_hydrostatic_) {
    std::fill(column_top_.begin(), column_top_.end(), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n_fluid_; ++i) {
      double& top = column_top_[column_of(x_ + i * D)];
      top = std::max(top, up_sign_ * x_[i * D + up_]);
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    if (hydrostatic_[group_[i]]) {
      const double depth = column_top_[column_of(x_ + i * D)] + 0.5 * dx_ - up_sign_ * x_[i * D + up_];
      sigma_n_[i] = rho0_[group_[i]] * g_ * std::max(depth, 0.0);
    } else {
      sigma_n_[i] = std::max(p_[i], 0.0);
    }
  }
}

template <int D>
typename Sph<D>::Rates Sph<D>::evaluate(ParticleStore&, bool commit, double dt) {
  // The predictor's state is the step's start, whose pressures the previous step left current.
  if (commit) pressures();
  // Implicit viscosity needs μ only for the corrector's solve; the predictor applies the last
  // solve's viscous acceleration instead.
  if (viscous_ && (commit || !implicit_)) {
    shear_rates();
    if (sigma_n_) normal_stresses();
    laws(commit, dt);
  }
  Rates rates;
  const bool periodic = scene_.domain.any_periodic(), explicit_viscous = viscous_ && !implicit_;
  if (periodic && explicit_viscous) rates.max_vterm = pair_pass<true, true>();
  else if (periodic) rates.max_vterm = pair_pass<true, false>();
  else if (explicit_viscous) rates.max_vterm = pair_pass<false, true>();
  else rates.max_vterm = pair_pass<false, false>();
  if (any_boundary_law_) boundary_forces(commit);
  if (implicit_ && !commit)
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n_fluid_ * D; ++i) acc_[i] += visc_acc_[i];
  double max_acc2 = 0, max_mu = 0;
#pragma omp parallel for schedule(static) reduction(max : max_acc2, max_mu)
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    double a2 = 0;
    for (int a = 0; a < D; ++a) a2 += acc_[i * D + a] * acc_[i * D + a];
    max_acc2 = std::max(max_acc2, a2);
    if (mu_) max_mu = std::max(max_mu, mu_[i]);
  }
  rates.max_accel = std::sqrt(max_acc2);
  rates.max_mu = max_mu;
  return rates;
}

// Continuity, pressure, artificial and physical viscosity in one symmetric pass over the half
// neighbour list: each pair is computed once and applied to both particles (boundary particles
// get only the density rate). Returns max |v_ij · r_ij| / r_ij² over pairs with a fluid particle,
// times H, for the time step.
template <int D>
template <bool Periodic, bool Viscous>
double Sph<D>::pair_pass() {
  constexpr int W = D + 1;  // acceleration, density rate
  const int nm = static_cast<int>(scene_.materials.size());
  const double alpha_c0_h = scene_.sph.artificial_viscosity * c0_ * h_;
  const double eta2 = 0.01 * h_ * h_;
  const double support2 = 4 * h_ * h_;
  const double inv_h = 1 / h_;
  // ∇_i W = fr (x_i − x_j): fr = c_inner (2.25 q − 3) for q < 1, c_outer (2 − q)² / r for q < 2.
  const double c_inner = kernel_.alpha / (h_ * h_), c_outer = -0.75 * kernel_.alpha / h_;
  const Domain& dom = scene_.domain;
  double max_vterm = 0;
  slabs_.prepare(n_, W);
#pragma omp parallel reduction(max : max_vterm)
  {
    slabs_.clear_own();
    double* out = slabs_.slab();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n_; ++i) p_rho2_[i] = p_[i] / (rho_[i] * rho_[i]);
    // Lists of low-index (fluid) particles are the long ones: interleave small chunks.
#pragma omp for schedule(static, 64)
    for (std::size_t i = 0; i < n_fluid_; ++i) {
      double xi[D], vi[D], acc[D] = {};
      for (int a = 0; a < D; ++a) xi[a] = x_[i * D + a], vi[a] = v_[i * D + a];
      double drho = 0;
      const double pi = p_rho2_[i], rhoi = rho_[i], mi = m_[i];
      const double mui = Viscous ? mu_[i] : 0;
      for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it) {
        const std::uint32_t j = *it;
        double d[3] = {0, 0, 0}, dv[D];
        for (int a = 0; a < D; ++a) d[a] = xi[a] - x_[j * D + a], dv[a] = vi[a] - v_[j * D + a];
        if constexpr (Periodic) dom.min_image(d);
        double r2 = 0, vr = 0;
        for (int a = 0; a < D; ++a) r2 += d[a] * d[a], vr += dv[a] * d[a];
        if (r2 >= support2 || r2 == 0) continue;
        const double r = std::sqrt(r2), inv_r = 1 / r;
        const double q = r * inv_h;
        const double fr = q < 1 ? c_inner * (2.25 * q - 3) : c_outer * (2 - q) * (2 - q) * inv_r;
        const double mj = m_[j];
        const bool j_fluid = j < n_fluid_;
        drho += mj * vr * fr;
        out[j * W + D] += mi * vr * fr;
        max_vterm = std::max(max_vterm, std::abs(vr) * inv_r * inv_r);
        // The pair's symmetric part: −(P_i + P_j) + Π_ij, with the masses applied per side. Π uses
        // c̄_ij = c0: the Tait sound speed c0 (ρ/ρ0)³ differs from it by 3δ, about 3 % at δ = 1 %.
        double common = -(pi + p_rho2_[j]);
        if (!j_fluid && !groups_[group_[j] - nm].spec->adhesion) common = -(std::max(pi, 0.0) + std::max(p_rho2_[j], 0.0));
        if (vr < 0) common += 2 * alpha_c0_h * vr / ((r2 + eta2) * (rhoi + rho_[j]));
        common *= fr;
        double visc = 0;
        if constexpr (Viscous) {
          if (mui > 0) {
            double muj = mui;  // a no-slip wall takes the fluid's own viscosity
            bool coupled = true;
            double wall = 1;
            if (j_fluid) muj = mu_[j];
            else if ((coupled = groups_[group_[j] - nm].spec->no_slip)) wall = no_slip_factor(j, d);
            // (free slip: no tangential coupling)
            if (coupled && muj > 0) visc = wall * 4 * mui * muj / (mui + muj) / (rhoi * rho_[j]) * (r2 * fr) / (r2 + eta2);
          }
        }
        for (int a = 0; a < D; ++a) {
          const double pair = common * d[a] + visc * dv[a];  // force on i per unit (m_i m_j)
          acc[a] += mj * pair;
          if (j_fluid) out[j * W + a] -= mi * pair;
        }
      }
      for (int a = 0; a < D; ++a) out[i * W + a] += acc[a];
      out[i * W + D] += drho;
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n_; ++i) {
      const bool fluid = i < n_fluid_;
      for (int a = 0; a < D; ++a) acc_[i * D + a] = fluid ? slabs_.sum(i, a) + scene_.gravity[a] : 0;
      drho_[i] = slabs_.sum(i, D);
    }
  }
  return h_ * max_vterm;
}

template <int D>
std::size_t Sph<D>::auxiliary_bytes() const {
  std::size_t b = search_.allocated_bytes() + slabs_.bytes() + law_state_backup_.capacity() * sizeof(double);
  for (const auto* v : {&pair_w_, &diag_, &wall_rhs_, &wall_drag_, &wall_drag_vel_, &vals_, &vstar_, &rhs_, &cg_r_, &cg_z_, &cg_p_, &cg_ap_, &picard_prev_, &dot_partials_})
    b += v->capacity() * sizeof(double);
  for (const auto* v : {&row_start_, &cols_, &row_fill_}) b += v->capacity() * sizeof(std::uint32_t);
  return b;
}

// Rows of M + Δt L over the fluid particles, at the current positions, densities and μ_app.
// The Morris term of the explicit pass, a_i = −Σ_j m_j k_ij (v_i − v_j), gives the symmetric
// weights w_ij = Δt m_i m_j k_ij ≥ 0; a no-slip wall particle has a known velocity, so it adds to
// the diagonal and to the right-hand side only, as does a per-particle wall law's drag (whose
// diagonal differs per component). The matrix is symmetric positive definite.
template <int D>
void Sph<D>::assemble_viscous_matrix(double dt) {
  const int nm = static_cast<int>(scene_.materials.size());
  const double eta2 = 0.01 * h_ * h_, support2 = 4 * h_ * h_;
  const std::uint32_t* list0 = search_.begin(0);
  const std::size_t entries = search_.end(n_fluid_ - 1) - list0;
  pair_w_.assign(entries, 0.0);
  diag_.assign(n_fluid_ * D, 0.0);
  wall_rhs_.assign(n_fluid_ * D, 0.0);
#pragma omp parallel for schedule(static, 64)
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    const double mui = mu_[i];
    if (!(mui > 0)) continue;
    for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it) {
      const std::uint32_t j = *it;
      double d[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) d[a] = x_[i * D + a] - x_[j * D + a];
      scene_.domain.min_image(d);
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (r2 >= support2 || r2 == 0) continue;
      const bool j_fluid = j < n_fluid_;
      double muj = mui, wall = 1;
      if (j_fluid) muj = mu_[j];
      else if (groups_[group_[j] - nm].spec->no_slip) wall = no_slip_factor(j, d);
      else continue;  // free slip: no tangential coupling
      if (!(muj > 0)) continue;
      const double r = std::sqrt(r2);
      const double w = -dt * m_[i] * m_[j] * wall * 4 * mui * muj / (mui + muj) / (rho_[i] * rho_[j]) *
                       (r * kernel_.dw_dr(r)) / (r2 + eta2);
      if (j_fluid) {
        pair_w_[it - list0] = w;
      } else {
        for (int a = 0; a < D; ++a) diag_[i * D + a] += w, wall_rhs_[i * D + a] += w * v_[j * D + a];
      }
    }
  }
  // Fluid pairs are listed once (half list): each adds a row entry on both sides.
  row_start_.assign(n_fluid_ + 1, 0);
  for (std::size_t i = 0; i < n_fluid_; ++i)
    for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it)
      if (pair_w_[it - list0] != 0) ++row_start_[i + 1], ++row_start_[*it + 1];
  for (std::size_t i = 0; i < n_fluid_; ++i) row_start_[i + 1] += row_start_[i];
  cols_.resize(row_start_[n_fluid_]);
  vals_.resize(row_start_[n_fluid_]);
  row_fill_.assign(row_start_.begin(), row_start_.end() - 1);
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    for (int a = 0; a < D; ++a) {
      diag_[i * D + a] += m_[i];
      if (implicit_wall_laws_) {
        diag_[i * D + a] += dt * m_[i] * wall_drag_[i * D + a];
        wall_rhs_[i * D + a] += dt * m_[i] * wall_drag_vel_[i * D + a];
      }
    }
    for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it) {
      const double w = pair_w_[it - list0];
      if (w == 0) continue;
      const std::uint32_t j = *it;
      cols_[row_fill_[i]] = j, vals_[row_fill_[i]++] = -w;
      cols_[row_fill_[j]] = static_cast<std::uint32_t>(i), vals_[row_fill_[j]++] = -w;
      for (int a = 0; a < D; ++a) diag_[i * D + a] += w, diag_[j * D + a] += w;
    }
  }
}

template <int D>
void Sph<D>::apply_viscous_matrix(const double* x, double* y) const {
#pragma omp parallel for schedule(static, 64)
  for (std::size_t i = 0; i < n_fluid_; ++i) {
    double s[D];
    for (int a = 0; a < D; ++a) s[a] = diag_[i * D + a] * x[i * D + a];
    for (std::uint32_t k = row_start_[i]; k < row_start_[i + 1]; ++k)
      for (int a = 0; a < D; ++a) s[a] += vals_[k] * x[cols_[k] * D + a];
    for (int a = 0; a < D; ++a) y[i * D + a] = s[a];
  }
}

// Per-component dot products over the fluid particles, summed in thread order so that a run with a
// fixed thread count is bit-reproducible.
template <int D>
void Sph<D>::component_dots(const double* a, const double* b, double* out) {
  const int threads = omp_get_max_threads();
  std::vector<double>& partial = dot_partials_;
  partial.assign(static_cast<std::size_t>(threads) * D, 0.0);
#pragma omp parallel
  {
    double* mine = partial.data() + static_cast<std::size_t>(omp_get_thread_num()) * D;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n_fluid_; ++i)
      for (int c = 0; c < D; ++c) mine[c] += a[i * D + c] * b[i * D + c];
  }
  for (int c = 0; c < D; ++c) {
    out[c] = 0;
    for (int t = 0; t < threads; ++t) out[c] += partial[static_cast<std::size_t>(t) * D + c];
  }
}

// Jacobi-preconditioned conjugate gradients, the D velocity components in lock-step (their
// matrices share the off-diagonal part).
// A component stops when |r_c| <= tolerance |b|, |b| over all components, so that a component
// that hardly moves is not solved to a relative precision the others do not need.
template <int D>
int Sph<D>::conjugate_gradients(const double* b, double* x, bool& converged) {
  const ImplicitViscositySpec& iv = scene_.sph.implicit;
  const std::size_t n = n_fluid_ * D;
  cg_r_.resize(n), cg_z_.resize(n), cg_p_.resize(n), cg_ap_.resize(n);
  double* r = cg_r_.data();
  double* z = cg_z_.data();
  double* p = cg_p_.data();
  double* ap = cg_ap_.data();
  double bb[D], rr[D], rz[D], pap[D], rz_new[D];
  component_dots(b, b, bb);
  double b_norm2 = 0;
  for (int c = 0; c < D; ++c) b_norm2 += bb[c];
  const double stop2 = iv.tolerance * iv.tolerance * b_norm2;
  apply_viscous_matrix(x, ap);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) r[k] = b[k] - ap[k], z[k] = r[k] / diag_[k], p[k] = z[k];
  component_dots(r, z, rz);
  component_dots(r, r, rr);
  bool active[D];
  int iterations = 0;
  for (;;) {
    bool any = false;
    for (int c = 0; c < D; ++c) any |= (active[c] = rr[c] > stop2);
    if (!any) {
      converged = true;
      return iterations;
    }
    if (iterations == iv.max_iterations) {
      converged = false;
      return iterations;
    }
    ++iterations;
    apply_viscous_matrix(p, ap);
    component_dots(p, ap, pap);
    double alpha[D];
    for (int c = 0; c < D; ++c) alpha[c] = active[c] && pap[c] > 0 ? rz[c] / pap[c] : 0;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) {
      const int c = static_cast<int>(k % D);
      x[k] += alpha[c] * p[k];
      r[k] -= alpha[c] * ap[k];
      z[k] = r[k] / diag_[k];
    }
    component_dots(r, z, rz_new);
    component_dots(r, r, rr);
    double beta[D];
    for (int c = 0; c < D; ++c) beta[c] = active[c] && rz[c] > 0 ? rz_new[c] / rz[c] : 0, rz[c] = rz_new[c];
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) {
      const int c = static_cast<int>(k % D);
      if (active[c]) p[k] = z[k] + beta[c] * p[k];
    }
  }
}

// Backward Euler for the viscous term: (M + Δt L(μ)) v = M v* + wall terms. Picard iterations
// re-evaluate γ̇ and the laws (without committing state) at the new velocities and solve again;
// the first uses the μ of the corrector. The guess is v* plus the last step's viscous
// acceleration, which is close to the answer in a steady or slowly varying flow.
template <int D>
void Sph<D>::viscous_solve(double dt, StepStats& st) {
  const ImplicitViscositySpec& iv = scene_.sph.implicit;
  const std::size_t n = n_fluid_ * D;
  rhs_.resize(n);
  st.converged = true;
  for (int k = 0; k < iv.picard_iterations; ++k) {
    if (k > 0) {
      picard_prev_.assign(v_, v_ + n);
      shear_rates();
      laws(false, dt);
    }
    assemble_viscous_matrix(dt);
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < n; ++q) {
      rhs_[q] = m_[q / D] * vstar_[q] + wall_rhs_[q];
      if (k == 0) v_[q] = vstar_[q] + dt * visc_acc_[q];
    }
    bool converged = true;
    const int it = conjugate_gradients(rhs_.data(), v_, converged);
    st.viscous_solves = k + 1;
    st.linear_iterations += it;
    st.linear_iterations_max = std::max(st.linear_iterations_max, it);
    st.converged &= converged;
    if (k > 0) {
      double change = 0, norm = 0;
      for (std::size_t q = 0; q < n; ++q) change += (v_[q] - picard_prev_[q]) * (v_[q] - picard_prev_[q]), norm += v_[q] * v_[q];
      if (change <= iv.picard_tolerance * iv.picard_tolerance * norm) break;
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n; ++q) visc_acc_[q] = (v_[q] - vstar_[q]) / dt;
}

// Wall laws act on fluid–boundary pairs or on wall-adjacent fluid particles, gathered per block of
// fluid particles and per wall group so that each plugin is called once per batch.
template <int D>
void Sph<D>::boundary_forces(bool corrector) {
  const int nm = static_cast<int>(scene_.materials.size());
  // With implicit wall laws the predictor has their effect in the last solve's viscous
  // acceleration; the corrector hands them to the solve as a drag.
  if (implicit_wall_laws_ && corrector) wall_drag_.assign(n_fluid_ * D, 0.0), wall_drag_vel_.assign(n_fluid_ * D, 0.0);
  const std::size_t blocks = (n_fluid_ + kBlock - 1) / kBlock;
#pragma omp parallel
  {
    const std::size_t ng = groups_.size();
    std::vector<std::vector<double>> off(ng), dist(ng), rv(ng), nrm(ng), rho(ng), mass(ng), mu(ng), out(ng);
    std::vector<std::vector<std::uint32_t>> owner(ng);
    // Per-particle laws: the nearest boundary particle of each group (and its squared distance).
    std::vector<std::uint32_t> nearest(ng);
    std::vector<double> nearest_r2(ng);
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      for (std::size_t g = 0; g < ng; ++g)
        off[g].clear(), dist[g].clear(), rv[g].clear(), nrm[g].clear(), rho[g].clear(), mass[g].clear(), mu[g].clear(),
            owner[g].clear();
      const std::size_t s = b * kBlock, e = std::min(n_fluid_, s + kBlock);
      for (std::size_t i = s; i < e; ++i) {
        std::fill(nearest_r2.begin(), nearest_r2.end(), std::numeric_limits<double>::infinity());
        for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it) {
          const std::uint32_t j = *it;
          if (j < n_fluid_) continue;
          const std::size_t g = group_[j] - nm;
          if (!groups_[g].law) continue;
          double d[3] = {0, 0, 0};
          for (int a = 0; a < D; ++a) d[a] = x_[i * D + a] - x_[j * D + a];
          scene_.domain.min_image(d);
          const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
          if (groups_[g].per_particle) {
            // Ties (equidistant wall particles of a flat wall) keep the first: a fixed order.
            if (r2 < nearest_r2[g]) nearest_r2[g] = r2, nearest[g] = j;
            continue;
          }
          const double r = std::sqrt(r2);
          if (r >= groups_[g].range || r == 0) continue;
          for (int a = 0; a < D; ++a) {
            off[g].push_back(d[a]);
            rv[g].push_back(v_[i * D + a] - v_[j * D + a]);
            nrm[g].push_back(normal_[j * D + a]);
          }
          dist[g].push_back(r);
          rho[g].push_back(rho_[i]);
          owner[g].push_back(static_cast<std::uint32_t>(i));
        }
        for (std::size_t g = 0; g < ng; ++g) {
          if (!groups_[g].per_particle || !std::isfinite(nearest_r2[g]) || (implicit_wall_laws_ && !corrector)) continue;
          const std::uint32_t j = nearest[g];
          double d[3] = {0, 0, 0}, along = 0;
          for (int a = 0; a < D; ++a) d[a] = x_[i * D + a] - x_[j * D + a];
          scene_.domain.min_image(d);
          for (int a = 0; a < D; ++a) along += d[a] * normal_[j * D + a];
          // Distance to the wall surface, as the no-slip mirror measures it (no_slip_factor).
          const double to_wall = along - wall_dist_[j];
          if (to_wall >= groups_[g].range) continue;
          for (int a = 0; a < D; ++a) {
            rv[g].push_back(v_[i * D + a] - v_[j * D + a]);
            nrm[g].push_back(normal_[j * D + a]);
          }
          dist[g].push_back(to_wall);
          rho[g].push_back(rho_[i]);
          mass[g].push_back(m_[i]);
          if (mu_) mu[g].push_back(mu_[i]);
          owner[g].push_back(static_cast<std::uint32_t>(i));
        }
      }
      for (std::size_t g = 0; g < ng; ++g) {
        if (owner[g].empty()) continue;
        out[g].assign(owner[g].size() * D, 0.0);
        if (groups_[g].per_particle) {
          BoundaryParticleBatch batch;
          batch.dim = D;
          batch.n = owner[g].size();
          batch.wall_distance = dist[g].data();
          batch.wall_normal = nrm[g].data();
          batch.rel_velocity = rv[g].data();
          batch.mass = mass[g].data();
          batch.density = rho[g].data();
          batch.viscosity = mu_ ? mu[g].data() : nullptr;
          batch.accel = out[g].data();
          groups_[g].law->evaluate_particles(batch);
        } else {
          BoundaryPairBatch batch;
          batch.dim = D;
          batch.n = owner[g].size();
          batch.offset = off[g].data();
          batch.distance = dist[g].data();
          batch.rel_velocity = rv[g].data();
          batch.wall_normal = nrm[g].data();
          batch.fluid_density = rho[g].data();
          batch.accel = out[g].data();
          groups_[g].law->evaluate(batch);
        }
        if (groups_[g].per_particle && implicit_wall_laws_) {
          // The law returns a = −f v_t: f = |a| / |v_t|. The part of f (I − n nᵀ) off its diagonal
          // (oblique walls only) stays an explicit force.
          for (std::size_t k = 0; k < owner[g].size(); ++k) {
            const double* n = &nrm[g][k * D];
            const double* rel = &rv[g][k * D];
            double vn = 0, vt2 = 0, a2 = 0;
            for (int a = 0; a < D; ++a) vn += rel[a] * n[a];
            for (int a = 0; a < D; ++a) vt2 += (rel[a] - vn * n[a]) * (rel[a] - vn * n[a]), a2 += out[g][k * D + a] * out[g][k * D + a];
            if (vt2 == 0) continue;
            const double f = std::sqrt(a2 / vt2);
            const std::size_t i = owner[g][k];
            for (int a = 0; a < D; ++a) {
              const double vw = v_[i * D + a] - rel[a];
              wall_drag_[i * D + a] += f * (1 - n[a] * n[a]);
              wall_drag_vel_[i * D + a] += f * (1 - n[a] * n[a]) * vw;
              for (int c = 0; c < D; ++c)
                if (c != a) acc_[i * D + a] += f * n[a] * n[c] * rel[c];
            }
          }
          continue;
        }
        // Entries are in ascending i order: the sum per particle is in a fixed order.
        for (std::size_t k = 0; k < owner[g].size(); ++k)
          for (int a = 0; a < D; ++a) acc_[owner[g][k] * D + a] += out[g][k * D + a];
      }
    }
  }
}

template <int D>
void Sph<D>::move_boundaries(double t0, double t1, double* x, const double* x_start) {
  const int nm = static_cast<int>(scene_.materials.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = n_fluid_; i < n_; ++i) {
    const VelocityProgram& prog = groups_[group_[i] - nm].spec->motion;
    if (prog.empty()) continue;
    Vec3 a = prog.displacement(t0), b = prog.displacement(t1);
    Vec3 vel = prog.at(t1);
    for (int k = 0; k < D; ++k) x[i * D + k] = x_start[i * D + k] + (b[k] - a[k]), v_[i * D + k] = vel[k];
  }
}

template <int D>
StepStats Sph<D>::advance(ParticleStore& store) {
  const double t = clock_.time;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) {
    for (int a = 0; a < D; ++a) xn_[i * D + a] = x_[i * D + a], vn_[i * D + a] = v_[i * D + a];
    rhon_[i] = rho_[i];
  }
  std::size_t backed_up = 0;
  for (size_t m = 0; m < spans_.size(); ++m)
    for (size_t k = 0; k < state_ptr_[m].size(); ++k) {
      const int comps = scene_.materials[m].law.plugin->info.fields[k].components;
      const double* from = state_ptr_[m][k] + spans_[m].begin * comps;
      const std::size_t len = (spans_[m].end - spans_[m].begin) * comps;
      law_state_backup_.resize(backed_up + len);
      std::copy(from, from + len, law_state_backup_.begin() + backed_up);
      backed_up += len;
    }
  Rates r = evaluate(store, false, 0);

  // Time step (SPEC §1, 5-17/5-18) and, with explicit viscosity, Morris's viscous limit.
  StepStats st;
  const double dt_f = r.max_accel > 0 ? std::sqrt(h_ / r.max_accel) : std::numeric_limits<double>::infinity();
  const double dt_cv = h_ / (c0_ + r.max_vterm);
  st.dt = scene_.sph.cfl * dt_cv, st.limiter = "acoustic";
  if (scene_.sph.cfl * dt_f < st.dt) st.dt = scene_.sph.cfl * dt_f, st.limiter = "force";
  if (viscous_ && !implicit_ && r.max_mu > 0) {
    const double dt_nu = 0.125 * h_ * h_ * rho0_min_ / r.max_mu;
    if (dt_nu < st.dt) st.dt = dt_nu, st.limiter = "viscous";
  }
  if (scene_.time.dt_max > 0 && scene_.time.dt_max < st.dt) st.dt = scene_.time.dt_max, st.limiter = "dt_max";
  if (t + st.dt > scene_.time.end) st.dt = scene_.time.end - t, st.limiter = "end";
  const double dt = st.dt;
  if (!(dt > 0) || !std::isfinite(dt))
    throw UnstableError(fmt::format("step {}: the time step became {:g} s (max |a| = {:g} m/s^2)", clock_.step, dt, r.max_accel));

  // Predictor to t + dt/2.
  const double half = 0.5 * dt;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_fluid_; ++i)
    for (int a = 0; a < D; ++a) x_[i * D + a] = xn_[i * D + a] + half * vn_[i * D + a], v_[i * D + a] = vn_[i * D + a] + half * acc_[i * D + a];
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) rho_[i] = rhon_[i] + half * drho_[i];
  move_boundaries(t, t + half, x_, xn_);

  // Corrector: rates at the half step (the laws commit their state here, once per step).
  evaluate(store, true, dt);
  if (implicit_) {
    vstar_.resize(n_fluid_ * D);
    // v* from the other forces, then backward Euler for the viscous part at the half-step
    // geometry and μ; positions by the trapezoid rule, as the explicit corrector does.
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n_fluid_ * D; ++i) vstar_[i] = vn_[i] + dt * acc_[i];
    viscous_solve(dt, st);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n_fluid_ * D; ++i) x_[i] = xn_[i] + half * (vn_[i] + v_[i]);
  } else {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n_fluid_; ++i)
      for (int a = 0; a < D; ++a) {
        const double vh = vn_[i * D + a] + half * acc_[i * D + a];
        const double xh = xn_[i * D + a] + half * vh;
        v_[i * D + a] = 2 * vh - vn_[i * D + a];
        x_[i * D + a] = 2 * xh - xn_[i * D + a];
      }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) rho_[i] = 2 * (rhon_[i] + half * drho_[i]) - rhon_[i];
  move_boundaries(t, t + dt, x_, xn_);
  if (scene_.domain.any_periodic())
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n_; ++i) scene_.domain.wrap(x_ + i * D);
  check(store, dt);
  pressures();
  clock_.time = t + dt;
  clock_.dt = dt;
  ++clock_.step;
  return st;
}

template <int D>
void Sph<D>::restore_last_good() {
  std::copy(xn_, xn_ + n_ * D, x_);
  std::copy(vn_, vn_ + n_ * D, v_);
  std::copy(rhon_, rhon_ + n_, rho_);
  std::size_t restored = 0;
  for (size_t m = 0; m < spans_.size(); ++m)
    for (size_t k = 0; k < state_ptr_[m].size(); ++k) {
      const int comps = scene_.materials[m].law.plugin->info.fields[k].components;
      const std::size_t len = (spans_[m].end - spans_[m].begin) * comps;
      std::copy_n(law_state_backup_.begin() + restored, len, state_ptr_[m][k] + spans_[m].begin * comps);
      restored += len;
    }
  pressures();
}

template <int D>
void Sph<D>::check(ParticleStore&, double dt) {
  const double limit = scene_.sph.max_density_error;
  auto bad = [&](std::size_t i) {
    for (int a = 0; a < D; ++a)
      if (!std::isfinite(x_[i * D + a]) || !std::isfinite(v_[i * D + a])) return true;
    if (!std::isfinite(rho_[i])) return true;
    return i < n_fluid_ && (std::abs(rho_[i] / rho0_[group_[i]] - 1) > limit || !scene_.domain.inside(x_ + i * D));
  };
  std::size_t first = n_;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::size_t i = 0; i < n_; ++i)
    if (bad(i)) first = std::min(first, i);
  if (first == n_) return;
  const std::size_t i = first;
  std::string what;
  double value = 0;
  for (int a = 0; a < D && what.empty(); ++a) {
    if (!std::isfinite(x_[i * D + a])) what = fmt::format("position[{}]", a), value = x_[i * D + a];
    else if (!std::isfinite(v_[i * D + a])) what = fmt::format("velocity[{}]", a), value = v_[i * D + a];
  }
  if (what.empty() && !std::isfinite(rho_[i])) what = "density", value = rho_[i];
  if (what.empty() && std::abs(rho_[i] / rho0_[group_[i]] - 1) > limit)
    what = fmt::format("density error rho/rho0 - 1 (limit {:g})", limit), value = rho_[i] / rho0_[group_[i]] - 1;
  if (what.empty()) what = "a position outside the domain: coordinate", value = x_[i * D + D - 1];
  const bool fluid = i < n_fluid_;
  const std::int64_t pid = id_[i];
  restore_last_good();
  throw UnstableError(fmt::format("step {} (t = {:.6g} s, dt = {:.3g} s): particle {} ({}) has {} = {:g}; the state of "
                                  "the step before is kept",
                                  clock_.step + 1, clock_.time + dt, dt, pid, fluid ? "fluid" : "boundary", what, value));
}

template <int D>
void Sph<D>::explain(std::ostream& out) const {
  out << fmt::format("method: sph, {}D, {} particles ({} fluid, {} boundary)\n", D, n_, n_fluid_, n_ - n_fluid_);
  out << fmt::format("  spacing {:g} m, H = {:g} m, support {:g} m, neighbour skin {:g} m\n", dx_, h_, 2 * h_,
                     search_.radius() - 2 * h_);
  double hmax = 0;
  for (std::size_t i = 0; i < n_fluid_; ++i) hmax = std::max(hmax, x_[i * D + D - 1]);
  const double g = std::sqrt(scene_.gravity[0] * scene_.gravity[0] + scene_.gravity[1] * scene_.gravity[1] +
                             scene_.gravity[2] * scene_.gravity[2]);
  double lo = hmax;
  for (std::size_t i = 0; i < n_fluid_; ++i) lo = std::min(lo, x_[i * D + D - 1]);
  const double height = hmax - lo + dx_;
  out << fmt::format("  sound speed c0 = {:g} m/s; expected density variation g L / c0^2 = {:.3g} (L = {:g} m)\n", c0_,
                     g * height / (c0_ * c0_), height);
  out << fmt::format("  viscous pass: {}; normal stress: {}; wall laws: {}\n", viscous_ ? "yes" : "no (inviscid)",
                     needs_normal_stress_ ? (any_hydrostatic_ ? "yes (hydrostatic where asked)" : "yes, max(p, 0)") : "no",
                     any_boundary_law_ ? "yes" : "no");
}

}  // namespace

std::unique_ptr<Method> make_sph(Scene& scene) { return make_for_dimension<Sph>(scene); }

}  // namespace cf
