// The thread governor against synthetic step times: it keeps the faster team
// size, probes rarely on a steady machine, and follows a change of load.
#include <gtest/gtest.h>

#include "dem/thread_governor.hpp"

namespace {

using ms::dem::ThreadGovernor;

// Steps until the governor settles, fed a step time per team size.
template <class StepTime> void run(ThreadGovernor& g, int steps, StepTime&& time_at) {
    for (int k = 0; k < steps; ++k)
        g.record_step(time_at(g.team()));
}

TEST(ThreadGovernor, QuietMachineKeepsAllThreadsAndProbesRarely) {
    ThreadGovernor g;
    g.reset(2, true);
    // 2 threads 1.75x as fast as 1 (the study state on this machine)
    run(g, 200000, [](int t) { return t == 2 ? 1e-3 : 1.75e-3; });
    EXPECT_EQ(g.team(), 2);
    EXPECT_EQ(g.switches(), 0u);
    // probes: one epoch (100 steps of 1 ms at these times, 57 of 1.75 ms) per
    // up to 64 epochs once settled; the first ones come sooner
    const double share1 = static_cast<double>(g.steps_at(1)) / 200000.0;
    EXPECT_LT(share1, 0.01) << g.steps_at(1);
    EXPECT_GT(g.steps_at(1), 0u); // it did look
}

TEST(ThreadGovernor, BusyCoreDropsToOneThreadThenReturns) {
    ThreadGovernor g;
    g.reset(2, true);
    bool busy = false;
    auto time_at = [&busy](int t) { return t == 2 ? (busy ? 2.2e-3 : 1e-3) : (busy ? 1.1e-3 : 1.75e-3); };
    run(g, 20000, time_at);
    ASSERT_EQ(g.team(), 2);
    busy = true; // another process takes a core: 2 threads now twice as slow as 1
    const auto at1 = g.steps_at(1), at2 = g.steps_at(2);
    run(g, 20000, time_at);
    EXPECT_EQ(g.team(), 1);
    // it noticed within three epochs (two slow ones in a row trigger a probe at once)
    EXPECT_LT(g.steps_at(2) - at2, 500u);
    EXPECT_GT(g.steps_at(1) - at1, 19000u);
    busy = false; // the other process ends: back to 2 at the next probe
    run(g, 60000, time_at);
    EXPECT_EQ(g.team(), 2);
    EXPECT_EQ(g.switches(), 2u);
}

TEST(ThreadGovernor, NoisyTimesWithinTheMarginDoNotSwitch) {
    ThreadGovernor g;
    g.reset(2, true);
    // 1 thread only 5 % faster: inside the 10 % margin, the team stays whole
    run(g, 100000, [](int t) { return t == 2 ? 1e-3 : 0.95e-3; });
    EXPECT_EQ(g.team(), 2);
    EXPECT_EQ(g.switches(), 0u);
}

TEST(ThreadGovernor, FixedOrSingleThreadNeverProbes) {
    ThreadGovernor fixed, one;
    fixed.reset(2, false);
    one.reset(1, true);
    run(fixed, 50000, [](int t) { return t == 2 ? 5e-3 : 1e-3; });
    run(one, 50000, [](int) { return 1e-3; });
    EXPECT_EQ(fixed.team(), 2);
    EXPECT_EQ(fixed.steps_at(1), 0u);
    EXPECT_EQ(fixed.steps_at(2), 50000u);
    EXPECT_EQ(one.team(), 1);
    EXPECT_EQ(one.steps_at(1), 50000u);
}

TEST(ThreadGovernor, ManyThreadsTryHalvesOfTheTeam) {
    ThreadGovernor g;
    g.reset(8, true);
    // 4 threads fastest (say 4 of 8 cores are taken)
    run(g, 400000, [](int t) { return t == 4 ? 0.5e-3 : t == 8 ? 2e-3 : t == 2 ? 0.8e-3 : 1.5e-3; });
    EXPECT_EQ(g.team(), 4);
}

} // namespace
