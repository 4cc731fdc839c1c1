// Standing-time model (dissertation 4.3): check values of (4-14)..(4-28) with the Table 4.3 inputs. Each
// tolerance is half a unit in the last printed digit — the rounding of the printed value.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "methods/dem/standing_time.hpp"

namespace {

using namespace cf::dem;

constexpr double kMin = 60.0;

const StandingTimeInputs& series1() { return mortar_preset("series_1").inputs; }

}  // namespace

TEST(StandingTime, ActivationEnergyOfThePlainCementIs44977) {
  // (4-15) with f_e = 1, P_C3A = P_C4AF = 0.09, B = 335 m²/kg; printed 44977 J/mol.
  EXPECT_NEAR(activation_energy(1.0, 0.09, 0.09, 335), 44977, 0.5);
}

TEST(StandingTime, CorrectedAdmixtureFactorGivesTheTableValues) {
  // Series 3: 20 % fly ash with 4 % CaO -> 0.811 (corrected (4-16): the source drops the (1 - CaO/0.40) factor).
  EXPECT_NEAR(admixture_factor(0.2, 0.04, 0.0), 0.811, 0.0005);
  // The text's uncorrected form, 1 - 1.05 P_FA P_CaO/0.40 = 0.979, is what the erratum rules out.
  EXPECT_GT(std::abs(admixture_factor(0.2, 0.04, 0.0) - 0.979), 0.1);
  // Series 4: 50 % slag -> printed 1.2.
  EXPECT_NEAR(admixture_factor(0.0, 0.0, 0.5), 1.2, 0.05);
  EXPECT_DOUBLE_EQ(admixture_factor(0.0, 0.0, 0.0), 1.0);
}

TEST(StandingTime, PresetEnergiesAgreeWithFormulaWhereTheTableDoes) {
  // Series 1, 2 and 4: the table's E is (4-15) with the table's f_e, to the printed joule.
  for (const char* name : {"series_1", "series_2", "series_4"}) {
    const MortarPreset& p = mortar_preset(name);
    EXPECT_NEAR(activation_energy(p.f_e, p.c3a_fraction, p.c4af_fraction, p.blaine_m2_per_kg),
                p.inputs.activation_energy, 0.5 + 1e-5 * p.inputs.activation_energy)
        << name;
  }
  // Series 3's 36593 matches neither f_e = 0.8 (35982) nor 0.811 (36476): the preset keeps the
  // table's value (Table 4.3), which these two checks pin down.
  const MortarPreset& s3 = mortar_preset("series_3");
  EXPECT_DOUBLE_EQ(s3.inputs.activation_energy, 36593);
  EXPECT_GT(std::abs(activation_energy(0.811, 0.09, 0.09, 335) - 36593), 100);
}

TEST(StandingTime, PresetsHoldTable43) {
  struct Row {
    const char* name;
    double e, ti_min, fe, interval_min, dkn, dks, wb;
  };
  const Row rows[] = {{"series_1", 44977, 360, 1.0, 20, 2000, 800, 0.48},
                      {"series_2", 44977, 360, 1.0, 5, 3000, 500, 0.50},
                      {"series_3", 36593, 420, 0.8, 5, 3000, 500, 0.50},
                      {"series_4", 53972, 480, 1.2, 10, 3000, 500, 0.50}};
  ASSERT_EQ(mortar_presets().size(), 4u);
  for (const Row& r : rows) {
    SCOPED_TRACE(r.name);
    const MortarPreset& p = mortar_preset(r.name);
    EXPECT_EQ(p.inputs.activation_energy, r.e);
    EXPECT_EQ(p.inputs.setting_time, r.ti_min * kMin);
    EXPECT_EQ(p.f_e, r.fe);
    EXPECT_EQ(p.test_interval, r.interval_min * kMin);
    EXPECT_EQ(p.inputs.dkn, r.dkn);
    EXPECT_EQ(p.inputs.dks, r.dks);
    EXPECT_EQ(p.inputs.water_binder, r.wb);
    EXPECT_EQ(p.inputs.temperature_c, 22);
    EXPECT_EQ(p.inputs.number_concentration, 1e13);
    EXPECT_EQ(p.inputs.water_viscosity, 0.001);
    EXPECT_EQ(p.inputs.kn0, 5500);
    EXPECT_EQ(p.inputs.ks0, 600);
    EXPECT_EQ(p.inputs.clock_origin, 0);
  }
}

TEST(StandingTime, UnknownPresetIsRejectedWithTheValidNames) {
  try {
    mortar_preset("series_5");
    FAIL() << "no exception";
  } catch (const cf::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("series_5"), std::string::npos) << m;
    EXPECT_NE(m.find("series_1, series_2, series_3, series_4"), std::string::npos) << m;
  }
}

TEST(StandingTime, EquivalentAgeAtTheReferenceTemperatureIsTheAge) {
  // 1/293 - 1/(273 + 20) = 0: no correction at 20 °C; above it the age runs faster.
  EXPECT_DOUBLE_EQ(equivalent_age(1000, 44977, 20), 1000);
  EXPECT_NEAR(equivalent_age(1000, 44977, 22), 1000 * std::exp(44977 / 8.3144 * (1.0 / 293 - 1.0 / 295)), 1e-9);
  EXPECT_LT(equivalent_age(1000, 44977, 18), 1000);
}

TEST(StandingTime, ClumpedFractionOfSeries1) {
  // Worked check of (4-23): N_h/N = 0.0819 at 26 min and 0.1448 at 46 min (T = 22 °C, t_i = 360 min).
  EXPECT_NEAR(clumped_fraction(series1(), 26 * kMin), 0.0819, 0.00005);
  EXPECT_NEAR(clumped_fraction(series1(), 46 * kMin), 0.1448, 0.00005);
}

TEST(StandingTime, HydrationDegreeTimesTheClumpConstantIsTheClumpedFraction) {
  // (4-21)..(4-23): c α(t) = N_h/N whatever W/CM is; α at initial setting (20 °C) is 0.15 W/CM (4-18).
  StandingTimeInputs in = series1();
  for (double wb : {0.40, 0.48, 0.55}) {
    in.water_binder = wb;
    const StandingTimeState s = evaluate(in, 26 * kMin);
    EXPECT_NEAR(clump_constant(wb) * s.hydration_degree, s.clumped_fraction, 1e-15) << wb;
    EXPECT_NEAR(hydration_degree(in.setting_time, in.setting_time, wb, in.activation_energy, 20), 0.15 * wb, 1e-15);
  }
}

TEST(StandingTime, ClumpedFractionCapsAtOneAtInitialSetting) {
  StandingTimeInputs in = series1();
  in.temperature_c = 20;  // no Arrhenius correction: N_h = N exactly at t = t_i
  EXPECT_DOUBLE_EQ(clumped_fraction(in, 0.5 * in.setting_time), 0.5);
  EXPECT_DOUBLE_EQ(clumped_fraction(in, in.setting_time), 1.0);
  EXPECT_DOUBLE_EQ(clumped_fraction(in, 2 * in.setting_time), 1.0);
}

TEST(StandingTime, DispersedFractionCheckValues) {
  // (4-24, 4-25) with Table 4.3's N = 1e13 1/m³, η = 0.001 Pa·s, and T = 295.15 K.
  const double minutes[] = {6, 11, 16, 21, 26, 36, 46};
  const double printed[] = {0.962, 0.933, 0.906, 0.880, 0.855, 0.810, 0.769};
  for (int k = 0; k < 7; ++k)
    EXPECT_NEAR(dispersed_fraction(minutes[k] * kMin, 1e13, 22, 0.001), printed[k], 0.0005) << minutes[k] << " min";
  EXPECT_DOUBLE_EQ(dispersed_fraction(0, 1e13, 22, 0.001), 1.0);
}

TEST(StandingTime, FlocculatedFractionOfSeries1) {
  // (4-26): 0.019, 0.063, 0.086 at 6, 26, 46 min.
  EXPECT_NEAR(flocculated_fraction(series1(), 6 * kMin), 0.019, 0.0005);
  EXPECT_NEAR(flocculated_fraction(series1(), 26 * kMin), 0.063, 0.0005);
  EXPECT_NEAR(flocculated_fraction(series1(), 46 * kMin), 0.086, 0.0005);
}

TEST(StandingTime, FlocculatedFractionIsClippedAtZeroAfterAbout164Minutes) {
  // Unclipped, 1 - N_h/N - N_d/N crosses zero near 164 min for series 1 ((4-26)).
  const StandingTimeInputs& in = series1();
  auto raw = [&](double t) {
    return 1 - clumped_fraction(in, t) - dispersed_fraction(t, in.number_concentration, in.temperature_c, in.water_viscosity);
  };
  EXPECT_GT(raw(163 * kMin), 0);
  EXPECT_LT(raw(165 * kMin), 0);
  EXPECT_GT(flocculated_fraction(in, 163 * kMin), 0);
  EXPECT_EQ(flocculated_fraction(in, 165 * kMin), 0);
  EXPECT_EQ(flocculated_fraction(in, 300 * kMin), 0);
  // With the bond stiffness back at its base value.
  const StandingTimeState s = evaluate(in, 300 * kMin);
  EXPECT_EQ(s.kn, in.kn0);
  EXPECT_EQ(s.ks, in.ks0);
}

TEST(StandingTime, BondStiffnessGrowsWithTheFlocculatedFraction) {
  // (4-27, 4-28) at 46 min for series 1: k = (N_f/N) Δk + k0, N_f/N = 0.086 (±0.0005 as printed).
  const StandingTimeState s = evaluate(series1(), 46 * kMin);
  EXPECT_DOUBLE_EQ(s.kn, s.flocculated_fraction * 2000 + 5500);
  EXPECT_DOUBLE_EQ(s.ks, s.flocculated_fraction * 800 + 600);
  EXPECT_NEAR(s.kn, 0.086 * 2000 + 5500, 0.0005 * 2000);
  EXPECT_NEAR(s.ks, 0.086 * 800 + 600, 0.0005 * 800);
  // The three populations partition the particles while N_f is not clipped.
  EXPECT_NEAR(s.clumped_fraction + s.dispersed_fraction + s.flocculated_fraction, 1.0, 1e-15);
}

TEST(StandingTime, ClockOriginShiftsOnlyTheHydrationClock) {
  StandingTimeInputs in = series1();
  in.clock_origin = 6 * kMin;  // the text's "no clumps at 6 min"
  const StandingTimeState at6 = evaluate(in, 6 * kMin);
  EXPECT_EQ(at6.clumped_fraction, 0);
  EXPECT_EQ(at6.hydration_degree, 0);
  // Flocculation still counts from mixing: N_f/N = 1 - N_d/N = 0.038 at 6 min (0.962 as printed).
  EXPECT_NEAR(at6.dispersed_fraction, 0.962, 0.0005);
  EXPECT_DOUBLE_EQ(at6.flocculated_fraction, 1 - at6.dispersed_fraction);
  // 26 min on the shifted clock is 20 min of hydration.
  EXPECT_NEAR(evaluate(in, 26 * kMin).clumped_fraction, clumped_fraction(series1(), 20 * kMin), 1e-15);
}

TEST(StandingTime, BadInputsAreRejected) {
  auto expect_rejected = [](StandingTimeInputs in, double t, const char* word) {
    try {
      evaluate(in, t);
      ADD_FAILURE() << "accepted, expected an error about " << word;
    } catch (const cf::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  StandingTimeInputs in = series1();
  expect_rejected(in, -1, "standing time");
  in.setting_time = 0;
  expect_rejected(in, 60, "setting_time");
  in = series1();
  in.number_concentration = -1;
  expect_rejected(in, 60, "number_concentration");
  in = series1();
  in.water_viscosity = 0;
  expect_rejected(in, 60, "water_viscosity");
  in = series1();
  in.kn0 = -1;
  expect_rejected(in, 60, "kn0");
  in = series1();
  in.clock_origin = -1;
  expect_rejected(in, 60, "clock_origin");
  in = series1();
  in.temperature_c = -300;
  expect_rejected(in, 60, "temperature");
}
