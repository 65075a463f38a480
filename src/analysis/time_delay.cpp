#include "analysis/time_delay.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/error.hpp"

namespace ms::analysis {

double delayed_sum(const std::vector<double>& profile, const AngularGrid& grid, int n_lifters,
                   double ref_angle_rad) {
    double s = 0;
    const double pitch = kTwoPi / n_lifters;
    for (int i = 0; i < n_lifters; ++i)
        s += interpolate_periodic(profile, grid, ref_angle_rad - i * pitch);
    return s;
}

std::vector<double> delayed_sum_series(const std::vector<double>& profile, const AngularGrid& grid,
                                       int n_lifters, std::span<const double> ref_angle_rad) {
    std::vector<double> out(ref_angle_rad.size());
    for (std::size_t k = 0; k < ref_angle_rad.size(); ++k)
        out[k] = delayed_sum(profile, grid, n_lifters, ref_angle_rad[k]);
    return out;
}

double time_weighted_mean(std::span<const double> t, std::span<const double> v) {
    if (t.size() != v.size() || t.empty()) throw Error("time_weighted_mean: empty or mismatched series");
    if (t.size() == 1) return v[0];
    double sw = 0, s = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const double lo = i == 0 ? t[0] : 0.5 * (t[i - 1] + t[i]);
        const double hi = i + 1 == t.size() ? t[i] : 0.5 * (t[i] + t[i + 1]);
        // End samples own half an interval beyond the midpoint too, like interior ones.
        double w = hi - lo;
        if (i == 0) w += 0.5 * (t[1] - t[0]);
        if (i + 1 == t.size()) w += 0.5 * (t[i] - t[i - 1]);
        if (!std::isfinite(v[i])) continue;
        sw += w;
        s += w * v[i];
    }
    if (!(sw > 0)) throw Error("time_weighted_mean: no finite samples");
    return s / sw;
}

TimeIntegral time_integral(std::span<const double> t, std::span<const double> v, double a, double b) {
    if (t.size() != v.size()) throw Error("time_integral: mismatched series");
    TimeIntegral res;
    // From the last finite sample at or before a (or the first one after it, if none).
    auto first = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), a) - t.begin());
    for (std::size_t i = first; i-- > 0;)
        if (std::isfinite(v[i])) {
            first = i;
            break;
        }
    std::optional<std::size_t> prev;
    for (std::size_t i = first; i < t.size(); ++i) {
        if (!std::isfinite(v[i])) continue;
        if (prev) { // segment [t[prev], t[i]] clipped to [a, b]; the interpolant's midpoint value is exact
            const double lo = std::max(a, t[*prev]), hi = std::min(b, t[i]);
            if (hi > lo) {
                const double w = (0.5 * (lo + hi) - t[*prev]) / (t[i] - t[*prev]);
                res.integral += (hi - lo) * (v[*prev] * (1 - w) + v[i] * w);
                res.covered_s += hi - lo;
            }
        }
        prev = i;
        if (t[i] >= b) break;
    }
    return res;
}

} // namespace ms::analysis
