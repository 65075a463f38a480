#include "analysis/load_shape.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/error.hpp"
#include "common/vec3.hpp"

namespace ms::analysis {
namespace {

double min_spacing(const std::vector<double>& v) {
    std::set<double> u;
    for (double x : v)
        if (std::isfinite(x)) u.insert(std::round(x * 1e9) / 1e9);
    double best = 0;
    for (auto it = u.begin(); it != u.end() && std::next(it) != u.end(); ++it) {
        const double d = *std::next(it) - *it;
        if (d > 0 && (best == 0 || d < best)) best = d;
    }
    return best;
}

} // namespace

LoadShape load_shape_from_front_view(const CsvTable& fv, double radius_m, double lifter_height_m,
                                     double omega_rad_s, const LoadShapeOptions& opt) {
    LoadShape ls;
    const auto& x = fv.col("x_m");
    const auto& y = fv.col("y_m");
    const auto& occ = fv.col("occupancy");
    const auto& vx = fv.col("vx_m_s");
    const auto& vy = fv.col("vy_m_s");
    const std::size_t n = fv.rows();
    if (n == 0) {
        ls.warnings.push_back(fv.source + ": front view has no cells; load-shape angles not computed");
        return ls;
    }
    const double cell = std::max(min_spacing(x), min_spacing(y));
    if (!(cell > 0)) {
        ls.warnings.push_back(fv.source + ": cannot infer the grid spacing; load-shape angles not computed");
        return ls;
    }
    std::vector<double> filled;
    bool any_velocity = false;
    for (std::size_t i = 0; i < n; ++i) {
        if (std::isfinite(occ[i]) && occ[i] > 0.02) filled.push_back(occ[i]);
        if (std::isfinite(vx[i]) && std::isfinite(vy[i]) && (vx[i] != 0 || vy[i] != 0)) any_velocity = true;
    }
    if (filled.size() < 10) {
        ls.warnings.push_back(fv.source + ": fewer than 10 occupied cells; load-shape angles not computed");
        return ls;
    }
    std::sort(filled.begin(), filled.end());
    const double ref = filled[static_cast<std::size_t>(0.95 * static_cast<double>(filled.size() - 1))];
    ls.dense_threshold = opt.dense_fraction * ref;
    ls.band_outer_m = radius_m;
    ls.band_inner_m = radius_m - 2 * lifter_height_m - cell;
    // Angular bins: at least 2 deg and 1.5 cells of arc at the shell, so each bin sees several cells.
    const double min_bin_deg = std::max(2.0, 1.5 * cell / radius_m * 180.0 / kPi);
    const auto nb = static_cast<std::size_t>(std::max(8.0, std::floor(360.0 / min_bin_deg)));
    ls.bin_deg = 360.0 / static_cast<double>(nb);
    std::vector<double> max_occ(nb, 0.0), vt_mass(nb, 0.0), mass(nb, 0.0), flux_in(nb, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(occ[i]) || !std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
        const double r = std::hypot(x[i], y[i]);
        if (r < ls.band_inner_m || r > ls.band_outer_m) continue;
        double th = std::atan2(y[i], x[i]);
        if (th < 0) th += 2 * kPi;
        const auto b = std::min(nb - 1, static_cast<std::size_t>(th / (2 * kPi) * static_cast<double>(nb)));
        const double cx = x[i] / r, cy = y[i] / r;
        const double vxi = std::isfinite(vx[i]) ? vx[i] : 0.0, vyi = std::isfinite(vy[i]) ? vy[i] : 0.0;
        const double v_r = vxi * cx + vyi * cy, v_t = -vxi * cy + vyi * cx;
        max_occ[b] = std::max(max_occ[b], occ[i]);
        vt_mass[b] += occ[i] * v_t;
        mass[b] += occ[i];
        flux_in[b] += occ[i] * std::max(0.0, v_r);
    }
    if (!any_velocity)
        ls.warnings.push_back(fv.source + ": velocity field is zero; toe/shoulder from occupancy only");
    // Carried load: dense near the shell and moving with it (mean tangential
    // velocity in the rotation direction, sign taken from omega).
    const double dir = omega_rad_s >= 0 ? 1.0 : -1.0;
    std::vector<char> carried(nb, 0);
    std::size_t n_carried = 0;
    for (std::size_t b = 0; b < nb; ++b) {
        const bool moving = !any_velocity || (mass[b] > 0 && dir * vt_mass[b] / mass[b] > 0);
        carried[b] = max_occ[b] >= ls.dense_threshold && moving;
        n_carried += carried[b] ? 1 : 0;
    }
    if (n_carried == 0) {
        ls.warnings.push_back(fv.source +
                              ": no dense load in contact with the shell; load-shape angles not computed");
        return ls;
    }
    // A single free bin between two carried ones is a dip of the time-averaged
    // occupancy (balls landing near the toe at high speed, the pocket between
    // two lifters), not the load leaving the shell: it would cut the bed in two
    // and move the toe or the shoulder to the gap (10 deg at 95 % speed, 25-30 %
    // fill of SetupD100).
    const std::vector<char> raw = carried;
    for (std::size_t b = 0; b < nb; ++b)
        if (!raw[b] && raw[(b + nb - 1) % nb] && raw[(b + 1) % nb]) carried[b] = 1, ++n_carried;
    if (n_carried == nb) {
        ls.warnings.push_back(fv.source +
                              ": dense load covers the whole shell (centrifuging?); no toe or shoulder");
        return ls;
    }
    // Longest circular run of carried bins, walking in the rotation direction.
    std::size_t best_start = 0, best_len = 0;
    for (std::size_t s = 0; s < nb; ++s) {
        if (!carried[s] || carried[(s + nb - 1) % nb]) continue; // runs start after a free bin
        std::size_t len = 0;
        while (len < nb && carried[(s + len) % nb])
            ++len;
        if (len > best_len) best_start = s, best_len = len;
    }
    const std::size_t toe_bin = dir > 0 ? best_start : (best_start + best_len - 1) % nb;
    const std::size_t shoulder_bin = dir > 0 ? (best_start + best_len - 1) % nb : best_start;
    const double bw = ls.bin_deg;
    // The edge between a carried bin and its free neighbour (step -1 or +1
    // bins away): linearly between the two bin centres, where the first of
    // the two criteria the neighbour fails crosses its limit: the occupancy
    // the threshold, or the mean tangential velocity zero (dense balls
    // rolling back against the rotation). Without this the angles move in
    // whole bins (2 deg) and look insensitive to the operating condition:
    // the velocity edge on the bin boundary pinned the toe at 208.0 deg at
    // 95 % speed for every fill.
    const auto mean_vt = [&](std::size_t b) { return mass[b] > 0 ? dir * vt_mass[b] / mass[b] : 0.0; };
    const auto edge_deg = [&](std::size_t carried_b, int step) {
        const std::size_t free_b = (step > 0 ? carried_b + 1 : carried_b + nb - 1) % nb;
        const double oc = max_occ[carried_b], of = max_occ[free_b];
        double w = 1.0; // fraction of the way from the carried centre to the free centre
        bool crossed = false;
        if (of < ls.dense_threshold && oc > of) {
            w = std::min(w, std::clamp((oc - ls.dense_threshold) / (oc - of), 0.0, 1.0));
            crossed = true;
        }
        const double vc = mean_vt(carried_b), vf = mean_vt(free_b);
        if (any_velocity && vf <= 0 && vc > 0) {
            w = std::min(w, std::clamp(vc / (vc - vf), 0.0, 1.0));
            crossed = true;
        }
        if (!crossed) w = 0.5; // carried only by the one-bin gap rule's neighbours: the bin boundary
        const double a = (static_cast<double>(carried_b) + 0.5 + w * step) * bw;
        return std::fmod(a + 360.0, 360.0);
    };
    ls.toe_deg = edge_deg(toe_bin, dir > 0 ? -1 : +1);
    ls.shoulder_deg = edge_deg(shoulder_bin, dir > 0 ? +1 : -1);
    // Impact: first bin of the free shell, walking on from the shoulder in the
    // rotation direction to the toe, where the inward particle flux is
    // significant. Carried bins off the bed (balls still held by a lifter
    // past the shoulder) are stepped over, not taken as the end of the free
    // shell: the cataract lands beyond them.
    const std::size_t n_free = nb - best_len;
    const auto free_bin = [&](std::size_t k) { // k = 1 .. n_free: the k-th bin after the shoulder
        return dir > 0 ? (shoulder_bin + k) % nb : (shoulder_bin + nb - k) % nb;
    };
    double peak = 0;
    for (std::size_t k = 1; k <= n_free; ++k)
        if (!carried[free_bin(k)]) peak = std::max(peak, flux_in[free_bin(k)]);
    ls.computed = true;
    if (peak > 0) {
        const double threshold = opt.impact_fraction * peak;
        for (std::size_t k = 1; k <= n_free; ++k) {
            const std::size_t b = free_bin(k);
            if (carried[b] || flux_in[b] < threshold) continue;
            // Where the flux crosses the threshold, linearly between the centre
            // of the free bin before (below it) and this one, as for the toe and
            // shoulder: else the impact point moves in whole bins and reads the
            // same at neighbouring conditions.
            double a = static_cast<double>(b) + 0.5;
            const std::size_t before = k > 1 ? free_bin(k - 1) : b;
            if (before != b && !carried[before]) {
                const double w = (threshold - flux_in[before]) / (flux_in[b] - flux_in[before]);
                a = static_cast<double>(before) + 0.5 + dir * std::clamp(w, 0.0, 1.0);
            }
            ls.impact_deg = std::fmod(a * bw + 360.0, 360.0);
            return ls;
        }
    }
    ls.impact_deg = ls.toe_deg;
    ls.impact_is_toe = true;
    ls.warnings.push_back(fv.source +
                          ": no particle flux into the free shell; impact point taken at the toe");
    return ls;
}

} // namespace ms::analysis
