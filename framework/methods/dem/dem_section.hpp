// The DEM's parts of a scene: its `dem:` section (walls, contacts, clumps, the standing-time
// set-up) and the particles of its regions (radii, lattice or given centres).
#pragma once

#include "scene/scene.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

// Reads top's `dem:` (required) into s.dem; the materials and the settle stage are read already.
void parse_dem_section(const YamlCursor& top, Scene& s);
// The DEM keys of one region of `regions:`.
void parse_dem_region(const YamlCursor& r, RegionSpec& spec, const Scene& s);

}  // namespace cf
