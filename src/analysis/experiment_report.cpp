// Output tables and experiment.json of `millsense analyze-experiment`.
#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/csv_table.hpp"
#include "analysis/experiment.hpp"
#include "common/build_info.hpp"
#include "common/error.hpp"

namespace ms::analysis {
namespace {

using nlohmann::json;

json num(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}

std::vector<double> or_nan(const std::vector<double>& v, std::size_t n) {
    return v.size() == n ? v : std::vector<double>(n, std::numeric_limits<double>::quiet_NaN());
}

// Divided by its largest magnitude, so strain and force pulses overlay (Fig. 23).
std::vector<double> normalised(const std::vector<double>& v) {
    double m = 0;
    for (double x : v)
        if (std::isfinite(x)) m = std::max(m, std::abs(x));
    std::vector<double> out(v.size(), std::numeric_limits<double>::quiet_NaN());
    if (m > 0)
        for (std::size_t i = 0; i < v.size(); ++i)
            out[i] = v[i] / m;
    return out;
}

void write_pulses(const std::filesystem::path& path, const PulseAverage& pa,
                  const std::vector<double>& theta) {
    std::vector<std::string> head{"theta_deg"};
    std::vector<const std::vector<double>*> cols{&theta};
    for (std::size_t p = 0; p < pa.pulses.size(); ++p)
        head.push_back(pa.labels[p]), cols.push_back(&pa.pulses[p]);
    write_text_atomic(path, format_csv(head, cols));
}

} // namespace

json ExperimentAnalysis::to_json() const {
    json j;
    j["p_exp_w"] = num(p_exp_w);
    j["t_exp_nm"] = num(t_exp_nm);
    j["omega_rad_s"] = omega_rad_s;
    j["n_revolutions"] = n_revolutions;
    j["n_pulses_ff"] = has_ff ? static_cast<int>(ff.pulses.size()) : 0;
    j["n_pulses_bf"] = has_bf ? static_cast<int>(bf.pulses.size()) : 0;
    j["ff_unit"] = ff_unit;
    j["bf_unit"] = bf_unit;
    j["bin_deg"] = options.bin_deg;
    j["discard"] = options.discard;
    if (dem) {
        j["dem_run"] = dem->source;
        j["p_dem_mill_w"] = dem->p_dem_mill_w ? json(*dem->p_dem_mill_w) : json(nullptr);
        j["diff_exp_dem_pct"] = num(diff_exp_dem_pct);
    }
    j["millsense"] = build_json();
    j["warnings"] = warnings;
    return j;
}

void write_experiment_analysis(const std::filesystem::path& out, const ExperimentAnalysis& r) {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw Error(fmt::format("{}: cannot create folder: {}", out.string(), ec.message()));
    const std::vector<double> theta = r.grid.centres_deg();
    const auto ff = or_nan(r.ff.mean, r.grid.n), bf = or_nan(r.bf.mean, r.grid.n);
    const auto ff_rms = or_nan(r.ff.random_rms, r.grid.n), bf_rms = or_nan(r.bf.random_rms, r.grid.n);
    write_text_atomic(out / "experiment_average.csv",
                      format_csv({"theta_deg", "EXP_FF", "EXP_BF"}, {&theta, &ff, &bf}));
    write_text_atomic(out / "experiment_random_rms.csv",
                      format_csv({"theta_deg", "EXP_FF", "EXP_BF"}, {&theta, &ff_rms, &bf_rms}));
    if (r.has_ff) write_pulses(out / "experiment_pulses_FF.csv", r.ff, theta);
    if (r.has_bf) write_pulses(out / "experiment_pulses_BF.csv", r.bf, theta);
    if (r.dem) {
        const auto eff = normalised(ff), ebf = normalised(bf);
        const auto dff = normalised(r.dem->fn_ff), dbf = normalised(r.dem->fn_bf);
        write_text_atomic(
            out / "overlay_dem.csv",
            format_csv({"theta_deg", "EXP_FF", "EXP_BF", "FN_FF", "FN_BF", "EXP_FF_norm", "EXP_BF_norm",
                        "FN_FF_norm", "FN_BF_norm"},
                       {&theta, &ff, &bf, &r.dem->fn_ff, &r.dem->fn_bf, &eff, &ebf, &dff, &dbf}));
    }
    write_text_atomic(out / "experiment.json", r.to_json().dump(2) + "\n");
}

} // namespace ms::analysis
