// Validation of the funnel family (dissertation §3.4, §4.5), quick variant of configs/funnel (fill and
// funnel) with the scenes' calibrated base set, clump seeds 1-3 on one settled bed (fill seed 1):
// the outflow rate falls from the first to the last standing time by more than the spread of the
// three realisations, in series 1 (6 to 46 min) and series 4 (6 to 46 min). Series 2 and 3 fall
// too, by margins (1-2 g/s in the family run of docs/validation.md) too thin to assert across
// compilers; docs/funnel_results.md gives the whole family.
#include "validation/funnel_cases.hpp"

TEST(FunnelValidation, Series1QuickRateFallsFrom6To46Min) { funnel::expect_rate_falls("quick", "series_1", 6, 46); }

TEST(FunnelValidation, Series4QuickRateFallsFrom6To46Min) { funnel::expect_rate_falls("quick", "series_4", 6, 46); }
