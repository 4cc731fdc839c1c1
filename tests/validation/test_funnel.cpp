// Validation of the funnel family (issue 6, SPEC §5.3): with the standing-time DEM the outflow
// rate falls with standing time, by more than the spread of three random clump realisations. The
// quick variant of the scenes of configs/funnel/cases.yaml (fill and funnel): series 1 at 6 and
// 46 min, clump seeds 1-3, on one settled bed (fill seed 1). Measured on 2026-12-15 on a loaded
// machine: rates 116 g/s at 6 min against 93 g/s at 46 min for seed 1 (docs/funnel_results.md).
#include "validation/funnel_cases.hpp"

TEST(FunnelValidation, Series1QuickRateFallsFrom6To46Min) { funnel::expect_rate_falls("quick", "series_1", 6, 46); }
