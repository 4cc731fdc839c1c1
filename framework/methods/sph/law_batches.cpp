#include "methods/sph/law_batches.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "plugin/registry.hpp"

namespace cf {

template <int D>
void ConstitutiveBatches<D>::declare(ParticleStore& s) {
  fields_.assign(scene_.materials.size(), {});
  for (size_t m = 0; m < scene_.materials.size(); ++m) {
    const auto& info = model_.law(scene_.materials[m].law).info();
    for (const auto& fs : info.fields) {
      std::string name = info.name + "." + fs.name;
      s.declare({name, FieldType::f64, fs.components, fs.output, fs.restart, info.name});
      fields_[m].push_back(name);
    }
    max_fields_ = std::max(max_fields_, info.fields.size());
  }
}

template <int D>
void ConstitutiveBatches<D>::bind(ParticleStore& s) {
  state_.assign(scene_.materials.size(), {});
  for (size_t m = 0; m < fields_.size(); ++m)
    for (const auto& name : fields_[m]) state_[m].push_back(s.f64(name));
}

template <int D>
void ConstitutiveBatches<D>::update_spans(const SphParticles<D>& p) {
  const int nm = static_cast<int>(scene_.materials.size());
  spans_.assign(nm, {});
  std::size_t start = 0;
  for (int m = 0; m < nm; ++m) {
    std::size_t end = start;
    while (end < p.fluid && p.group[end] == m) ++end;
    spans_[m] = {start, end};
    start = end;
  }
}

template <int D>
void ConstitutiveBatches<D>::init_state() {
  for (size_t m = 0; m < spans_.size(); ++m) {
    std::vector<double*> st;
    for (size_t k = 0; k < state_[m].size(); ++k) {
      int comps = model_.law(scene_.materials[m].law).info().fields[k].components;
      st.push_back(state_[m][k] + spans_[m].begin * comps);
    }
    model_.law(scene_.materials[m].law).constitutive->init_state(spans_[m].end - spans_[m].begin, st.data());
  }
}

template <int D>
void ConstitutiveBatches<D>::evaluate(const SphParticles<D>& p, bool commit, double dt) {
  const std::size_t width = std::max<std::size_t>(max_fields_, 1);
  scratch_.resize(static_cast<std::size_t>(omp_get_max_threads()) * width);
  for (size_t m = 0; m < spans_.size(); ++m) {
    const Span span = spans_[m];
    const ConstitutiveLaw& law = *model_.law(scene_.materials[m].law).constitutive;
    const auto& fields = model_.law(scene_.materials[m].law).info().fields;
    const std::size_t n = span.end - span.begin;
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t s = span.begin + b * kBlock, e = std::min(span.end, s + kBlock);
      double** state = scratch_.data() + static_cast<std::size_t>(omp_get_thread_num()) * width;
      for (size_t k = 0; k < fields.size(); ++k) state[k] = state_[m][k] + s * fields[k].components;
      ConstitutiveBatch batch;
      batch.n = e - s;
      batch.dt = dt;
      batch.commit = commit;
      batch.shear_rate = p.gamma + s;
      batch.normal_stress = p.sigma_n ? p.sigma_n + s : nullptr;
      batch.mu_app = p.mu + s;
      batch.yielded = p.yielded + s;
      batch.state = state;
      law.evaluate(batch);
    }
  }
}

template <int D>
void ConstitutiveBatches<D>::back_up() {
  std::size_t backed_up = 0;
  for (size_t m = 0; m < spans_.size(); ++m)
    for (size_t k = 0; k < state_[m].size(); ++k) {
      const int comps = model_.law(scene_.materials[m].law).info().fields[k].components;
      const double* from = state_[m][k] + spans_[m].begin * comps;
      const std::size_t len = (spans_[m].end - spans_[m].begin) * comps;
      backup_.resize(backed_up + len);
      std::copy(from, from + len, backup_.begin() + backed_up);
      backed_up += len;
    }
}

template <int D>
void ConstitutiveBatches<D>::restore() {
  std::size_t restored = 0;
  for (size_t m = 0; m < spans_.size(); ++m)
    for (size_t k = 0; k < state_[m].size(); ++k) {
      const int comps = model_.law(scene_.materials[m].law).info().fields[k].components;
      const std::size_t len = (spans_[m].end - spans_[m].begin) * comps;
      std::copy_n(backup_.begin() + restored, len, state_[m][k] + spans_[m].begin * comps);
      restored += len;
    }
}

template <int D>
std::vector<std::vector<double>> ConstitutiveBatches<D>::start_state() const {
  std::vector<std::vector<double>> saved;
  std::size_t offset = 0;
  for (size_t m = 0; m < spans_.size(); ++m)
    for (size_t k = 0; k < state_[m].size(); ++k) {
      const std::size_t comps = model_.law(scene_.materials[m].law).info().fields[k].components;
      const std::size_t len = (spans_[m].end - spans_[m].begin) * comps;
      std::vector<double> field(spans_[m].end * comps, 0.0);
      std::copy_n(backup_.begin() + offset, len, field.begin() + spans_[m].begin * comps);
      saved.push_back(std::move(field));
      offset += len;
    }
  return saved;
}

template <int D>
void ConstitutiveBatches<D>::restore_from(const std::vector<std::vector<double>>& saved, const std::vector<std::size_t>& now) {
  std::size_t f = 0;
  for (size_t m = 0; m < spans_.size(); ++m)
    for (size_t k = 0; k < state_[m].size(); ++k, ++f) {
      const std::size_t comps = model_.law(scene_.materials[m].law).info().fields[k].components;
      const std::vector<double>& field = saved[f];
      for (std::size_t s = 0; s < field.size() / comps; ++s)
        for (std::size_t c = 0; c < comps; ++c) state_[m][k][now[s] * comps + c] = field[s * comps + c];
    }
}

template <int D>
void WallLawBatches<D>::prepare(const BoundaryContext& ctx, double search_radius, bool implicit_viscosity) {
  for (auto& grp : groups_)
    if (grp.law) {
      grp.law->prepare(ctx);
      grp.per_particle = grp.law->input() == BoundaryInput::particles;
      implicit_drag_ |= grp.per_particle && implicit_viscosity;
      grp.range = std::min(grp.law->range(), search_radius);
    }
}

template <int D>
std::size_t WallLawBatches<D>::bytes() const {
  std::size_t b = (drag_.capacity() + drag_vel_.capacity()) * sizeof(double);
  for (const Scratch& s : scratch_) {
    for (const auto* v : {&s.off, &s.dist, &s.rv, &s.nrm, &s.rho, &s.mass, &s.mu, &s.out})
      for (const auto& w : *v) b += w.capacity() * sizeof(double);
    for (const auto& w : s.owner) b += w.capacity() * sizeof(std::uint32_t);
  }
  return b;
}

template <int D>
void WallLawBatches<D>::apply(const SphParticles<D>& p, const NeighborSearch& search, bool corrector) {
  const int nm = p.materials;
  const std::size_t n_fluid = p.fluid;
  const Domain& domain = scene_.domain;
  if (implicit_drag_ && corrector) drag_.assign(n_fluid * D, 0.0), drag_vel_.assign(n_fluid * D, 0.0);
  const std::size_t blocks = (n_fluid + kBlock - 1) / kBlock;
  const std::size_t ng = groups_.size();
  scratch_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  for (Scratch& s : scratch_)
    for (auto* v : {&s.off, &s.dist, &s.rv, &s.nrm, &s.rho, &s.mass, &s.mu, &s.out}) v->resize(ng);
  for (Scratch& s : scratch_) s.owner.resize(ng), s.nearest.resize(ng), s.nearest_r2.resize(ng);
#pragma omp parallel
  {
    Scratch& sc = scratch_[omp_get_thread_num()];
    auto &off = sc.off, &dist = sc.dist, &rv = sc.rv, &nrm = sc.nrm, &rho = sc.rho, &mass = sc.mass, &mu = sc.mu, &out = sc.out;
    auto& owner = sc.owner;
    // Per-particle laws: the nearest boundary particle of each group (and its squared distance).
    auto& nearest = sc.nearest;
    auto& nearest_r2 = sc.nearest_r2;
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      for (std::size_t g = 0; g < ng; ++g)
        off[g].clear(), dist[g].clear(), rv[g].clear(), nrm[g].clear(), rho[g].clear(), mass[g].clear(), mu[g].clear(),
            owner[g].clear();
      const std::size_t s = b * kBlock, e = std::min(n_fluid, s + kBlock);
      for (std::size_t i = s; i < e; ++i) {
        std::fill(nearest_r2.begin(), nearest_r2.end(), std::numeric_limits<double>::infinity());
        for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
          const std::uint32_t j = *it;
          if (j < n_fluid) continue;
          const std::size_t g = p.group[j] - nm;
          if (!groups_[g].law) continue;
          double d[3] = {0, 0, 0};
          for (int a = 0; a < D; ++a) d[a] = p.x[i * D + a] - p.x[j * D + a];
          domain.min_image(d);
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
            rv[g].push_back(p.v[i * D + a] - p.v[j * D + a]);
            nrm[g].push_back(p.normal[j * D + a]);
          }
          dist[g].push_back(r);
          rho[g].push_back(p.rho[i]);
          owner[g].push_back(static_cast<std::uint32_t>(i));
        }
        for (std::size_t g = 0; g < ng; ++g) {
          if (!groups_[g].per_particle || !std::isfinite(nearest_r2[g]) || (implicit_drag_ && !corrector)) continue;
          const std::uint32_t j = nearest[g];
          double d[3] = {0, 0, 0}, along = 0;
          for (int a = 0; a < D; ++a) d[a] = p.x[i * D + a] - p.x[j * D + a];
          domain.min_image(d);
          for (int a = 0; a < D; ++a) along += d[a] * p.normal[j * D + a];
          // Distance to the wall surface, as the no-slip mirror measures it (no_slip_factor).
          const double to_wall = along - p.wall_dist[j];
          if (to_wall >= groups_[g].range) continue;
          for (int a = 0; a < D; ++a) {
            rv[g].push_back(p.v[i * D + a] - p.v[j * D + a]);
            nrm[g].push_back(p.normal[j * D + a]);
          }
          dist[g].push_back(to_wall);
          rho[g].push_back(p.rho[i]);
          mass[g].push_back(p.m[i]);
          if (p.mu) mu[g].push_back(p.mu[i]);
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
          batch.viscosity = p.mu ? mu[g].data() : nullptr;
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
        if (groups_[g].per_particle && implicit_drag_) {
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
              const double vw = p.v[i * D + a] - rel[a];
              drag_[i * D + a] += f * (1 - n[a] * n[a]);
              drag_vel_[i * D + a] += f * (1 - n[a] * n[a]) * vw;
              for (int c = 0; c < D; ++c)
                if (c != a) p.acc[i * D + a] += f * n[a] * n[c] * rel[c];
            }
          }
          continue;
        }
        // Entries are in ascending i order: the sum per particle is in a fixed order.
        for (std::size_t k = 0; k < owner[g].size(); ++k)
          for (int a = 0; a < D; ++a) p.acc[owner[g][k] * D + a] += out[g][k * D + a];
      }
    }
  }
}

template class ConstitutiveBatches<2>;
template class ConstitutiveBatches<3>;
template class WallLawBatches<2>;
template class WallLawBatches<3>;

}  // namespace cf
