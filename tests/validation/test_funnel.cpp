// Validation of the funnel family (issue 6, SPEC §5.3), quick variant of configs/funnel (fill and
// funnel), series 1 at 6 and 46 min, clump seeds 1-3 on one settled bed (fill seed 1).
// With the bonds of Tables 4.2/4.3 read as SI (compare.yaml's table_si: mechanically negligible),
// the standing time acts through the clumps alone, and the outflow rate falls with standing time by
// more than the spread of the three realisations. (With the calibrated base set the bonds dominate
// and the order reverses; docs/funnel_results.md gives the family's figures for both sets.)
#include "validation/funnel_cases.hpp"

TEST(FunnelValidation, Series1QuickRateFallsFrom6To46MinThroughTheClumps) {
  funnel::expect_rate_falls("quick", funnel::Bonds::table_si, "series_1", 6, 46);
}
