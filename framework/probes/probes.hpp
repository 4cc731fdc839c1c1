// Measurements taken during a run. A probe samples the particle store at the scene's probe
// interval into rows (kept in memory, written as CSV, carried by checkpoints) and, at the end,
// turns its rows into metrics and, for verification scenes, errors against a reference.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/particle_store.hpp"
#include "scene/run_model.hpp"

namespace cf {

class Probe {
 public:
  virtual ~Probe() = default;
  const std::string& name() const { return name_; }
  virtual std::vector<std::string> columns() const = 0;
  // n_fluid: Method::material_particle_count(), the particles of the materials (SPH fluid, DEM
  // grains), stored first.
  virtual void sample(const ParticleStore& store, std::size_t n_fluid, double t) = 0;
  // Adds metrics (name → number) and errors ({name, norm, value, reference}) to the summary.
  virtual void finish(nlohmann::json& metrics, nlohmann::json& errors) const = 0;
  // Called once the method has declared the particle fields: a probe that reads a field the scene
  // does not have says so here, before the run (an input error).
  virtual void check_fields(const ParticleStore& /*store*/) const {}
  // A line for the progress display, empty if the probe has nothing to say.
  virtual std::string status() const { return {}; }
  // Non-empty when the probe's criterion ends the run (the spreading stopped, the front stopped):
  // why, for the summary. Decided from the rows alone, so a resumed run ends where the run would.
  virtual std::string stop_reason() const { return {}; }
  // A line for stdout after the latest sample (e.g. the front every 0.25 s), empty if none is due.
  virtual std::string log_line() const { return {}; }
  // What the probe found, one line printed on stdout when the run ends; empty for none.
  virtual std::string final_line() const { return {}; }

  std::vector<std::vector<double>>& rows() { return rows_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  std::string csv() const;

 protected:
  std::string name_;
  std::vector<std::vector<double>> rows_;
};

// Builds the probes the scene asks for; unknown parameters are input errors.
std::vector<std::unique_ptr<Probe>> make_probes(const RunModel& model);

}  // namespace cf
