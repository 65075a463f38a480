// Triggers: when an observer acts, as a pure function of the step count.
#include <gtest/gtest.h>

#include "run/trigger.hpp"

using ms::run::Trigger;

TEST(Trigger, SimulatedTimeFiresOnTheStepThatCrossesEachMultiple) {
    // dt = 0.3 ms, interval 1 ms: t crosses 1, 2, 3 ms at steps 4, 7, 10
    const Trigger t = Trigger::sim_time(1e-3, 3e-4);
    std::vector<std::uint64_t> fired;
    for (std::uint64_t s = 1; s <= 10; ++s)
        if (t.due(s)) fired.push_back(s);
    EXPECT_EQ(fired, (std::vector<std::uint64_t>{4, 7, 10}));
    EXPECT_EQ(t.index(4), 1u);
    EXPECT_EQ(t.index(10), 3u);
    // t = k * interval exactly in decimal, not in binary: still the k-th crossing
    const Trigger e = Trigger::sim_time(0.1, 0.01);
    EXPECT_TRUE(e.due(10));
    EXPECT_FALSE(e.due(11));
    EXPECT_EQ(e.index(30), 3u);
}

TEST(Trigger, StepsEveryStepAndNever) {
    const Trigger n = Trigger::every_n_steps(20);
    EXPECT_FALSE(n.due(19));
    EXPECT_TRUE(n.due(20));
    EXPECT_TRUE(n.due(40));
    EXPECT_TRUE(Trigger::every_step().due(7));
    for (const Trigger off : {Trigger::never(), Trigger::sim_time(0, 1e-4), Trigger::every_n_steps(0)}) {
        EXPECT_FALSE(off.on());
        EXPECT_FALSE(off.due(1));
        EXPECT_FALSE(off.due(100));
    }
}
