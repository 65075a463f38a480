#pragma once
// Time delay to all lifters (paper eqs. 24-25) and the per-face sum (eq. 31).
#include <span>
#include <vector>

#include "analysis/pulse_average.hpp"

namespace ms::analysis {

/// Sum over all N lifters of a single-lifter profile T1 (on the grid, as a
/// function of the face angle). Lifter i trails the reference by
/// i * 2 pi / N; at constant omega that is eq. 24's delay (i-1) T_lft with
/// T_lft = 2 pi / (omega N) (eq. 25). Writing it in angle keeps it exact when
/// omega drifts a little.
double delayed_sum(const std::vector<double>& profile, const AngularGrid& grid, int n_lifters,
                   double ref_angle_rad);

/// delayed_sum at every reference angle of a series.
std::vector<double> delayed_sum_series(const std::vector<double>& profile, const AngularGrid& grid,
                                       int n_lifters, std::span<const double> ref_angle_rad);

/// Mean of v(t) weighted by each sample's share of the time axis (midpoint
/// rule), so non-uniform sampling does not bias it.
double time_weighted_mean(std::span<const double> t, std::span<const double> v);

/// Integral over [a, b] of the piecewise-linear interpolant through the finite
/// samples of v(t), t increasing (samples on either side of a and b included,
/// NaN samples bridged by the interpolant), and how much
/// of [a, b] it covers (less than b - a only beyond the first or last finite
/// sample). Summed over some intervals of a series and divided by the summed
/// coverage, it is their mean: unlike time_weighted_mean on the samples inside
/// them, a hole between the intervals weighs nothing.
struct TimeIntegral {
    double integral = 0, covered_s = 0;
};
TimeIntegral time_integral(std::span<const double> t, std::span<const double> v, double a, double b);

} // namespace ms::analysis
