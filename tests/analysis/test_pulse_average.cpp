#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "analysis/pulse_average.hpp"
#include "analysis/time_delay.hpp"
#include "common/error.hpp"

using namespace ms::analysis;

namespace {
constexpr double kPiP = 3.14159265358979323846;
double profile(double a) {
    return 100 * std::exp(-std::pow(std::remainder(a - 4.0, kTwoPi) / 0.4, 2));
}

struct Series {
    std::vector<double> angle, value;
};
Series sampled(int revs, double step_rad, double noise, unsigned seed) {
    Series s;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0, noise);
    for (double a = 0; a < revs * kTwoPi; a += step_rad) {
        s.angle.push_back(a);
        s.value.push_back(profile(a) + (noise > 0 ? n(rng) : 0.0));
    }
    return s;
}
std::vector<PulseSource> pulses_of(const Series& s, int revs, double start) {
    std::vector<PulseSource> src;
    for (int r = 0; r + 1 < revs; ++r)
        src.push_back({Channel{s.angle, s.value, 0.0}, start + r * kTwoPi, fmt::format("p{}", r)});
    return src;
}
} // namespace

TEST(AngularGrid, MustDivideTheRevolution) {
    EXPECT_EQ(make_grid(0.5).n, 720u);
    EXPECT_THROW(make_grid(0.7), ms::Error);
    EXPECT_THROW(make_grid(0), ms::Error);
}

// Noise-free, dense sampling: the average equals the profile up to the bin
// averaging of a smooth peak (second order in the bin width: < 0.1 % of peak).
TEST(PulseAverage, RecoversProfileAndZeroRandomPart) {
    const AngularGrid g = make_grid(0.5);
    const Series s = sampled(5, 0.1 * kPiP / 180, 0, 1);
    const PulseAverage pa = average_pulses(pulses_of(s, 5, 0.3), g, default_max_gap_rad(s.angle, g));
    ASSERT_EQ(pa.pulses.size(), 4u);
    for (std::size_t j = 0; j < g.n; ++j) {
        EXPECT_NEAR(pa.mean[j], profile(g.centre_rad(j)), 0.1);
        EXPECT_LT(pa.random_rms[j], 0.1);
    }
}

// White noise sigma per sample: the random part's RMS is sigma (the mean
// removes 1/(pulses * samples per bin) of the variance, < 1 %); statistical
// spread of the pooled estimate over 720 bins x ~80 samples is ~0.3 %, so 2 %.
TEST(PulseAverage, RandomRmsMatchesInjectedNoise) {
    const AngularGrid g = make_grid(0.5);
    const double sigma = 3.0;
    const Series s = sampled(21, 0.1 * kPiP / 180, sigma, 2);
    const PulseAverage pa = average_pulses(pulses_of(s, 21, 1.0), g, default_max_gap_rad(s.angle, g));
    double ms2 = 0;
    for (double r : pa.random_rms)
        ms2 += r * r;
    EXPECT_NEAR(std::sqrt(ms2 / static_cast<double>(g.n)), sigma, 0.02 * sigma);
}

// Samples coarser than the bins (2 deg vs 0.5 deg): empty bins are
// interpolated; linear interpolation of the Gaussian peak errs < 1 % of peak.
TEST(PulseAverage, CoarseSamplingInterpolates) {
    const AngularGrid g = make_grid(0.5);
    const Series s = sampled(4, 2 * kPiP / 180, 0, 3);
    const PulseAverage pa = average_pulses(pulses_of(s, 4, 0.0), g, default_max_gap_rad(s.angle, g));
    ASSERT_EQ(pa.pulses.size(), 3u);
    for (std::size_t j = 0; j < g.n; ++j)
        EXPECT_NEAR(pa.mean[j], profile(g.centre_rad(j)), 1.0);
}

// A hole (NaN run or missing samples) wider than the gap limit rejects that
// pulse with a reason instead of interpolating across it.
TEST(PulseAverage, GapsAndNaNRejectThePulse) {
    const AngularGrid g = make_grid(0.5);
    Series s = sampled(4, 0.1 * kPiP / 180, 0, 4);
    for (std::size_t i = 0; i < s.angle.size(); ++i)
        if (s.angle[i] > kTwoPi + 1.0 && s.angle[i] < kTwoPi + 1.1)
            s.value[i] = NAN; // 5.7 deg of NaN in pulse 1
    Series gap;
    for (std::size_t i = 0; i < s.angle.size(); ++i)
        if (!(s.angle[i] > 2 * kTwoPi + 2.0 &&
              s.angle[i] < 2 * kTwoPi + 2.2)) // 11 deg without samples in pulse 2
            gap.angle.push_back(s.angle[i]), gap.value.push_back(std::isnan(s.value[i]) ? 0.0 : s.value[i]);
    const PulseAverage a = average_pulses(pulses_of(s, 4, 0.0), g, default_max_gap_rad(s.angle, g));
    EXPECT_EQ(a.pulses.size(), 2u);
    ASSERT_EQ(a.rejected.size(), 1u);
    EXPECT_NE(a.rejected[0].find("p1"), std::string::npos);
    const PulseAverage b = average_pulses(pulses_of(gap, 4, 0.0), g, default_max_gap_rad(s.angle, g));
    ASSERT_EQ(b.rejected.size(), 1u);
    EXPECT_NE(b.rejected[0].find("p2"), std::string::npos);
    // A short NaN run (0.2 deg, less than the gap limit) is bridged.
    Series shortnan = sampled(3, 0.1 * kPiP / 180, 0, 5);
    shortnan.value[100] = shortnan.value[101] = NAN;
    EXPECT_TRUE(
        average_pulses(pulses_of(shortnan, 3, 0.0), g, default_max_gap_rad(s.angle, g)).rejected.empty());
}

// A pulse starting on a bin centre (theta_ref 135 deg, as in `analyze`) owns that bin at its
// start, [start - bin/2, start + bin/2), whatever the rounding of centre - start (+-0 or 2 pi - 1 ulp;
// the latter happens from the 11th revolution on). A ramp value = angle tells which: the bin mean
// is its centre (the ramp is linear), start or start + 2 pi; 1e-9 rad is rounding.
TEST(PulseAverage, PulseStartingOnABinCentreOwnsThatBin) {
    const AngularGrid g = make_grid(0.5);
    Series s;
    for (double a = 0; a < 40 * kTwoPi; a += 0.1 * kPiP / 180)
        s.angle.push_back(a), s.value.push_back(a);
    const double theta_ref = 135.0 / (180.0 / kPiP);
    std::vector<PulseSource> src;
    for (int m = 0; m < 38; ++m)
        src.push_back({Channel{s.angle, s.value, 0.0}, theta_ref + kTwoPi * m, fmt::format("p{}", m)});
    const PulseAverage pa = average_pulses(src, g, default_max_gap_rad(s.angle, g));
    ASSERT_EQ(pa.pulses.size(), src.size());
    for (std::size_t k = 0; k < src.size(); ++k)
        EXPECT_NEAR(pa.pulses[k][270], src[k].start_rad, 1e-9) << src[k].label;
}

// Eq. 31 via eq. 24: summing the single-lifter profile over N lifters spaced
// 2 pi / N equals the direct sum of N copies at their own angles (exact on
// grid points; between them both interpolate the same way).
TEST(TimeDelay, DelayedSumEqualsDirectSum) {
    const AngularGrid g = make_grid(0.5);
    std::vector<double> prof(g.n);
    for (std::size_t j = 0; j < g.n; ++j)
        prof[j] = profile(g.centre_rad(j));
    const int n = 30;
    for (double a : {0.0, 0.123, 2.5, 5.9}) {
        double direct = 0;
        for (int i = 0; i < n; ++i)
            direct += interpolate_periodic(prof, g, a + i * kTwoPi / n);
        EXPECT_NEAR(delayed_sum(prof, g, n, a), direct, 1e-9);
    }
    // The time mean over a revolution is N times the angular mean.
    std::vector<double> t, ref;
    for (int k = 0; k < 3600; ++k)
        t.push_back(k * 1e-3), ref.push_back(k * kTwoPi / 3600);
    const auto series = delayed_sum_series(prof, g, n, ref);
    double mean_prof = 0;
    for (double p : prof)
        mean_prof += p / static_cast<double>(g.n);
    EXPECT_NEAR(time_weighted_mean(t, series), n * mean_prof, 1e-6 * n * mean_prof);
}

// Midpoint weights: a step sampled densely on one half and sparsely on the other still averages to 1/2.
TEST(TimeDelay, TimeWeightedMeanHandlesNonUniformSampling) {
    std::vector<double> t, v;
    for (int i = 0; i < 1000; ++i)
        t.push_back(i * 0.0005), v.push_back(0.0); // [0, 0.5), dense
    for (int i = 0; i <= 10; ++i)
        t.push_back(0.5 + i * 0.05), v.push_back(1.0); // [0.5, 1], sparse
    EXPECT_NEAR(time_weighted_mean(t, v), 0.5, 0.03);
}

// The linear interpolant's integral over sub-intervals whose ends fall between samples, around a hole
// in the samples (0.4-0.6 s) and across a NaN sample: for v = t^2 at h = 0.01 the trapezoid error
// is h^2/12 (f'(b) - f'(a)) < 4e-6 and the bridged NaN adds (2h)^3/6 = 1.3e-6, so 1e-5. The
// coverage stops at the first sample.
TEST(TimeDelay, TimeIntegralOverSubIntervals) {
    std::vector<double> t, v;
    for (int i = 0; i <= 100; ++i)
        if (i <= 40 || i >= 60) t.push_back(i * 0.01), v.push_back(i * 0.01 * i * 0.01);
    v[20] = NAN;
    auto exact = [](double a, double b) { return (b * b * b - a * a * a) / 3; };
    const TimeIntegral p = time_integral(t, v, 0.105, 0.305), q = time_integral(t, v, 0.705, 0.905);
    EXPECT_NEAR(p.covered_s, 0.2, 1e-12);
    EXPECT_NEAR(q.covered_s, 0.2, 1e-12);
    EXPECT_NEAR(p.integral, exact(0.105, 0.305), 1e-5);
    EXPECT_NEAR(q.integral, exact(0.705, 0.905), 1e-5);
    const TimeIntegral r = time_integral(t, v, -0.5, 0.1);
    EXPECT_NEAR(r.covered_s, 0.1, 1e-12);
    EXPECT_NEAR(r.integral, exact(0, 0.1), 1e-5);
}
