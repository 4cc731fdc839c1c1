// linear_rolling — the `linear` contact with rolling resistance: an elastic-plastic rolling spring
// (EPSD2: Iwashita & Oda 1998, Ai et al. 2011), k_r = k_s R², its moment capped at μ_r R |F_n|.
// The algebra is plugins/contact/linear/linear_kernel.hpp, shared with `linear`; a scene that needs
// no rolling resistance uses `linear` and keeps no rolling state. Spheres roll without it however
// rough they are, so a heap of them has a bounded angle of repose; μ_r stands for what the grains'
// shape and the paste between them resist rolling with.
//
// YAML (per entity, like `linear`; μ_r is combined by the minimum, like friction):
//   materials: {grains: {density: 2088, law: linear_rolling, normal_stiffness: 500, shear_stiffness: 200,
//                        friction: 0.2, rolling_friction: 0.1, normal_damping: 0.3, shear_damping: 0.1}}
#include <memory>

#include "../linear/linear_kernel.hpp"
#include "plugin/plugin_api.hpp"

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::contact;
  info.name = "linear_rolling";
  info.version = "1.0";
  info.summary = "linear spring-dashpot contact with Coulomb slip and an elastic-plastic rolling resistance";
  info.formula =
      "as linear: F_n = k_n delta + c_n u_n; F_t = -k_s xi - c_s v_t, |F_t| <= f |F_n|; and a rolling moment "
      "M_r -= k_r omega_r dt, k_r = k_s R^2, |M_r| <= mu_r R |F_n|, omega_r = omega_i - omega_j less its twist "
      "part, R the effective radius (EPSD2)";
  info.params = cf::linear::schema();
  info.params.push_back(cf::ParamSpec::number("rolling_friction", "", "mu_r, rolling resistance coefficient: |M_r| <= mu_r R |F_n|")
                            .at_least(0)
                            .combined_by(cf::ParamSpec::Combine::min));
  info.fields = {cf::linear::shear_spring_field(),
                 cf::FieldSpec{.name = "rolling_moment",
                               .components = cf::FieldSpec::kSpin,
                               .output = false,
                               .restart = true,
                               .description = "M_r, moment of the rolling spring on i, N m"}};
  info.make_contact = [](const cf::ParamValues& v) -> std::unique_ptr<cf::ContactLaw> {
    cf::linear::Params p = cf::linear::params_from(v);
    p.rolling_friction = v["rolling_friction"];
    return std::make_unique<cf::linear::Law<true>>(p);
  };
  registrar.add(std::move(info));
}
