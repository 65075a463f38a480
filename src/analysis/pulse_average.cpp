#include "analysis/pulse_average.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "analysis/stats.hpp"
#include "common/error.hpp"
#include "common/vec3.hpp"

namespace ms::analysis {

double wrap_2pi(double a) {
    double w = std::fmod(a, kTwoPi);
    if (w < 0) w += kTwoPi;
    if (w >= kTwoPi) w = 0;
    return w;
}

std::vector<double> AngularGrid::centres_deg() const {
    std::vector<double> out(n);
    for (std::size_t j = 0; j < n; ++j)
        out[j] = rad2deg(centre_rad(j));
    return out;
}

AngularGrid make_grid(double bin_deg) {
    if (!(bin_deg > 0) || !std::isfinite(bin_deg))
        throw Error(fmt::format("angular bin {} deg must be positive", bin_deg));
    const double count = 360.0 / bin_deg;
    const double rounded = std::round(count);
    if (std::abs(count - rounded) > 1e-9 * count || rounded < 8)
        throw Error(fmt::format("angular bin {} deg must divide 360 deg into a whole number (>= 8) of bins",
                                bin_deg));
    return {kTwoPi / rounded, static_cast<std::size_t>(rounded)};
}

double interpolate_periodic(const std::vector<double>& g, const AngularGrid& grid, double angle_rad) {
    const double x = wrap_2pi(angle_rad) / grid.bin_rad;
    const auto j = static_cast<std::size_t>(std::floor(x)) % grid.n;
    const double w = x - std::floor(x);
    return g[j] * (1 - w) + g[(j + 1) % grid.n] * w;
}

double default_max_gap_rad(std::span<const double> angle, const AngularGrid& grid) {
    std::vector<double> steps;
    steps.reserve(angle.size());
    for (std::size_t i = 1; i < angle.size(); ++i)
        steps.push_back(angle[i] - angle[i - 1]);
    return std::max(3 * grid.bin_rad, 4 * median(std::move(steps)));
}

namespace {

struct BinRange {
    std::size_t lo, hi;
    double centre;
};

// Centre of bin j in [start, start + 2 pi). When start is a bin centre (e.g.
// theta_ref = 135 deg) the wrap of centre - start gives +-0 or, by rounding of
// the unwrapped angles, 2 pi - a few ulps, which would move that bin from the
// pulse's start to past its end. Within a millionth of a bin of 2 pi it is the
// start (8.7e-9 rad for 0.5 deg bins; unwrapped angles round by ~1e-15 rad per
// revolution).
double bin_centre(const AngularGrid& grid, double start, std::size_t j) {
    double d = wrap_2pi(grid.centre_rad(j) - start);
    if (d > kTwoPi - 1e-6 * grid.bin_rad) d = 0;
    return start + d;
}

// Samples of `ch` in bin j of the pulse starting at `start`.
BinRange bin_range(const Channel& ch, const AngularGrid& grid, double start, std::size_t j) {
    const double phi = bin_centre(grid, start, j);
    const auto a = ch.angle_rad.begin();
    const double off = ch.angle_offset_rad;
    const auto lo = std::lower_bound(a, ch.angle_rad.end(), phi - 0.5 * grid.bin_rad - off);
    const auto hi = std::lower_bound(lo, ch.angle_rad.end(), phi + 0.5 * grid.bin_rad - off);
    return {static_cast<std::size_t>(lo - a), static_cast<std::size_t>(hi - a), phi};
}

// Mean over bin j of the piecewise-linear interpolant through the finite
// samples: second-order accurate whether samples are sparser or denser than
// the bins, and impulse preserving. Fails (returns false, says why) when the
// bin is not bracketed by samples or two neighbouring finite samples are
// further apart than max_gap.
bool bin_value(const Channel& ch, const AngularGrid& grid, double start, std::size_t j, double max_gap,
               double& out, std::string& why) {
    const BinRange r = bin_range(ch, grid, start, j);
    double a = r.centre - 0.5 * grid.bin_rad, b = r.centre + 0.5 * grid.bin_rad;
    const std::size_t n = ch.value.size();
    constexpr double deg = 180.0 / kPi;
    std::optional<std::size_t> left, right;
    for (std::size_t i = r.lo; i-- > 0;) {
        if (a - ch.angle(i) > max_gap) break;
        if (std::isfinite(ch.value[i])) {
            left = i;
            break;
        }
    }
    for (std::size_t i = r.hi; i < n; ++i) {
        if (ch.angle(i) - b > max_gap) break;
        if (std::isfinite(ch.value[i])) {
            right = i;
            break;
        }
    }
    // The recording starts or ends inside this bin: average over the covered part.
    auto first_in_bin = [&]() -> std::optional<std::size_t> {
        for (std::size_t i = r.lo; i < r.hi; ++i)
            if (std::isfinite(ch.value[i])) return i;
        return std::nullopt;
    };
    auto last_in_bin = [&]() -> std::optional<std::size_t> {
        for (std::size_t i = r.hi; i-- > r.lo;)
            if (std::isfinite(ch.value[i])) return i;
        return std::nullopt;
    };
    if (!left && r.lo == 0)
        if (auto f = first_in_bin()) left = *f, a = ch.angle(*f);
    if (!right && r.hi == n)
        if (auto l = last_in_bin()) right = *l, b = ch.angle(*l);
    if (!left || !right || !(b > a)) {
        why = fmt::format(
            "no valid sample within {:.2f} deg of the bin at {:.2f} deg (gap, NaN or end of data)",
            max_gap * deg, wrap_2pi(r.centre) * deg);
        return false;
    }
    double integral = 0, prev_x = ch.angle(*left), prev_v = ch.value[*left];
    auto segment = [&](double x, double v) {
        if (x - prev_x > max_gap) return false;
        const double lo = std::max(a, prev_x), hi = std::min(b, x);
        if (hi > lo && x > prev_x) {
            const double mid = 0.5 * (lo + hi), w = (mid - prev_x) / (x - prev_x);
            integral += (hi - lo) * (prev_v * (1 - w) + v * w);
        }
        prev_x = x, prev_v = v;
        return true;
    };
    bool ok = true;
    for (std::size_t i = r.lo; i < r.hi && ok; ++i)
        if (i != *left && i != *right && std::isfinite(ch.value[i])) ok = segment(ch.angle(i), ch.value[i]);
    ok = ok && segment(ch.angle(*right), ch.value[*right]);
    if (!ok) {
        why = fmt::format("gap wider than {:.2f} deg at {:.2f} deg", max_gap * deg, wrap_2pi(r.centre) * deg);
        return false;
    }
    out = integral / (b - a);
    return true;
}

std::optional<std::vector<double>> resample(const PulseSource& src, const AngularGrid& grid, double max_gap,
                                            std::string& why) {
    std::vector<double> out(grid.n);
    for (std::size_t j = 0; j < grid.n; ++j)
        if (!bin_value(src.channel, grid, src.start_rad, j, max_gap, out[j], why)) return std::nullopt;
    return out;
}

} // namespace

PulseAverage average_pulses(const std::vector<PulseSource>& sources, const AngularGrid& grid,
                            double max_gap_rad) {
    PulseAverage res;
    std::vector<const PulseSource*> accepted;
    for (const auto& src : sources) {
        if (src.channel.angle_rad.size() != src.channel.value.size())
            throw Error("average_pulses: angle and value series differ in length");
        std::string why;
        if (auto p = resample(src, grid, max_gap_rad, why)) {
            res.pulses.push_back(std::move(*p));
            res.labels.push_back(src.label);
            accepted.push_back(&src);
        } else {
            res.rejected.push_back(src.label + ": " + why);
        }
    }
    res.mean.assign(grid.n, std::numeric_limits<double>::quiet_NaN());
    res.random_rms.assign(grid.n, std::numeric_limits<double>::quiet_NaN());
    if (accepted.empty()) return res;
    for (std::size_t j = 0; j < grid.n; ++j) {
        double s = 0;
        for (const auto& p : res.pulses)
            s += p[j];
        res.mean[j] = s / static_cast<double>(res.pulses.size());
    }
    std::vector<double> sum2(grid.n, 0.0);
    std::vector<std::size_t> cnt(grid.n, 0);
    for (std::size_t k = 0; k < accepted.size(); ++k) {
        const Channel& ch = accepted[k]->channel;
        for (std::size_t j = 0; j < grid.n; ++j) {
            const BinRange r = bin_range(ch, grid, accepted[k]->start_rad, j);
            std::size_t used = 0;
            for (std::size_t i = r.lo; i < r.hi; ++i) {
                if (!std::isfinite(ch.value[i])) continue;
                const double d = ch.value[i] - interpolate_periodic(res.mean, grid, ch.angle(i));
                sum2[j] += d * d;
                ++used;
            }
            if (used == 0) { // sparse sampling: use the pulse's grid value
                const double d = res.pulses[k][j] - res.mean[j];
                sum2[j] += d * d;
                ++used;
            }
            cnt[j] += used;
        }
    }
    for (std::size_t j = 0; j < grid.n; ++j)
        res.random_rms[j] = std::sqrt(sum2[j] / static_cast<double>(cnt[j]));
    return res;
}

} // namespace ms::analysis
