#include "analysis/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/run_analysis.hpp"
#include "analysis/time_delay.hpp"
#include "common/error.hpp"

namespace ms::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

double median_of(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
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
    te.median_period_s = median_of(periods());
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
    te.median_period_s = median_of(p);
    te.regular.resize(p.size());
    double pmin = p[0], pmax = p[0];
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
    if (pmax > 1.05 * pmin)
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
    // Drum angle of each sample inside a regular revolution (any one, discarded
    // or not, so that bins at pulse ends see their neighbours): 2 pi per edge.
    std::vector<double> angle, tsel;
    std::vector<std::size_t> rows;
    std::size_t k = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        while (k < te.regular.size() && t[i] >= te.edge_t_s[k + 1])
            ++k;
        if (k >= te.regular.size() || t[i] < te.edge_t_s[0] || !te.regular[k]) continue;
        const double frac = (t[i] - te.edge_t_s[k]) / (te.edge_t_s[k + 1] - te.edge_t_s[k]);
        angle.push_back(kTwoPi * (static_cast<double>(k) + frac));
        tsel.push_back(t[i]);
        rows.push_back(i);
    }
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
    const double t0 = te.edge_t_s[revs.front()], t1 = te.edge_t_s[revs.back() + 1];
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
        std::vector<double> tt, tv;
        for (std::size_t r = 0; r < rows.size(); ++r) {
            const double ti = tsel[r];
            if (ti < t0 || ti > t1) continue;
            const double rev_pos = angle[r] / kTwoPi;
            const auto rev = static_cast<std::size_t>(std::floor(rev_pos));
            if (std::find(revs.begin(), revs.end(), rev) == revs.end()) continue;
            tt.push_back(ti);
            tv.push_back(cal * (raw[rows[r]] - offset));
        }
        if (tt.size() < 2)
            throw Error(fmt::format("{}: no shaft-torque samples in the used revolutions", data.source));
        res.t_exp_nm = time_weighted_mean(tt, tv);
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
