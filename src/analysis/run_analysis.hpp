#pragma once
// `millsense analyze`: the virtual-sensor methodology of paper §4 applied to a
// run folder (local forces, pulses, averages, time delay, torques, P_Forces).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/face_geometry.hpp"
#include "analysis/load_shape.hpp"
#include "analysis/pulse_average.hpp"
#include "analysis/run_input.hpp"

namespace ms::analysis {

struct AnalyzeOptions {
    double theta_ref_deg = 135.0; // front-face reference position for pulse separation
    double bin_deg = 0.5;         // angular grid
    // Leading pulses dropped per sensor. The paper drops its first pulse because
    // its signal starts at t = 0, with the load still forming; here pulses are
    // taken inside the steady-state window only, so none is dropped: with the
    // study's 3-revolution window a sensor has 2 complete pulses, and dropping
    // one doubled the variance of P_Forces.
    int discard = 0;
    LeverArmChoice lever_arms = LeverArmChoice::Centroid; // eq. 27 corrected (docs/analysis.md)
    bool write_pulses = true;                             // pulses_<face>.csv
    /// Only these sensors (names as in signals.csv, e.g. "vs1"); empty: all.
    /// Lets one all-lifter run show how P_Forces converges with the number
    /// of sensors (docs/analysis.md, "How many pulses").
    std::vector<std::string> sensors;
};

struct FaceResult {
    PulseAverage normal, parallel;                  // F_N, F_P vs the face's own angle
    PulseAverage exact_torque;                      // -tz of the sheet (resisting sign) vs angle
    std::vector<double> torque_profile_nm;          // one lifter, eqs. 27-30, vs angle
    std::vector<double> torque_nm, exact_torque_nm; // all lifters (eq. 31), per window sample
    double mean_torque_nm = 0, mean_exact_torque_nm = 0;
    // Only when every lifter carries a sensor: the direct sum over lifters.
    std::vector<double> direct_torque_nm, direct_exact_torque_nm;
    double mean_direct_torque_nm = 0, mean_direct_exact_torque_nm = 0;
};

struct RunAnalysis {
    AnalyzeOptions options;
    AngularGrid grid;
    LifterGeometry geometry;
    FaceAngles angles;
    LeverArms arms, arms_paper, arms_centroid;
    std::array<FaceResult, 4> faces; // indexed by face_index()
    std::vector<std::string> sensor_names;
    std::vector<int> pulses_per_sensor; // before rejection, after discard
    int n_pulses = 0;                   // pooled FF pulses accepted
    bool all_lifters = false;
    double window_start_s = 0, window_end_s = 0, revolutions = 0;
    std::string
        window_start_rule;  // "detected", "set", "forced", "not_detected" or "unknown" (from summary.json)
    double omega_rad_s = 0; // mean over the window from the drum angle
    std::vector<double> t_s, mill_angle_rad, ring_torque_nm; // window samples; ring = -ring_tz
    double p_forces_w = 0, p_forces_exact_w = 0, p_forces_paper_w = 0, p_forces_centroid_w = 0;
    double p_dem_ring_w = 0, p_ring_from_signals_w = 0;
    double diff_forces_dem_pct = 0, diff_forces_exact_dem_pct = 0;
    double p_direct_w = 0, p_direct_exact_w = 0;
    // P_Forces from each pooled pulse alone (eq. 32 with that pulse as the
    // average), labels as in pulses_<face>.csv; their scatter gives the
    // standard error of P_Forces, treating pulses as independent samples.
    std::vector<std::string> pulse_power_labels;
    std::vector<double> pulse_power_w;
    double p_forces_pulse_sd_w = 0, p_forces_stderr_w = 0;
    LoadShape load_shape;
    std::vector<std::string> warnings;

    nlohmann::json to_json() const;
};

RunAnalysis analyze_run(const RunInput& in, const AnalyzeOptions& opt);
inline RunAnalysis analyze_run_dir(const std::filesystem::path& run_dir, const AnalyzeOptions& opt) {
    return analyze_run(load_run(run_dir), opt);
}

/// Writes RUN_DIR/analysis/ (or out_dir) {average_forces,random_rms,
/// average_torques,torques,pulse_powers,pulses_<face>}.csv and
/// analysis.json, each atomically.
void write_run_analysis(const std::filesystem::path& run_dir, const RunAnalysis& res,
                        const std::filesystem::path& out_dir = {});

/// Checks shared by every signal file: time finite and strictly increasing,
/// sampling regularity (warnings), angle non-decreasing. Throws ms::Error.
void check_time_axis(const CsvTable& t, const std::vector<double>& time_s,
                     std::vector<std::string>& warnings);

} // namespace ms::analysis
