// The full funnel: the dissertation's geometry with r 1-2 mm, the standing-time DEM of
// configs/funnel without a variant and with its calibrated base set; series 1 and series 4 at 6
// and 46 min, three seeds each: the outflow rate falls beyond the seed spread. Hours of CPU (slow
// label, out of CI).
#include <gtest/gtest.h>

#include "validation/funnel_cases.hpp"

TEST(FunnelFull, Series1RateFallsFrom6To46Min) { funnel::expect_rate_falls("full", "series_1", 6, 46); }

TEST(FunnelFull, Series4RateFallsFrom6To46Min) { funnel::expect_rate_falls("full", "series_4", 6, 46); }
