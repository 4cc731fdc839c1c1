// linear — Hookean spring–dashpot contact with tangential history and Coulomb slip (dissertation §4.2.2); the
// algebra is linear_kernel.hpp. Dashpots c = 2 C sqrt(m_eff k) from critical-damping ratios C_n, C_s
// (PFC's reading of Table 4.2), or C_n from a restitution coefficient e: C_n = −ln e / sqrt(π² + ln² e).
//
// YAML (per entity; combined per contact by dem.combine, or given per pair under contacts:):
//   materials: {grains: {density: 2088, law: linear, normal_stiffness: 500, shear_stiffness: 200,
//                        friction: 0.2, normal_damping: 0.3, shear_damping: 0.1}}
#include <memory>

#include "linear_kernel.hpp"
#include "plugin/plugin_api.hpp"

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::contact;
  info.name = "linear";
  info.version = "1.0";
  info.summary = "linear spring-dashpot contact with tangential history and Coulomb slip";
  info.formula =
      "F_n = k_n delta + c_n u_n; F_t = -k_s xi - c_s v_t, |F_t| <= f |F_n|, xi the incremental shear "
      "displacement rotated into the tangent plane; c = 2 C sqrt(m_eff k), or C_n from a restitution e: "
      "C_n = -ln e / sqrt(pi^2 + ln^2 e)";
  info.params = cf::linear::schema();
  info.fields = {cf::linear::shear_spring_field()};
  info.make_contact = [](const cf::ParamValues& p) -> std::unique_ptr<cf::ContactLaw> {
    return std::make_unique<cf::linear::Law<false>>(cf::linear::params_from(p));
  };
  registrar.add(std::move(info));
}
