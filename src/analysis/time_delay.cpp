#include "analysis/time_delay.hpp"

#include <cmath>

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

} // namespace ms::analysis
