// The pieces of the scene schema that the methods' own sections (sph:, dem:) share with the rest of
// the file: shapes, prescribed motions and plugin uses, read with the scene's error style.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "geometry/shapes.hpp"
#include "scene/scene.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

// The shape keys of a region or wall: box, cylinder, cone, polygon, plane, walls (SPH wall layers).
extern const std::vector<std::string> kShapeKeys;

// The shape under `key` of `region`; `wall`: a DEM wall's surface (cylinders and cones may be open).
std::shared_ptr<Shape> parse_shape(const YamlCursor& region, const std::string& key, int dim, bool wall = false);
// A list of {until, velocity} segments.
VelocityProgram parse_motion(const YamlCursor& c, int dim);
// The plugin `law:` of mapping c, its parameters being every key of c but `reserved`.
PluginUse plugin_use(const YamlCursor& c, PluginKind kind, const std::vector<std::string>& reserved);

}  // namespace cf
