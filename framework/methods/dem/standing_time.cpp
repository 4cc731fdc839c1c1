#include "methods/dem/standing_time.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace cf::dem {

namespace {

constexpr double kMinute = 60.0;

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("standing-time model: " + what);
}

}  // namespace

double arrhenius_factor(double activation_energy, double temperature_c) {
  return std::exp(activation_energy / kGasConstant * (1.0 / 293.0 - 1.0 / (273.0 + temperature_c)));
}

double equivalent_age(double t, double activation_energy, double temperature_c) {
  return t * arrhenius_factor(activation_energy, temperature_c);
}

double admixture_factor(double fly_ash_fraction, double fly_ash_cao_fraction, double slag_fraction) {
  return 1.0 - 1.05 * fly_ash_fraction * (1.0 - fly_ash_cao_fraction / 0.40) + 0.40 * slag_fraction;
}

double activation_energy(double f_e, double c3a_fraction, double c4af_fraction, double blaine_m2_per_kg) {
  return 22100.0 * f_e * std::pow(c3a_fraction, 0.30) * std::pow(c4af_fraction, 0.25) *
         std::pow(blaine_m2_per_kg, 0.35);
}

double hydration_degree(double t, double setting_time, double water_binder, double activation_energy,
                        double temperature_c) {
  return 0.15 * (t / setting_time) * water_binder * arrhenius_factor(activation_energy, temperature_c);
}

double clump_constant(double water_binder) { return 1.0 / (0.15 * water_binder); }

double dispersed_fraction(double t, double number_concentration, double temperature_c, double water_viscosity) {
  const double kelvin = temperature_c + 273.15;
  const double three_eta = 3.0 * water_viscosity;
  return three_eta / (8.0 * kBoltzmann * kelvin * t * number_concentration + three_eta);
}

void validate(const StandingTimeInputs& in) {
  require(in.temperature_c > -273.0, "temperature must be above -273 °C");
  require(in.activation_energy >= 0, "activation_energy must be >= 0 J/mol");
  require(in.setting_time > 0, "setting_time must be > 0 s");
  require(in.water_binder > 0, "water_binder must be > 0");
  require(in.number_concentration > 0, "number_concentration must be > 0 1/m^3");
  require(in.water_viscosity > 0, "water_viscosity must be > 0 Pa.s");
  require(in.kn0 >= 0 && in.ks0 >= 0, "base bond stiffnesses kn0, ks0 must be >= 0 N/m^3");
  require(in.kn0 + in.dkn >= 0 && in.ks0 + in.dks >= 0,
          "kn0 + dkn and ks0 + dks must be >= 0 N/m^3 (the stiffness at full flocculation)");
  require(in.clock_origin >= 0, "clock_origin must be >= 0 s");
}

namespace {

double hydration_time(const StandingTimeInputs& in, double t) { return std::max(t - in.clock_origin, 0.0); }

}  // namespace

double clumped_fraction(const StandingTimeInputs& in, double t) {
  // c·α with c = 1/(0.15 W/CM): W/CM cancels, leaving (4-23).
  const double f = hydration_time(in, t) / in.setting_time * arrhenius_factor(in.activation_energy, in.temperature_c);
  return std::min(f, 1.0);
}

double flocculated_fraction(const StandingTimeInputs& in, double t) {
  const double nd = dispersed_fraction(t, in.number_concentration, in.temperature_c, in.water_viscosity);
  return std::max(1.0 - clumped_fraction(in, t) - nd, 0.0);
}

StandingTimeState evaluate(const StandingTimeInputs& in, double t) {
  validate(in);
  require(t >= 0, "standing time must be >= 0 s");
  StandingTimeState s{};
  s.equivalent_age = equivalent_age(t, in.activation_energy, in.temperature_c);
  s.hydration_degree =
      hydration_degree(hydration_time(in, t), in.setting_time, in.water_binder, in.activation_energy, in.temperature_c);
  s.clumped_fraction = clumped_fraction(in, t);
  s.dispersed_fraction = dispersed_fraction(t, in.number_concentration, in.temperature_c, in.water_viscosity);
  s.flocculated_fraction = flocculated_fraction(in, t);
  s.kn = s.flocculated_fraction * in.dkn + in.kn0;
  s.ks = s.flocculated_fraction * in.dks + in.ks0;
  return s;
}

namespace {

// Table 4.3 with its merged cells spread over the rows they cover, with W/CM from
// Table 3.1 and the base stiffnesses of Table 4.2 (5500 and 600 N/m³, taken as SI per area).
MortarPreset series(const std::string& name, const std::string& description, double water_binder, double e,
                    double setting_min, double f_e, double interval_min, double dkn, double dks) {
  MortarPreset p;
  p.name = name;
  p.description = description;
  p.inputs.temperature_c = 22;
  p.inputs.activation_energy = e;
  p.inputs.setting_time = setting_min * kMinute;
  p.inputs.water_binder = water_binder;
  p.inputs.number_concentration = 1e13;
  p.inputs.water_viscosity = 0.001;
  p.inputs.kn0 = 5500;
  p.inputs.ks0 = 600;
  p.inputs.dkn = dkn;
  p.inputs.dks = dks;
  p.f_e = f_e;
  p.c3a_fraction = 0.09;
  p.c4af_fraction = 0.09;
  p.blaine_m2_per_kg = 335;
  p.test_interval = interval_min * kMinute;
  return p;
}

}  // namespace

const std::vector<MortarPreset>& mortar_presets() {
  static const std::vector<MortarPreset> presets = {
      series("series_1", "mortar No.1, W/B 0.48, no mineral admixture (Table 4.3)", 0.48, 44977, 360, 1.0, 20, 2000, 800),
      series("series_2", "mortar No.2, W/B 0.50, no mineral admixture (Table 4.3)", 0.50, 44977, 360, 1.0, 5, 3000, 500),
      series("series_3", "mortar No.3, W/B 0.50, 20 % fly ash (Table 4.3)", 0.50, 36593, 420, 0.8, 5, 3000, 500),
      series("series_4", "mortar No.4, W/B 0.50, 50 % blast-furnace slag (Table 4.3)", 0.50, 53972, 480, 1.2, 10, 3000,
             500),
  };
  return presets;
}

const MortarPreset& mortar_preset(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& p : mortar_presets()) {
    if (p.name == name) return p;
    names.push_back(p.name);
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string near = nearest(name, names);
  throw InputError("standing-time model: unknown mortar preset '" + name + "'" +
                   (near.empty() ? "" : " (did you mean '" + near + "'?)") + "; valid: " + list);
}

}  // namespace cf::dem
