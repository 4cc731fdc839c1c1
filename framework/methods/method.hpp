// What the run loop needs of a particle method (SPH now; DEM shares the same loop).
#pragma once

#include <cstdint>
#include <map>

#include <nlohmann/json_fwd.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "core/particle_store.hpp"

namespace cf {

// The method's own scalars that a checkpoint must carry beside the particle fields.
struct MethodClock {
  double time = 0;
  double dt = 0;
  std::int64_t step = 0;
};

struct StepStats {
  double dt = 0;
  std::string limiter;  // which condition set the step: "acoustic", "force", "viscous", "dt_max", "end"
  std::vector<std::string> warnings;  // found in this step; the runner logs them and keeps them for summary.json
};

class Method {
 public:
  virtual ~Method() = default;
  // Declares the fields, creates the particles, initialises them.
  virtual void setup(ParticleStore& store) = 0;
  // Start of a step: rebuilds the neighbour list (reordering the particles) if they moved too far.
  // Returns true if it did. The positions the list was built from are a restart field, so a
  // resumed run rebuilds the same list and continues bit for bit from any step.
  virtual bool begin_step(ParticleStore& store) = 0;
  // Advances one step; throws UnstableError with a diagnostic naming the step, the particle and
  // the quantity, with the store put back to the last good state.
  virtual StepStats advance(ParticleStore& store) = 0;
  // Called before setup() when the set-up stages that take a run of their own (a settle stage) are
  // not wanted: a resumed run loads their result from its checkpoint; --explain and validate only
  // look at the scene.
  virtual void skip_set_up_stages() {}
  // Called after a checkpoint was loaded into the store, with the figures saved_state() gave.
  virtual void resume(ParticleStore& store) = 0;
  virtual void restore_state(const std::map<std::string, double>& /*saved*/) {}
  // Figures of set-up stages that a checkpoint carries (they are reported in every later summary).
  virtual std::map<std::string, double> saved_state() const { return {}; }
  // State outside the particle store that a checkpoint carries (DEM contacts), as named byte
  // arrays; restore_arrays() receives them before resume(). They are part of the state hash.
  virtual std::map<std::string, std::string> saved_arrays() const { return {}; }
  virtual void restore_arrays(const std::map<std::string, std::string>& /*saved*/) {}
  virtual MethodClock& clock() = 0;
  virtual void explain(std::ostream& out) const = 0;
  // Memory held outside the particle store (neighbour lists, per-thread sums, contact state), by part.
  virtual std::map<std::string, std::size_t> memory_parts() const = 0;
  std::size_t auxiliary_bytes() const {
    std::size_t b = 0;
    for (const auto& [part, bytes] : memory_parts()) b += bytes;
    return b;
  }
  // The particles of the scene's materials (SPH fluid, DEM grains), stored first; those after them
  // are walls' particles (SPH boundary particles).
  virtual std::size_t material_particle_count() const = 0;
  // The method's own end-of-run figures for summary.json's metrics (DEM: energies, contacts).
  virtual std::map<std::string, double> metrics() const { return {}; }
  // How many particles of each kind, for summary.json's `particles` (e.g. fluid and boundary, or
  // grains); the total is the store's size.
  virtual std::map<std::string, std::size_t> particle_counts() const = 0;
  // Counters of the run so far that a checkpoint carries (an implicit solve's iterations), and the
  // sections of summary.json the method adds from them.
  virtual std::map<std::string, std::int64_t> counters() const { return {}; }
  virtual void restore_counters(const std::map<std::string, std::int64_t>& /*saved*/) {}
  virtual void report(nlohmann::json& /*summary*/) const {}
  // Set-up findings the user must see (printed at the start, in summary.json's warnings).
  virtual std::vector<std::string> warnings() const { return {}; }
};

}  // namespace cf
