// The standing-time model of the td-DEM (dissertation 4.3): how many particles are
// clumped by hydrates (N_h), how many are flocculated (N_f), and the parallel-bond stiffnesses
// k_n(t), k_s(t) after a mortar has stood for a time t at temperature T.
//
// It is evaluated once, before the flow, at the scene's standing time; the DEM method turns N_h
// into clumps (clump_seeding.hpp) and hands k_n(t), k_s(t) to the parallel bonds. Why this is part
// of the DEM configuration rather than a plugin: framework/methods/dem/STANDING_TIME.md.
//
// Units are SI: times in seconds (the formulas 4-24..4-28 need seconds; in minutes N_f/N goes
// negative), N a number concentration in 1/m³, bond stiffnesses per unit area in N/m³.
// Temperatures are in °C, as the dissertation's inputs are; each formula converts as printed.
#pragma once

#include <string>
#include <vector>

namespace cf::dem {

inline constexpr double kGasConstant = 8.3144;          // R, J/(mol K), the dissertation's value
inline constexpr double kBoltzmann = 1.380649e-23;      // k, J/K (exact, SI 2019)

// exp[E/R (1/293 − 1/(273 + T))]: the Arrhenius factor of the equivalent age, with the
// dissertation's 293 K reference and its 273 offset (4-14). The check value N_h/N = 0.0819 at
// 26 min needs the offset as printed (273.15 gives 0.0826).
double arrhenius_factor(double activation_energy, double temperature_c);

// (4-14) t_e = t · exp[E/R (1/293 − 1/(273 + T))].
double equivalent_age(double t, double activation_energy, double temperature_c);

// (4-16), corrected (the source drops (1 − …)): f_e = 1 − 1.05 P_FA (1 − P_FA,CaO/0.40) + 0.40 P_slag.
// Fractions by mass: fly-ash and slag replacement ratios, CaO content of the fly ash.
double admixture_factor(double fly_ash_fraction, double fly_ash_cao_fraction, double slag_fraction);

// (4-15) Schindler (2004): E = 22100 f_e P_C3A^0.30 P_C4AF^0.25 B^0.35, J/mol, with B the Blaine
// specific surface of the binder in m²/kg.
double activation_energy(double f_e, double c3a_fraction, double c4af_fraction, double blaine_m2_per_kg);

// (4-20) α(t) = 0.15 (t/t_i)(W/CM) exp[E/R (1/293 − 1/(273 + T))], t_i the initial setting time
// at 20 °C. Linear in t: the dormant period only.
double hydration_degree(double t, double setting_time, double water_binder, double activation_energy,
                        double temperature_c);

// (4-22) c = (1/0.15)(CM/W): N_h = c N α(t), so that N_h = N at initial setting.
double clump_constant(double water_binder);

// (4-25) N_d/N = 3η / (8 k T t N + 3η), with N_d0 = N; T in kelvin here (T_c + 273.15).
double dispersed_fraction(double t, double number_concentration, double temperature_c, double water_viscosity);

// Everything the model needs for one mortar (Table 4.3, with Table 4.2's base stiffnesses).
struct StandingTimeInputs {
  double temperature_c = 0;         // T, °C
  double activation_energy = 0;     // E, J/mol
  double setting_time = 0;          // t_i, s: initial setting at 20 °C
  double water_binder = 0;          // W/CM (Table 3.1); only α(t) itself depends on it
  double number_concentration = 0;  // N = N_d0, 1/m³
  double water_viscosity = 0;       // η of the mixing water, Pa·s
  double kn0 = 0, ks0 = 0;          // bond stiffnesses per area at t = 0, N/m³
  double dkn = 0, dks = 0;          // Δk^pb: their growth at full flocculation, N/m³
  // Origin of the hydration clock, s: α, N_h and the c·α term of N_f use max(t − origin, 0).
  // Ambiguous in the source: 4.5.1 says there are no clumps at the first test (6 min) while (4-23)
  // gives N_h/N = 0.019 there; origin = 360 s reproduces the text, 0 (default) the formula.
  // Flocculation (N_d) always starts at mixing.
  double clock_origin = 0;
};

// Throws cf::InputError naming the first out-of-range input.
void validate(const StandingTimeInputs& in);

// (4-23) N_h/N = c α(t) = (t'/t_i) exp[E/R (1/293 − 1/(273 + T))], t' = max(t − origin, 0),
// capped at 1: at initial setting every particle is clumped (4-22), and never more.
double clumped_fraction(const StandingTimeInputs& in, double t);

// (4-26) N_f/N = 1 − c α(t) − N_d/N, clipped at 0 (for series 1 it turns negative after ~164 min).
double flocculated_fraction(const StandingTimeInputs& in, double t);

// The model's state at standing time t.
struct StandingTimeState {
  double equivalent_age;       // t_e, s (4-14)
  double hydration_degree;     // α (4-20), on the shifted hydration clock
  double clumped_fraction;     // N_h/N (4-23)
  double dispersed_fraction;   // N_d/N (4-25)
  double flocculated_fraction; // N_f/N (4-26), ≥ 0
  double kn, ks;               // (4-27, 4-28) k(t) = (N_f/N) Δk^pb + k_0, N/m³
};

// Validates, then evaluates every formula at standing time t (s, ≥ 0).
StandingTimeState evaluate(const StandingTimeInputs& in, double t);

// A named mortar of the dissertation: series 1–4 of Table 4.3 (merged cells spread over the rows they cover).
struct MortarPreset {
  std::string name;         // "series_1" .. "series_4"
  std::string description;
  StandingTimeInputs inputs;  // E from the table, not from (4-15)
  double f_e;               // the table's admixture factor (it sets E through 4-15)
  double c3a_fraction, c4af_fraction, blaine_m2_per_kg;
  double test_interval;     // s, between the funnel tests (the first at 6 min)
};

const std::vector<MortarPreset>& mortar_presets();
// Throws cf::InputError listing the valid names (and the nearest) for an unknown one.
const MortarPreset& mortar_preset(const std::string& name);

}  // namespace cf::dem
