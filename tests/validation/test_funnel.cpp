// Validation of the funnel family (issue 6, SPEC §5.3): with the standing-time DEM the outflow
// rate falls with standing time, by more than the spread of the three seeds. The quick variant of
// the scenes of configs/funnel/cases.yaml (fill and funnel): series 1 at 6 and 46 min, seeds 1-3,
// each on the bed its seed's fill settled.
#include "validation/funnel_cases.hpp"

TEST(FunnelValidation, Series1QuickRateFallsFrom6To46Min) { funnel::expect_rate_falls("quick", "series_1", 6, 46); }
