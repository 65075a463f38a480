#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analysis/csv_table.hpp"
#include "analysis/run_analysis.hpp"
#include "common/error.hpp"
#include "fixture.hpp"

using namespace ms::analysis;
using namespace ms::analysis::testing;

namespace {
constexpr double kPiR = 3.14159265358979323846;

double peak_of(const Bump& b) {
    return std::abs(b.peak);
}

// Max |recovered - prescribed| over the grid, for face f, normal or parallel.
double max_error(const RunAnalysis& r, const FaceProfiles& p, Face f, bool normal) {
    const FaceResult& fr = r.faces[face_index(f)];
    const auto& mean = normal ? fr.normal.mean : fr.parallel.mean;
    const Bump& b = normal ? p.normal[face_index(f)] : p.parallel[face_index(f)];
    double e = 0;
    for (std::size_t j = 0; j < r.grid.n; ++j)
        e = std::max(e, std::abs(mean[j] - b.at(r.grid.centre_rad(j))));
    return e;
}
} // namespace

// Prescribed profiles + white noise (sigma 0.3 N per global component, so
// also per local component: the frames are orthonormal). 18 pulses (3
// sensors) x ~1.4 samples per 0.5 deg bin: sigma of a bin mean ~0.07 N, the
// max over 720 bins (< 4.5 sigma) ~0.30 N, below 1 % of the smallest peak (40 N).
TEST(RunAnalysis, RecoversAveragesNoiseAndPower) {
    FixtureSpec spec;
    spec.noise_n = 0.3;
    spec.revolutions_total = 8;
    const FaceProfiles prof = default_profiles();
    const RunAnalysis r = analyze_run(make_run(spec, prof), AnalyzeOptions{});
    EXPECT_EQ(r.n_pulses, 3 * 6); // 7 revolutions in the window: 6 complete pulses per sensor
    for (Face f : kFaces) {
        EXPECT_LT(max_error(r, prof, f, true), 0.01 * peak_of(prof.normal[face_index(f)])) << face_name(f);
        EXPECT_LT(max_error(r, prof, f, false), 0.01 * peak_of(prof.parallel[face_index(f)])) << face_name(f);
        // Random part RMS vs the injected sigma: pooled over the grid, ~15 x 1.4 samples per bin -> 2 %
        // spread.
        for (const auto* pa : {&r.faces[face_index(f)].normal, &r.faces[face_index(f)].parallel}) {
            double ms2 = 0;
            for (double x : pa->random_rms)
                ms2 += x * x;
            EXPECT_NEAR(std::sqrt(ms2 / static_cast<double>(r.grid.n)), spec.noise_n, 0.05 * spec.noise_n)
                << face_name(f);
        }
    }
    // Eq. 32 in closed form; noise averages out to ~1e-4 relative, bin
    // discretisation of the bumps is second order: 0.2 %.
    const double p = analytic_p_forces_w(spec, prof, r.arms_centroid);
    EXPECT_NEAR(r.p_forces_w, p, 2e-3 * std::abs(p));
    EXPECT_NEAR(r.p_forces_exact_w, p, 2e-3 * std::abs(p)); // fixture tz = -(paper torque)
    EXPECT_LT(r.diff_forces_dem_pct, 0.2);
    EXPECT_NEAR(r.p_ring_from_signals_w, p, 2e-3 * std::abs(p));
    EXPECT_NEAR(r.omega_rad_s, spec.omega_rad_s, 1e-9);
}

// The exact torque path is independent of the lever arms: a fixture whose tz
// is 5 % larger than the paper torque shows up as a 5 % difference.
TEST(RunAnalysis, ExactTorqueQuantifiesLeverArmError) {
    FixtureSpec spec;
    spec.tz_exact_at_paper_arms = false;
    const RunAnalysis r = analyze_run(make_run(spec, default_profiles()), AnalyzeOptions{});
    EXPECT_NEAR(r.p_forces_exact_w / r.p_forces_w, 1.05, 1e-3);
    EXPECT_NEAR(r.to_json()["lever_arm_error_pct"].get<double>(), 100 * (1 / 1.05 - 1), 0.1);
}

// Eq. 24: with every lifter recorded (K = N_lf, deterministic profiles), the
// time-delay sum of the average pulse equals the direct sum over lifters at
// every sample, to the bin/interpolation error (<0.2 % of the torque scale).
TEST(RunAnalysis, TimeDelaySumEqualsDirectSumOverLifters) {
    FixtureSpec spec;
    spec.geometry.n_lifters = 12;
    spec.theta0_deg.clear();
    for (int i = 0; i < 12; ++i)
        spec.theta0_deg.push_back(90 + 30.0 * i);
    spec.revolutions_total = 4;
    spec.sample_rate_hz = 500;
    const RunAnalysis r = analyze_run(make_run(spec, default_profiles()), AnalyzeOptions{});
    ASSERT_TRUE(r.all_lifters);
    for (Face f : kFaces) {
        const FaceResult& fr = r.faces[face_index(f)];
        double scale = 0;
        for (double x : fr.direct_torque_nm)
            scale = std::max(scale, std::abs(x));
        for (std::size_t k = 0; k < fr.torque_nm.size(); ++k)
            ASSERT_NEAR(fr.torque_nm[k], fr.direct_torque_nm[k], 2e-3 * scale)
                << face_name(f) << " sample " << k;
        EXPECT_NEAR(fr.mean_torque_nm, fr.mean_direct_torque_nm, 2e-3 * scale);
    }
    EXPECT_NEAR(r.p_forces_w, r.p_direct_w, 2e-3 * std::abs(r.p_direct_w));
}

// Each pulse's own P_Forces: with identical revolutions they all equal the
// pooled P_Forces (their mean is eq. 32 over whole revolutions), so the
// standard error only reflects the injected noise, far below 0.1 %.
TEST(RunAnalysis, PerPulsePowerAndSensorSubset) {
    FixtureSpec spec;
    spec.noise_n = 0.3;
    spec.revolutions_total = 8;
    const RunInput in = make_run(spec, default_profiles());
    const RunAnalysis r = analyze_run(in, AnalyzeOptions{});
    ASSERT_EQ(r.pulse_power_w.size(), static_cast<std::size_t>(r.n_pulses));
    double mean = 0;
    for (double p : r.pulse_power_w)
        mean += p / static_cast<double>(r.pulse_power_w.size());
    EXPECT_NEAR(mean, r.p_forces_w, 1e-3 * std::abs(r.p_forces_w));
    EXPECT_LT(r.p_forces_stderr_w, 1e-3 * std::abs(r.p_forces_w));
    EXPECT_EQ(r.pulse_power_labels.front(), r.faces[face_index(Face::FF)].normal.labels.front());

    AnalyzeOptions one;
    one.sensors = {"vs2"};
    const RunAnalysis r2 = analyze_run(in, one);
    EXPECT_EQ(r2.sensor_names, std::vector<std::string>{"vs2"});
    EXPECT_EQ(r2.n_pulses, 6);
    EXPECT_NEAR(r2.p_forces_w, r.p_forces_w, 2e-3 * std::abs(r.p_forces_w));
    bool warned = false; // 6 pulses: the small-sample warning names the standard error
    for (const auto& w : r2.warnings)
        warned = warned || w.find("standard error") != std::string::npos;
    EXPECT_TRUE(warned);

    AnalyzeOptions bad;
    bad.sensors = {"vs9"};
    try {
        analyze_run(in, bad);
        FAIL() << "unknown sensor accepted";
    } catch (const ms::Error& e) {
        EXPECT_NE(std::string(e.what()).find("'vs9'"), std::string::npos) << e.what();
    }
}

// --discard drops each sensor's leading pulses (the paper's practice for a
// signal that starts with the load still forming); none by default, since
// the pulses come from the steady-state window.
TEST(RunAnalysis, DiscardDropsLeadingPulses) {
    FixtureSpec spec;
    spec.revolutions_total = 8;
    const RunInput in = make_run(spec, default_profiles());
    AnalyzeOptions opt;
    EXPECT_EQ(opt.discard, 0);
    opt.discard = 1;
    const RunAnalysis r = analyze_run(in, opt);
    EXPECT_EQ(r.n_pulses, 3 * 5);
    EXPECT_EQ(r.pulses_per_sensor, (std::vector<int>{5, 5, 5}));
    opt.discard = 6; // nothing left: an error, not an empty average
    try {
        analyze_run(in, opt);
        FAIL() << "analysed without a pulse";
    } catch (const ms::Error& e) {
        EXPECT_NE(std::string(e.what()).find("no usable pulse"), std::string::npos) << e.what();
    }
}

// One pulse has no scatter estimate; it still gets a warning (the standard
// error warning needs two).
TEST(RunAnalysis, SinglePulseWarns) {
    FixtureSpec spec;
    spec.revolutions_total = 8;
    AnalyzeOptions opt;
    opt.sensors = {"vs1"};
    opt.discard = 5;
    const RunAnalysis r = analyze_run(make_run(spec, default_profiles()), opt);
    ASSERT_EQ(r.n_pulses, 1);
    EXPECT_FALSE(std::isfinite(r.p_forces_stderr_w));
    bool warned = false;
    for (const auto& w : r.warnings)
        warned = warned || w.find("only 1 pulse pooled") != std::string::npos;
    EXPECT_TRUE(warned);
}

// A window the simulation started at its transient limit (means still
// drifting) is analysed but flagged, in the warnings and in analysis.json.
TEST(RunAnalysis, WindowWithoutDetectedSteadyStateWarns) {
    FixtureSpec spec;
    RunInput in = make_run(spec, default_profiles());
    auto flagged = [](const RunAnalysis& r) {
        for (const auto& w : r.warnings)
            if (w.find("without a detected steady state") != std::string::npos) return true;
        return false;
    };
    for (const char* rule : {"detected", "set", "unknown"}) {
        in.window_start_rule = rule;
        const RunAnalysis r = analyze_run(in, {});
        EXPECT_FALSE(flagged(r)) << rule;
        EXPECT_EQ(r.window_start_rule, rule);
    }
    for (const char* rule : {"forced", "not_detected"}) {
        in.window_start_rule = rule;
        EXPECT_TRUE(flagged(analyze_run(in, {}))) << rule;
    }
}

TEST(RunAnalysis, NoSteadyStateIsAnError) {
    FixtureSpec spec;
    RunInput in = make_run(spec, default_profiles());
    in.window_start_s.reset();
    EXPECT_THROW(analyze_run(in, {}), ms::Error);
    RunInput short_window = make_run(spec, default_profiles());
    short_window.window_start_s = *short_window.window_end_s - 1.5; // 1.5 revolutions at 1 rev/s
    try {
        analyze_run(short_window, {});
        FAIL();
    } catch (const ms::Error& e) {
        EXPECT_NE(std::string(e.what()).find("no steady state"), std::string::npos);
    }
}

// NaN samples in one sensor's face: the pulses holding them are rejected and
// reported; the rest still give the right average.
TEST(RunAnalysis, NaNRunRejectsPulsesWithWarning) {
    FixtureSpec spec;
    const FaceProfiles prof = default_profiles();
    RunInput in = make_run(spec, prof);
    auto& fx = in.signals.data[in.signals.index("vs2_FF_fx_n")];
    for (std::size_t i = 3000; i < 3040; ++i)
        fx[i] = NAN; // 40 ms = 14 deg in revolution 4
    const RunAnalysis r = analyze_run(in, {});
    EXPECT_EQ(r.n_pulses, 3 * 4 - 1); // 5 revolutions: 4 complete pulses per sensor, one rejected
    bool warned = false;
    for (const auto& w : r.warnings)
        warned |= w.find("vs2_p") != std::string::npos && w.find("FF") != std::string::npos;
    EXPECT_TRUE(warned);
    EXPECT_LT(max_error(r, prof, Face::FF, true), 0.01 * prof.normal[0].peak);
}

TEST(RunAnalysis, DecreasingAngleOrTimeIsAnError) {
    FixtureSpec spec;
    RunInput in = make_run(spec, default_profiles());
    in.signals.data[in.signals.index("mill_angle_rad")][100] -= 0.1;
    EXPECT_THROW(analyze_run(in, {}), ms::Error);
    RunInput in2 = make_run(spec, default_profiles());
    in2.signals.data[in2.signals.index("t_s")][100] = in2.signals.data[0][99];
    EXPECT_THROW(analyze_run(in2, {}), ms::Error);
}

// Non-uniform sampling (every other sample dropped in the second half) is
// handled by angle binning and reported.
TEST(RunAnalysis, NonUniformSamplingIsHandledAndReported) {
    FixtureSpec spec;
    const FaceProfiles prof = default_profiles();
    RunInput in = make_run(spec, prof);
    CsvTable& t = in.signals;
    const std::size_t n = t.rows();
    for (auto& c : t.data) {
        std::vector<double> kept;
        for (std::size_t i = 0; i < n; ++i)
            if (i < n / 2 || i % 2 == 0) kept.push_back(c[i]);
        c = kept;
    }
    t.row_line.resize(t.data[0].size());
    const RunAnalysis r = analyze_run(in, {});
    bool warned = false;
    for (const auto& w : r.warnings)
        warned |= w.find("non-uniform sampling") != std::string::npos;
    EXPECT_TRUE(warned);
    EXPECT_LT(max_error(r, prof, Face::FF, true), 0.01 * prof.normal[0].peak);
    const double p = analytic_p_forces_w(spec, prof, r.arms_centroid);
    EXPECT_NEAR(r.p_forces_w, p, 2e-3 * std::abs(p));
}

// Files on disk with the interface's names; pulse separation at another theta_ref gives the same averages.
TEST(RunAnalysis, WritesOutputsFromRunFolder) {
    const auto dir = fresh_dir("run");
    FixtureSpec spec;
    write_run(dir, spec, default_profiles());
    AnalyzeOptions opt;
    opt.theta_ref_deg = 100;
    const RunAnalysis r = analyze_run_dir(dir, opt);
    write_run_analysis(dir, r);
    const CsvTable avg = read_csv(dir / "analysis" / "average_forces.csv");
    EXPECT_EQ(avg.columns, (std::vector<std::string>{"theta_deg", "FN_FF", "FP_FF", "FN_AL", "FP_AL", "FN_BF",
                                                     "FP_BF", "FN_TF", "FP_TF"}));
    EXPECT_EQ(avg.rows(), 720u);
    EXPECT_EQ(read_csv(dir / "analysis" / "random_rms.csv").columns, avg.columns);
    const CsvTable tq = read_csv(dir / "analysis" / "torques.csv");
    EXPECT_TRUE(tq.has("T_FF") && tq.has("T_BF_exact") && tq.has("T_ring"));
    EXPECT_TRUE(std::filesystem::exists(dir / "analysis" / "pulses_FF.csv"));
    const auto j = nlohmann::json::parse(read_text(dir / "analysis" / "analysis.json"));
    for (const char* k :
         {"p_forces_w", "p_dem_ring_w", "diff_forces_dem_pct", "t_ff_nm", "t_al_nm", "t_bf_nm", "t_tf_nm",
          "t_ff_exact_nm", "t_al_exact_nm", "t_bf_exact_nm", "t_tf_exact_nm", "p_forces_exact_w", "n_pulses",
          "theta_ref_deg", "toe_deg", "shoulder_deg", "impact_deg", "warnings", "window_start_rule"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["window_start_rule"], "unknown"); // the fixture's summary.json does not say
    EXPECT_DOUBLE_EQ(j["theta_ref_deg"].get<double>(), 100);
    EXPECT_TRUE(j["toe_deg"].is_null()); // no front_view.csv in this fixture, and a warning says so
    EXPECT_LT(j["diff_forces_dem_pct"].get<double>(), 0.2);
    for (auto& entry : std::filesystem::directory_iterator(dir / "analysis"))
        EXPECT_NE(entry.path().extension(), ".tmp");
    (void)kPiR;
}

// summary.json's window_start_rule is read as written; a run written before
// that key falls back on steady_state_detected.
TEST(RunAnalysis, WindowStartRuleFromSummary) {
    const auto dir = fresh_dir("rule");
    FixtureSpec spec;
    write_run(dir, spec, default_profiles());
    const auto path = dir / "summary.json";
    auto s = nlohmann::json::parse(read_text(path));
    s["steady_state_detected"] = false;
    std::ofstream(path) << s.dump();
    EXPECT_EQ(load_run(dir).window_start_rule, "not_detected");
    s["window_start_rule"] = "forced";
    std::ofstream(path) << s.dump();
    EXPECT_EQ(load_run(dir).window_start_rule, "forced");
}

TEST(RunAnalysis, MissingColumnNamesTheFile) {
    const auto dir = fresh_dir("badcol");
    FixtureSpec spec;
    spec.revolutions_total = 3;
    write_run(dir, spec, default_profiles());
    std::string text = read_text(dir / "signals.csv");
    const auto pos = text.find("vs1_BF_fy_n");
    text.replace(pos, 11, "vs1_BF_fy_x");
    write_text_atomic(dir / "signals.csv", text);
    try {
        analyze_run_dir(dir, {});
        FAIL();
    } catch (const ms::Error& e) {
        EXPECT_NE(std::string(e.what()).find("vs1_BF_fy_n"), std::string::npos) << e.what();
    }
}
