// The window sized by its error (schedule.window_rel_stderr): one batch per
// revolution, the standard error of the mean sd / sqrt(n), and the rule that
// stops at the first revolution, within [min, max], where both P_DEM,Ring
// and P_DEM,Mill are known to the target.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sensors/power_meter.hpp"

namespace ms::sensors {
namespace {

/// 100 W +- a, alternating from +a: for even n the mean is 100 W and the
/// standard error a / sqrt(n - 1); for odd n the mean is 100 + a / n and the
/// standard error a sqrt(n + 1) / n (by hand: sum of squares 9n - 9/n for a = 3).
std::vector<double> alternating(int n, double a) {
    std::vector<double> x;
    for (int k = 0; k < n; ++k)
        x.push_back(100 + (k % 2 == 0 ? a : -a));
    return x;
}

TEST(SizedWindow, BatchErrorOfAKnownSequence) {
    for (int n : {4, 7, 10}) {
        const auto x = alternating(n, 3);
        const BatchError e = batch_error(x, x);
        EXPECT_EQ(e.n, n);
        if (n % 2 == 0) {
            EXPECT_NEAR(e.ring_mean_w, 100, 1e-12);
            EXPECT_NEAR(e.ring_stderr_w, 3 / std::sqrt(n - 1.0), 1e-12);
        } else {
            EXPECT_NEAR(e.ring_mean_w, 100 + 3.0 / n, 1e-12);
            EXPECT_NEAR(e.ring_stderr_w, 3 * std::sqrt(n + 1.0) / n, 1e-12);
        }
    }
    EXPECT_TRUE(std::isnan(batch_error({100}, {100}).ring_stderr_w)); // one batch: no error bar
}

// With a = 2.9 W the ring's relative error is 2.9 sqrt(10) / 902.9 = 1.016 %
// after 9 revolutions and 2.9 / 3 / 100 = 0.967 % after 10: a 1 % target
// stops at the 10th; the mill, at a fifth of the noise, was ready at the 6th.
TEST(SizedWindow, StopsAtTheFirstRevolutionBothErrorsMeetTheTarget) {
    std::vector<double> ring, mill;
    const auto all_ring = alternating(20, 2.9), all_mill = alternating(20, 0.58);
    WindowVerdict v = WindowVerdict::Continue;
    int stopped = 0;
    for (int n = 1; n <= 20 && v == WindowVerdict::Continue; ++n) {
        ring.push_back(all_ring[static_cast<std::size_t>(n - 1)]);
        mill.push_back(all_mill[static_cast<std::size_t>(n - 1)]);
        v = sized_window_verdict(ring, mill, 0.01, 6, 20);
        stopped = n;
    }
    EXPECT_EQ(v, WindowVerdict::TargetMet);
    EXPECT_EQ(stopped, 10);
}

TEST(SizedWindow, NeverBeforeTheMinimumAndNotPastTheMaximum) {
    const std::vector<double> steady(5, 100.0); // no scatter at all: still 6 revolutions
    EXPECT_EQ(sized_window_verdict(steady, steady, 0.01, 6, 20), WindowVerdict::Continue);
    const std::vector<double> six(6, 100.0);
    EXPECT_EQ(sized_window_verdict(six, six, 0.01, 6, 20), WindowVerdict::TargetMet);
    const auto noisy = alternating(20, 30); // 30 % scatter: 7 % error after 20
    EXPECT_EQ(sized_window_verdict(std::vector<double>(noisy.begin(), noisy.begin() + 19),
                                   std::vector<double>(noisy.begin(), noisy.begin() + 19), 0.01, 6, 20),
              WindowVerdict::Continue);
    EXPECT_EQ(sized_window_verdict(noisy, noisy, 0.01, 6, 20), WindowVerdict::MaxReached);
}

// The forecast behind a sized window's ETA: after 6 revolutions of 100 +- 3 W
// the relative error is 3 / sqrt(5) / 100 = 1.342 %, and a 1 % target needs
// 6 x 1.342^2 = 10.8, so 11 revolutions; it never names fewer than the minimum
// or than the revolutions already run, nor more than the maximum.
TEST(SizedWindow, ForecastsTheRevolutionsItsErrorPointsAt) {
    const auto six = alternating(6, 3);
    EXPECT_EQ(sized_window_forecast(six, six, 0.01, 6, 20), 11);
    EXPECT_EQ(sized_window_forecast({100}, {100}, 0.01, 6, 20), 6); // no error bar yet
    const auto three = alternating(3, 0.1);
    EXPECT_EQ(sized_window_forecast(three, three, 0.01, 6, 20), 6);
    const std::vector<double> steady(8, 100.0);
    EXPECT_EQ(sized_window_forecast(steady, steady, 0.01, 6, 20), 8);
    const auto noisy = alternating(8, 30);
    EXPECT_EQ(sized_window_forecast(noisy, noisy, 0.01, 6, 20), 20);
}

} // namespace
} // namespace ms::sensors
