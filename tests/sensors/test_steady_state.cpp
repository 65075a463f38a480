// Steady-state detection on revolution means: the window starts once two
// consecutive means agree within the tolerance, after at least min_transient
// revolutions; at max_transient it starts anyway and says so (forced).
#include <gtest/gtest.h>

#include "sensors/steady_state.hpp"

namespace ms::sensors {
namespace {

TEST(SteadyState, AgreementAfterTheMinimumTransientIsDetected) {
    SteadyStateDetector d(0.03, 2, 6);
    EXPECT_FALSE(d.add_revolution(100)); // revolution 1
    EXPECT_FALSE(d.add_revolution(101)); // 2: agrees, but within the minimum transient
    EXPECT_TRUE(d.add_revolution(102));  // 3: |102 - 101| / 102 = 1 % < 3 %
    EXPECT_FALSE(d.forced());
}

TEST(SteadyState, DriftingMeansAreForcedAtTheLimit) {
    SteadyStateDetector d(0.03, 2, 6);
    double m = 100;
    for (int k = 1; k < 6; ++k, m *= 1.05) // 5 % growth per revolution never agrees
        EXPECT_FALSE(d.add_revolution(m)) << k;
    EXPECT_TRUE(d.add_revolution(m));
    EXPECT_TRUE(d.forced());
}

// Agreement reached exactly at the last allowed revolution is a detected
// steady state: the window is no less steady for it.
TEST(SteadyState, AgreementAtTheLimitIsNotForced) {
    SteadyStateDetector d(0.03, 2, 6);
    for (double m : {100.0, 110.0, 120.0, 130.0, 140.0})
        EXPECT_FALSE(d.add_revolution(m));
    EXPECT_TRUE(d.add_revolution(141.0)); // revolution 6: 0.7 %
    EXPECT_FALSE(d.forced());
}

} // namespace
} // namespace ms::sensors
