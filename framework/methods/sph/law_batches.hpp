// The plugin calls of the SPH step: constitutive laws on spans of one material's particles and wall
// laws on batches of fluid–wall pairs or wall-adjacent fluid particles, one call per batch of
// kBlock particles, never per particle or pair. Each component owns its per-thread scratch, so a
// step allocates nothing.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/particle_store.hpp"
#include "methods/sph/particles.hpp"
#include "neighbors/neighbor_search.hpp"

namespace cf {

constexpr std::size_t kBlock = 512;  // particles per plugin batch

// The materials' laws, their declared state fields and the span of particles of each material.
template <int D>
class ConstitutiveBatches {
 public:
  explicit ConstitutiveBatches(const RunModel& model) : model_(model), scene_(model.scene()) {}
  void declare(ParticleStore& store);
  void bind(ParticleStore& store);
  // After a reorder of the particles (which keeps materials contiguous): each material's span.
  void update_spans(const SphParticles<D>& p);
  void init_state();
  // μ_app and yielded from γ̇ (and σ_n); commit advances each law's state by dt.
  void evaluate(const SphParticles<D>& p, bool commit, double dt);
  // The laws' state at the start of the step, put back with x, v and ρ when a step goes unstable.
  void back_up();
  void restore();
  // The laws' state at the start of the step (the back-up), field by field over every particle in
  // the current order: what a restore_from() can put back after the particles were reordered.
  std::vector<std::vector<double>> start_state() const;
  // Puts saved (start_state()) back; particle k of the saved order is now at index now[k].
  void restore_from(const std::vector<std::vector<double>>& saved, const std::vector<std::size_t>& now);
  std::size_t bytes() const { return (backup_.capacity() + scratch_.capacity()) * sizeof(double); }

 private:
  struct Span {
    std::size_t begin = 0, end = 0;
  };
  const RunModel& model_;
  const Scene& scene_;
  std::vector<std::vector<std::string>> fields_;  // per material: store names of its state
  std::vector<std::vector<double*>> state_;       // per material: its state arrays
  std::vector<Span> spans_;
  std::vector<double> backup_;
  std::vector<double*> scratch_;  // per thread: one batch's state pointers
  std::size_t max_fields_ = 0;
};

// The wall groups' laws. Pair laws act on fluid–boundary pairs within the law's range; per-particle
// laws on each fluid particle within range of its group's surface, seen through its nearest
// boundary particle of the group.
template <int D>
class WallLawBatches {
 public:
  WallLawBatches(const RunModel& model, std::vector<BoundaryGroup>& groups)
      : model_(model), scene_(model.scene()), groups_(groups) {
    for (const auto& g : groups_) any_ |= g.law != nullptr;
  }
  // Tells each law the scene (BoundaryContext) and whether its traction goes into an implicit
  // viscous solve.
  void prepare(const BoundaryContext& ctx, double search_radius, bool implicit_viscosity);
  bool any() const { return any_; }
  bool implicit_drag() const { return implicit_drag_; }
  // Adds the laws' accelerations to p.acc. With implicit_drag(), the corrector (corrector = true)
  // hands the per-particle laws to the viscous solve instead, as drag() and drag_velocity(); the
  // predictor skips them (the last solve's viscous acceleration carries their effect).
  void apply(const SphParticles<D>& p, const NeighborSearch& search, bool corrector);
  // Per fluid particle and component: the drag coefficient per unit mass f (1 − n_a²) (1/s) and
  // that coefficient times the wall's velocity.
  const double* drag() const { return drag_.data(); }
  const double* drag_velocity() const { return drag_vel_.data(); }
  std::size_t bytes() const;

 private:
  struct Scratch {  // per thread, per group: one block's batch
    std::vector<std::vector<double>> off, dist, rv, nrm, rho, mass, mu, out;
    std::vector<std::vector<std::uint32_t>> owner;
    std::vector<std::uint32_t> nearest;
    std::vector<double> nearest_r2;
  };
  const RunModel& model_;
  const Scene& scene_;
  std::vector<BoundaryGroup>& groups_;
  bool any_ = false, implicit_drag_ = false;
  std::vector<double> drag_, drag_vel_;
  std::vector<Scratch> scratch_;
};

}  // namespace cf
