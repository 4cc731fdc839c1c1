// Reading a declared parameter (ParamSpec): the one reader of plugin parameters and probe values,
// so that both take units the same way and report a value out of range the same way.
#pragma once

#include <string>

#include "plugin/plugin_api.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

// The declared range as text: "> 0", ">= 0", "in [0, 1]", ...
std::string range_text(const ParamSpec& p);
bool in_range(const ParamSpec& p, double v);
// The value at v: for a choice, the index of its word; else a quantity in p.unit (plain numbers are
// SI), checked against p's range: "NAME must be RANGE UNIT, got TEXT (DESCRIPTION)".
double read_param(const YamlCursor& v, const ParamSpec& p);

}  // namespace cf
