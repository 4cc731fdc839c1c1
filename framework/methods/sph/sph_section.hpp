// The scene's `sph:` section: the SPH method's own settings (resolution, sound speed, step, the
// implicit viscous solver).
#pragma once

#include "scene/scene.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

// Reads top's `sph:` (required) into s.sph.
void parse_sph_section(const YamlCursor& top, Scene& s);

}  // namespace cf
