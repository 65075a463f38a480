#pragma once
// `millsense analyze-experiment` (paper §5): instrumented-lifter signals,
// photo-tachometer and shaft torque, processed by the same pulse averaging as
// the virtual sensors. File format in docs/analysis.md ("Experiment CSV").
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/csv_table.hpp"
#include "analysis/pulse_average.hpp"

namespace ms::analysis {

struct ExperimentOptions {
    double bin_deg = 0.5;
    int discard = 1; // leading regular revolutions dropped: the paper drops the first of a measurement
    // Command-line overrides of the file's calibration header keys.
    std::optional<double> ff_cal, bf_cal, torque_cal;
};

/// Tachometer rising edges and which revolutions [edge k, edge k+1] are regular.
struct TachoEdges {
    std::vector<double> edge_t_s;
    std::vector<char> regular; // size edge_t_s.size() - 1
    double median_period_s = 0;
};
/// Schmitt-trigger edge detection (30 % / 70 % of the signal range, edge time
/// interpolated at 50 %); edges closer than half the median period are dropped
/// as glitches, revolutions longer than 1.5 median periods (missing pulse)
/// are marked irregular. Every such decision is reported in `warnings`.
TachoEdges detect_tacho_edges(std::span<const double> t_s, std::span<const double> v,
                              const std::string& source, std::vector<std::string>& warnings);

/// What the comparison with a DEM run of the same condition needs.
struct DemReference {
    std::string source;
    std::optional<double> p_dem_mill_w;
    double omega_rad_s = 0;
    std::vector<double> fn_ff, fn_bf; // average F_N,FF and F_N,BF on the same grid
};

/// Analyses the DEM run folder (same bin and options as the experiment) for the comparison.
DemReference dem_reference_from_run(const std::filesystem::path& run_dir, double bin_deg, int discard);

struct ExperimentAnalysis {
    ExperimentOptions options;
    AngularGrid grid;
    bool has_ff = false, has_bf = false, has_torque = false;
    PulseAverage ff, bf;
    std::string ff_unit, bf_unit;
    int n_revolutions = 0; // regular revolutions used
    double omega_rad_s = 0, t_exp_nm = 0, p_exp_w = 0;
    std::optional<DemReference> dem;
    double diff_exp_dem_pct = 0; // eq. 34, NaN without P_DEM,Mill
    std::vector<std::string> warnings;

    nlohmann::json to_json() const;
};

ExperimentAnalysis analyze_experiment(const CsvTable& data, const ExperimentOptions& opt,
                                      std::optional<DemReference> dem = std::nullopt);

/// experiment_average.csv, experiment_random_rms.csv, experiment_pulses_{FF,BF}.csv,
/// overlay_dem.csv (with a DEM run) and experiment.json in out_dir.
void write_experiment_analysis(const std::filesystem::path& out_dir, const ExperimentAnalysis& res);

} // namespace ms::analysis
