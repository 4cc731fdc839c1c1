// clump — the hydration bond of dissertation §4.2.2: a rigid, unbreakable link between particles. It computes
// no force: a scene's dem.clumps name it, and the DEM method merges each listed group into one
// rigid body (mass the sum, inertia tensor of the group, quaternion orientation) whose internal
// contacts are never computed; the members meet other particles through the pair's contact law.
//
// YAML:   dem: {clumps: {law: clump, members: [[0, 1, 2], [7, 8]]}}
#include "plugin/plugin_api.hpp"

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::contact;
  info.name = "clump";
  info.version = "1.0";
  info.summary = "rigid, unbreakable link: the listed particles move as one rigid body";
  info.formula =
      "M = sum m_i; X = sum m_i x_i / M; I = sum [2/5 m_i r_i^2 1 + m_i (|d_i|^2 1 - d_i d_i^T)], d_i = x_i - X; "
      "members move as x_i = X + R(q) o_i";
  info.contact_role = cf::ContactRole::rigid_link;
  registrar.add(std::move(info));
}
