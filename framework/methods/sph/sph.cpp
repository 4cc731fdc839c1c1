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
  std::size_t auxiliary_bytes() const override { return search_.allocated_bytes() + slabs_.bytes(); }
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
  void boundary_forces();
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
  std::vector<std::vector<std::string>> law_fields_;  // per material: store names of its state

  // Field pointers, rebound after every reorder.
  double *x_, *v_, *rho_, *p_, *m_, *xn_, *vn_, *rhon_, *acc_, *drho_;
  double* p_rho2_;
  double* x_build_;
  double *gamma_ = nullptr, *mu_ = nullptr, *sigma_n_ = nullptr, *normal_ = nullptr, *wall_dist_ = nullptr;
  std::uint8_t* yielded_ = nullptr;
  std::int32_t* group_;
  std::int64_t* id_;
  std::vector<std::vector<double*>> state_ptr_;  // per material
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
  wall_geometry_ = !scene.boundaries.empty() && (viscous_ || any_boundary_law_);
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
  for (auto& grp : groups_)
    if (grp.law) {
      grp.law->prepare(ctx);
      grp.range = std::min(grp.law->range(), search_.radius());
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

template <int D>
typename Sph<D>::Rates Sph<D>::evaluate(ParticleStore&, bool commit, double dt) {
  // The predictor's state is the step's start, whose pressures the previous step left current.
  if (commit) pressures();
  if (viscous_) {
    shear_rates();
    if (sigma_n_)
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n_fluid_; ++i) sigma_n_[i] = std::max(p_[i], 0.0);
    laws(commit, dt);
  }
  Rates rates;
  const bool periodic = scene_.domain.any_periodic();
  if (periodic && viscous_) rates.max_vterm = pair_pass<true, true>();
  else if (periodic) rates.max_vterm = pair_pass<true, false>();
  else if (viscous_) rates.max_vterm = pair_pass<false, true>();
  else rates.max_vterm = pair_pass<false, false>();
  if (any_boundary_law_) boundary_forces();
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

// Wall laws act on fluid–boundary pairs, gathered per block of fluid particles and per wall group
// so that each plugin is called once per batch.
template <int D>
void Sph<D>::boundary_forces() {
  const int nm = static_cast<int>(scene_.materials.size());
  const std::size_t blocks = (n_fluid_ + kBlock - 1) / kBlock;
#pragma omp parallel
  {
    const std::size_t ng = groups_.size();
    std::vector<std::vector<double>> off(ng), dist(ng), rv(ng), nrm(ng), rho(ng), out(ng);
    std::vector<std::vector<std::uint32_t>> owner(ng);
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      for (std::size_t g = 0; g < ng; ++g) off[g].clear(), dist[g].clear(), rv[g].clear(), nrm[g].clear(), rho[g].clear(), owner[g].clear();
      const std::size_t s = b * kBlock, e = std::min(n_fluid_, s + kBlock);
      for (std::size_t i = s; i < e; ++i)
        for (const std::uint32_t* it = search_.begin(i); it != search_.end(i); ++it) {
          const std::uint32_t j = *it;
          if (j < n_fluid_) continue;
          const std::size_t g = group_[j] - nm;
          if (!groups_[g].law) continue;
          double d[3] = {0, 0, 0};
          for (int a = 0; a < D; ++a) d[a] = x_[i * D + a] - x_[j * D + a];
          scene_.domain.min_image(d);
          const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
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
        if (owner[g].empty()) continue;
        out[g].assign(owner[g].size() * D, 0.0);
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
        // Pairs are in ascending i order: the sum per particle is in a fixed order.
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
  Rates r = evaluate(store, false, 0);

  // Time step (SPEC §1, 5-17/5-18) and, with explicit viscosity, Morris's viscous limit.
  StepStats st;
  const double dt_f = r.max_accel > 0 ? std::sqrt(h_ / r.max_accel) : std::numeric_limits<double>::infinity();
  const double dt_cv = h_ / (c0_ + r.max_vterm);
  st.dt = scene_.sph.cfl * dt_cv, st.limiter = "acoustic";
  if (scene_.sph.cfl * dt_f < st.dt) st.dt = scene_.sph.cfl * dt_f, st.limiter = "force";
  if (viscous_ && r.max_mu > 0) {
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
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_fluid_; ++i)
    for (int a = 0; a < D; ++a) {
      const double vh = vn_[i * D + a] + half * acc_[i * D + a];
      const double xh = xn_[i * D + a] + half * vh;
      v_[i * D + a] = 2 * vh - vn_[i * D + a];
      x_[i * D + a] = 2 * xh - xn_[i * D + a];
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
                     needs_normal_stress_ ? "yes" : "no", any_boundary_law_ ? "yes" : "no");
}

}  // namespace

std::unique_ptr<Method> make_sph(Scene& scene) {
  try {
    if (scene.domain.dim == 2) return std::make_unique<Sph<2>>(scene);
    return std::make_unique<Sph<3>>(scene);
  } catch (const std::invalid_argument& e) {  // the neighbour search refuses the domain
    throw InputError(SourceLocation{scene.file, 0, 0, "domain"}, e.what());
  }
}

}  // namespace cf
