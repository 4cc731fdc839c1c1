// Particle snapshots as VTK XML PolyData (.vtp), collected in a .pvd series for ParaView, both
// written with VTK's own writers (the .pvd is a small XML index written here).
#pragma once

#include <string>
#include <vector>

#include "core/particle_store.hpp"

namespace cf {

class VtkSeries {
 public:
  VtkSeries(std::string dir, std::string stem, int dim);
  // Writes every field declared with output = true; returns the file name.
  std::string write(const ParticleStore& store, double time);
  // Entries already written (restored on resume).
  std::vector<std::pair<double, std::string>>& entries() { return entries_; }
  void write_index() const;

 private:
  std::string dir_, stem_;
  int dim_;
  std::vector<std::pair<double, std::string>> entries_;
};

// Writes one snapshot to `path` (atomically).
void write_vtp(const std::string& path, const ParticleStore& store, int dim);

}  // namespace cf
