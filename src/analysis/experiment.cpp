#include "analysis/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/run_analysis.hpp"
#include "analysis/stats.hpp"
#include "analysis/time_delay.hpp"
#include "common/error.hpp"
#include "common/vec3.hpp"

namespace ms::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / kPi;

struct DrumAngles {
    std::vector<double> angle;     // unwrapped, 2 pi per tachometer edge
    std::vector<std::size_t> rows; // row of each angle in the data
};

// Drum angle of the samples inside regular revolutions (any one, discarded or
// not, so that bins at pulse ends see their neighbours), linear in time within
// each. A pulse's end bins reach up to half a bin beyond its edges, and a bin
// needs a sample on each side; where the neighbouring interval has no angle
// (irregular, or before the first / after the last edge) the revolution's own
// speed carries its angle that half bin and one sample further, as the samples
// of a contiguous signal would be, so the pulse is not lost.
DrumAngles drum_angles(std::span<const double> t, const TachoEdges& te, const AngularGrid& grid) {
    const auto n_rev = static_cast<long>(te.regular.size());
    auto edge = [&](long k) { return te.edge_t_s[static_cast<std::size_t>(k)]; };
    auto regular = [&](long r) { return r >= 0 && r < n_rev && te.regular[static_cast<std::size_t>(r)]; };
    auto half_bin_s = [&](long r) { return 0.5 * grid.bin_rad / kTwoPi * (edge(r + 1) - edge(r)); };
    DrumAngles d;
    long k = -1; // t[i] in [edge k, edge k+1); -1 before the first edge, n_rev after the last
    for (std::size_t i = 0; i < t.size(); ++i) {
        while (k < n_rev && t[i] >= edge(k + 1))
            ++k;
        long r = k; // the revolution whose angle sample i gets
        if (!regular(k)) {
            if (regular(k - 1) && i > 0 && t[i - 1] <= edge(k) + half_bin_s(k - 1))
                r = k - 1; // just after the end of revolution k-1
            else if (regular(k + 1) && i + 1 < t.size() && t[i + 1] >= edge(k + 1) - half_bin_s(k + 1))
                r = k + 1; // just before the start of revolution k+1
            else
                continue;
        }
        d.angle.push_back(kTwoPi * (static_cast<double>(r) + (t[i] - edge(r)) / (edge(r + 1) - edge(r))));
        d.rows.push_back(i);
    }
    return d;
}

} // namespace

TachoEdges detect_tacho_edges(std::span<const double> t, std::span<const double> v, const std::string& source,
                              std::vector<std::string>& warnings) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double x : v)
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    if (!(hi > lo)) throw Error(fmt::format("{}: tachometer signal is flat or missing: no pulses", source));
    const double mid = 0.5 * (lo + hi), th_lo = lo + 0.3 * (hi - lo), th_hi = lo + 0.7 * (hi - lo);
    TachoEdges te;
    bool high = true; // start "high" so a recording that begins inside a pulse gives no edge at t0
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v[i])) continue;
        if (high && v[i] <= th_lo) high = false;
        if (!high && v[i] >= th_hi) {
            high = true;
            std::size_t k = i; // last finite sample below the mid level, then interpolate to it
            while (k > 0 && !(std::isfinite(v[k - 1]) && v[k - 1] < mid))
                --k;
            if (k == 0) continue;
            std::size_t j = k; // first finite sample at or above mid after k-1
            while (j < i && !(std::isfinite(v[j]) && v[j] >= mid))
                ++j;
            const double w = (mid - v[k - 1]) / (v[j] - v[k - 1]);
            te.edge_t_s.push_back(t[k - 1] + w * (t[j] - t[k - 1]));
        }
    }
    if (te.edge_t_s.size() < 3)
        throw Error(fmt::format("{}: only {} tachometer edges found; at least 3 (2 revolutions) needed",
                                source, te.edge_t_s.size()));
    auto periods = [&] {
        std::vector<double> p;
        for (std::size_t k = 1; k < te.edge_t_s.size(); ++k)
            p.push_back(te.edge_t_s[k] - te.edge_t_s[k - 1]);
        return p;
    };
    te.median_period_s = median(periods());
    // Glitches: an edge closer than half a period to its predecessor. Drop
    // whichever of the two leaves the period closer to the median.
    for (std::size_t k = 1; k < te.edge_t_s.size();) {
        auto& e = te.edge_t_s;
        if (e[k] - e[k - 1] >= 0.5 * te.median_period_s) {
            ++k;
            continue;
        }
        std::size_t drop = k;
        if (k >= 2 && std::abs(e[k] - e[k - 2] - te.median_period_s) <
                          std::abs(e[k - 1] - e[k - 2] - te.median_period_s))
            drop = k - 1;
        warnings.push_back(
            fmt::format("{}: spurious tachometer edge at t = {:.6g} s ignored", source, e[drop]));
        e.erase(e.begin() + static_cast<long>(drop));
    }
    const auto p = periods();
    te.median_period_s = median(p);
    te.regular.resize(p.size());
    // Spread of the regular periods only: a missing pulse (even the first) is reported above.
    double pmin = std::numeric_limits<double>::infinity(), pmax = -pmin;
    for (std::size_t k = 0; k < p.size(); ++k) {
        te.regular[k] = p[k] <= 1.5 * te.median_period_s;
        if (!te.regular[k])
            warnings.push_back(
                fmt::format("{}: missing tachometer pulse between t = {:.6g} s and {:.6g} s; that "
                            "interval is not used",
                            source, te.edge_t_s[k], te.edge_t_s[k + 1]));
        else
            pmin = std::min(pmin, p[k]), pmax = std::max(pmax, p[k]);
    }
    if (pmax > 1.05 * pmin) // false without any regular period (inf > inf)
        warnings.push_back(
            fmt::format("{}: revolution period varies from {:.5g} s to {:.5g} s (> 5 %); angles are "
                        "interpolated linearly in time within each revolution",
                        source, pmin, pmax));
    return te;
}

DemReference dem_reference_from_run(const std::filesystem::path& run_dir, double bin_deg, int discard) {
    const RunInput in = load_run(run_dir);
    AnalyzeOptions opt;
    opt.bin_deg = bin_deg;
    opt.discard = discard;
    const RunAnalysis r = analyze_run(in, opt);
    DemReference d;
    d.source = run_dir.string();
    d.p_dem_mill_w = in.p_dem_mill_w;
    d.omega_rad_s = r.omega_rad_s;
    d.fn_ff = r.faces[face_index(Face::FF)].normal.mean;
    d.fn_bf = r.faces[face_index(Face::BF)].normal.mean;
    return d;
}

ExperimentAnalysis analyze_experiment(const CsvTable& data, const ExperimentOptions& opt,
                                      std::optional<DemReference> dem) {
    ExperimentAnalysis res;
    res.options = opt;
    res.grid = make_grid(opt.bin_deg);
    if (opt.discard < 0) throw Error("--discard must be >= 0");
    const auto& t = data.col("t_s");
    check_time_axis(data, t, res.warnings);
    const TachoEdges te = detect_tacho_edges(t, data.col("tacho_v"), data.source, res.warnings);
    // Regular revolutions, first `discard` dropped.
    std::vector<std::size_t> revs;
    for (std::size_t k = 0; k < te.regular.size(); ++k)
        if (te.regular[k]) revs.push_back(k);
    if (revs.size() < 2)
        throw Error(
            fmt::format("{}: fewer than 2 regular revolutions between tachometer edges", data.source));
    if (revs.size() <= static_cast<std::size_t>(opt.discard))
        throw Error(fmt::format("{}: {} regular revolutions, none left after discarding {}", data.source,
                                revs.size(), opt.discard));
    revs.erase(revs.begin(), revs.begin() + opt.discard);
    res.n_revolutions = static_cast<int>(revs.size());
    const DrumAngles drum = drum_angles(t, te, res.grid);
    const std::vector<double>& angle = drum.angle;
    const std::vector<std::size_t>& rows = drum.rows;
    const double max_gap = default_max_gap_rad(angle, res.grid);
    // Calibrated signal of one instrumented lifter, on the selected samples.
    auto channel = [&](const std::string& col, const std::string& key, std::optional<double> cal_override,
                       const std::string& angle_key, std::string& unit, bool& has) {
        std::vector<double> value;
        if (!data.has(col)) return value;
        has = true;
        if (!data.has_meta(angle_key))
            throw input_error(data.source, 0, angle_key,
                              fmt::format("header key required with column '{}'", col));
        const double cal = cal_override.value_or(data.meta_number(key + "_cal", 1.0));
        const double offset = data.meta_number(key + "_offset", 0.0);
        unit = data.meta.count(key + "_unit") ? data.meta.at(key + "_unit") : std::string("N");
        const auto& raw = data.col(col);
        value.resize(rows.size());
        for (std::size_t r = 0; r < rows.size(); ++r)
            value[r] = cal * (raw[rows[r]] - offset);
        return value;
    };
    const auto ff_val = channel("ff_raw", "ff", opt.ff_cal, "tacho_ff_angle_deg", res.ff_unit, res.has_ff);
    const auto bf_val = channel("bf_raw", "bf", opt.bf_cal, "tacho_bf_angle_deg", res.bf_unit, res.has_bf);
    if (!res.has_ff && !res.has_bf)
        throw input_error(data.source, 0, "",
                          "neither 'ff_raw' nor 'bf_raw' column present: nothing to average");
    auto average = [&](const std::vector<double>& val, const std::string& angle_key,
                       const std::string& name) {
        const double face0 = data.meta_number(angle_key, 0) / kDegPerRad;
        std::vector<PulseSource> src;
        for (auto rev : revs)
            src.push_back({Channel{angle, val, face0}, face0 + kTwoPi * static_cast<double>(rev),
                           fmt::format("{}_rev{}", name, rev + 1)});
        PulseAverage pa = average_pulses(src, res.grid, max_gap); // same path as the virtual sensors
        for (const auto& r : pa.rejected)
            res.warnings.push_back("pulse " + r);
        if (pa.pulses.empty()) throw Error(fmt::format("{}: no usable {} pulse", data.source, name));
        return pa;
    };
    if (res.has_ff) res.ff = average(ff_val, "tacho_ff_angle_deg", "ff");
    if (res.has_bf) res.bf = average(bf_val, "tacho_bf_angle_deg", "bf");
    // Shaft torque and P_Exp = T omega over the used revolutions.
    double used_time = 0;
    for (auto rev : revs)
        used_time += te.edge_t_s[rev + 1] - te.edge_t_s[rev];
    res.omega_rad_s = kTwoPi * static_cast<double>(revs.size()) / used_time;
    res.t_exp_nm = res.p_exp_w = kNaN;
    if (data.has("torque_raw")) {
        res.has_torque = true;
        const double cal = opt.torque_cal.value_or(data.meta_number("torque_cal", 1.0));
        const double offset = data.meta_number("torque_offset", 0.0);
        const auto& raw = data.col("torque_raw");
        std::vector<double> torque(raw.size());
        for (std::size_t i = 0; i < raw.size(); ++i)
            torque[i] = cal * (raw[i] - offset);
        // T-bar: integral over each used revolution (interpolated to its edges)
        // over their total duration. A left-out interval between them must
        // weigh nothing; a sample-weighted mean of the samples inside them gave
        // the two samples beside it half the hole each (+10 % with a 30 %
        // torque ripple at the lifter passages).
        TimeIntegral sum;
        for (auto rev : revs) {
            const TimeIntegral part = time_integral(t, torque, te.edge_t_s[rev], te.edge_t_s[rev + 1]);
            sum.integral += part.integral, sum.covered_s += part.covered_s;
        }
        if (!(sum.covered_s > 0))
            throw Error(fmt::format("{}: no shaft-torque samples in the used revolutions", data.source));
        res.t_exp_nm = sum.integral / sum.covered_s;
        res.p_exp_w = res.t_exp_nm * res.omega_rad_s;
    } else {
        res.warnings.push_back("no 'torque_raw' column: P_Exp not computed");
    }
    res.diff_exp_dem_pct = kNaN;
    if (dem) {
        if (std::abs(dem->omega_rad_s - res.omega_rad_s) > 0.02 * res.omega_rad_s)
            res.warnings.push_back(
                fmt::format("DEM run omega {:.5g} rad/s differs from the measured {:.5g} rad/s by "
                            "more than 2 %: not the same operating condition?",
                            dem->omega_rad_s, res.omega_rad_s));
        if (dem->fn_ff.size() != res.grid.n || dem->fn_bf.size() != res.grid.n)
            throw Error("DEM reference averages are on a different angular grid");
        if (!dem->p_dem_mill_w)
            res.warnings.push_back(dem->source +
                                   ": summary.json has no p_dem_mill_w; diff_exp_dem_pct is null");
        else if (std::isfinite(res.p_exp_w) && res.p_exp_w != 0)
            res.diff_exp_dem_pct =
                100.0 * std::abs(*dem->p_dem_mill_w - res.p_exp_w) / std::abs(res.p_exp_w); // eq. 34
        res.dem = std::move(dem);
    }
    return res;
}

} // namespace ms::analysis
