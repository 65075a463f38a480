#include "fixture.hpp"

#include <array>
#include <cmath>
#include <random>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analysis/csv_table.hpp"
#include "analysis/pulse_average.hpp"

namespace ms::analysis::testing {

constexpr double kPiT = 3.14159265358979323846;

double Bump::at(double a) const {
    double d = std::remainder(a - centre_deg * kPiT / 180, 2 * kPiT);
    const double w = half_width_deg * kPiT / 180;
    return std::abs(d) < w ? peak * 0.5 * (1 + std::cos(kPiT * d / w)) : 0.0;
}

double Bump::mean_over_revolution() const {
    return peak * (half_width_deg * kPiT / 180) / (2 * kPiT);
}

FaceProfiles default_profiles() {
    FaceProfiles p;
    // Loosely the paper's Fig. 21 shapes: FF loaded from toe to shoulder, BF hit by cataracts above the toe.
    p.normal[face_index(Face::FF)] = {320, 70, 200};
    p.parallel[face_index(Face::FF)] = {330, 50, 60};
    p.normal[face_index(Face::AL)] = {300, 60, 120};
    p.parallel[face_index(Face::AL)] = {310, 50, -50};
    p.normal[face_index(Face::BF)] = {200, 40, 80};
    p.parallel[face_index(Face::BF)] = {210, 30, 40};
    p.normal[face_index(Face::TF)] = {340, 40, 60};
    p.parallel[face_index(Face::TF)] = {350, 30, 45};
    return p;
}

namespace {

// The face geometry written out here by hand, not taken from the production
// transforms that the analysis inverts (face_frame, to_global, lever_arms,
// paper_face_torque_nm), so that an error in those does not cancel.
//
// Frames: docs/analysis.md's table, at the face-centre angle th, with
// e_r = (cos th, sin th) and e_t = (-sin th, cos th): FF compressive normal
// sin(a) e_r - cos(a) e_t, parallel -(cos(a) e_r + sin(a) e_t); AL and TF
// normal e_r, parallel -e_t; BF normal e_t, parallel e_r.
std::array<double, 2> force_by_hand(Face f, double th, double a, double fn, double fp) {
    const double er[2] = {std::cos(th), std::sin(th)}, et[2] = {-std::sin(th), std::cos(th)};
    double n[2], q[2];
    for (int k = 0; k < 2; ++k)
        switch (f) {
        case Face::FF:
            n[k] = std::sin(a) * er[k] - std::cos(a) * et[k];
            q[k] = -(std::cos(a) * er[k] + std::sin(a) * et[k]);
            break;
        case Face::AL:
        case Face::TF:
            n[k] = er[k];
            q[k] = -et[k];
            break;
        case Face::BF:
            n[k] = et[k];
            q[k] = er[k];
            break;
        }
    return {fn * n[0] + fp * q[0], fn * n[1] + fp * q[1]};
}

// Lever arms: each face's centre is the midpoint of its two corners in the
// lifter's frame (FaceGeometry.CentroidArmsAreTheDistancesOfTheFaceMidpoints
// has the construction); the adjacent liner's is the drum radius.
double arm_by_hand(Face f, const LifterGeometry& g) {
    const double R = 0.5 * g.diameter_m, h = g.lifter_height_m, wb = g.base_width_m;
    const double wt = wb - h * std::tan(g.front_face_angle_rad);
    switch (f) {
    case Face::FF:
        return std::hypot(R - 0.5 * h, 0.5 * (wb + wt));
    case Face::AL:
        return R;
    case Face::BF:
        return R - 0.5 * h;
    case Face::TF:
        return std::hypot(R - h, 0.5 * wt);
    }
    return 0;
}

// Face-centre angles from the back face, from the corners of the lifter's
// section in its own frame (radial coordinate from the axis, tangential from
// the back face): BF (R - h/2, 0), TF (R - h, w_t / 2), FF (R - h/2,
// (w_b + w_t) / 2); the adjacent liner's centre is the paper's (eq. 11: half
// the lifter pitch past the lifter, plus half of beta = 2 (eps - gamma)).
// Written here rather than taken from face_angles(), which the analysis
// uses to place its frames.
double angle_by_hand(Face f, const LifterGeometry& g) {
    const double R = 0.5 * g.diameter_m, h = g.lifter_height_m, wb = g.base_width_m;
    const double wt = wb - h * std::tan(g.front_face_angle_rad);
    const double tf = std::atan2(0.5 * wt, R - h), ff = std::atan2(0.5 * (wb + wt), R - 0.5 * h);
    switch (f) {
    case Face::BF:
        return 0;
    case Face::TF:
        return tf;
    case Face::FF:
        return ff;
    case Face::AL:
        return kPiT / g.n_lifters + (ff - tf);
    }
    return 0;
}

// The z-torque about the drum axis of force g applied at the face centre
// r e_r(th): r (e_r x g)_z. (The analysis' resisting-positive torque is minus this.)
double tz_by_hand(double r, double th, std::array<double, 2> g) {
    return r * (std::cos(th) * g[1] - std::sin(th) * g[0]);
}

} // namespace

RunInput make_run(const FixtureSpec& spec, const FaceProfiles& prof) {
    RunInput in;
    in.source = "fixture";
    in.omega_rad_s = spec.omega_rad_s;
    in.geometry = spec.geometry;
    const double period = 2 * kPiT / spec.omega_rad_s;
    in.window_start_s = spec.window_first_rev * period;
    in.window_end_s = spec.revolutions_total * period;
    for (std::size_t k = 0; k < spec.theta0_deg.size(); ++k)
        in.sensors.push_back({"vs" + std::to_string(k + 1),
                              spec.lifter.empty() ? static_cast<int>(k) : spec.lifter[k],
                              spec.theta0_deg[k] * kPiT / 180, std::nullopt});
    LeverArms arms; // by hand, as the signals are made (not lever_arms())
    arms.ff_m = arm_by_hand(Face::FF, spec.geometry);
    arms.al_m = arm_by_hand(Face::AL, spec.geometry);
    arms.bf_m = arm_by_hand(Face::BF, spec.geometry);
    arms.tf_m = arm_by_hand(Face::TF, spec.geometry);
    const double alpha = spec.geometry.front_face_angle_rad;
    const auto n =
        static_cast<std::size_t>(std::llround(spec.revolutions_total * period * spec.sample_rate_hz));
    CsvTable& t = in.signals;
    t.source = "fixture signals.csv";
    t.columns = {"t_s", "mill_angle_rad", "omega_rad_s"};
    for (const auto& s : in.sensors)
        for (Face f : kFaces)
            for (const char* q : {"fx_n", "fy_n", "fz_n", "tz_nm"})
                t.columns.push_back(sheet_column(s.name, f, q));
    for (const char* c : {"ring_tz_nm", "cover1_tz_nm", "cover2_tz_nm"})
        t.columns.push_back(c);
    t.data.assign(t.columns.size(), std::vector<double>(n));
    std::mt19937_64 rng(spec.seed);
    std::normal_distribution<double> noise(0.0, spec.noise_n);
    for (std::size_t i = 0; i < n; ++i) {
        const double time = (static_cast<double>(i) + 0.5) / spec.sample_rate_hz;
        const double mill = spec.omega_rad_s * time;
        std::size_t c = 0;
        t.data[c++][i] = time;
        t.data[c++][i] = mill;
        t.data[c++][i] = spec.omega_rad_s;
        for (const auto& s : in.sensors)
            for (Face f : kFaces) {
                const int fi = face_index(f);
                const double th = s.theta0_rad + angle_by_hand(f, spec.geometry) + mill;
                auto g = force_by_hand(f, th, alpha, prof.normal[fi].at(th), prof.parallel[fi].at(th));
                g[0] += spec.noise_n > 0 ? noise(rng) : 0.0;
                g[1] += spec.noise_n > 0 ? noise(rng) : 0.0;
                t.data[c++][i] = g[0];
                t.data[c++][i] = g[1];
                t.data[c++][i] = 0.0;
                const double tz = tz_by_hand(arm_by_hand(f, spec.geometry), th, g);
                t.data[c++][i] = spec.tz_exact_at_paper_arms ? tz : 1.05 * tz;
            }
        // Ring: every lifter carries the deterministic profile (what eq. 24 assumes).
        double ring = 0;
        for (int l = 0; l < spec.geometry.n_lifters; ++l)
            for (Face f : kFaces) {
                const int fi = face_index(f);
                const double th = in.sensors[0].theta0_rad + angle_by_hand(f, spec.geometry) + mill -
                                  l * 2 * kPiT / spec.geometry.n_lifters;
                ring +=
                    tz_by_hand(arm_by_hand(f, spec.geometry), th,
                               force_by_hand(f, th, alpha, prof.normal[fi].at(th), prof.parallel[fi].at(th)));
            }
        t.data[c++][i] = ring;
        t.data[c++][i] = 0.0;
        t.data[c++][i] = 0.0;
        t.row_line.push_back(static_cast<long>(i) + 2);
    }
    in.p_dem_ring_w = analytic_p_forces_w(spec, prof, arms);
    in.p_dem_mill_w = *in.p_dem_ring_w * 1.1;
    return in;
}

void write_run(const std::filesystem::path& dir, const FixtureSpec& spec, const FaceProfiles& prof) {
    const RunInput in = make_run(spec, prof);
    std::filesystem::create_directories(dir);
    std::vector<const std::vector<double>*> cols;
    for (const auto& c : in.signals.data)
        cols.push_back(&c);
    write_text_atomic(dir / "signals.csv",
                      "# millsense test fixture\n# sample_rate_hz = " + std::to_string(spec.sample_rate_hz) +
                          "\n" + format_csv(in.signals.columns, cols));
    nlohmann::json s;
    s["omega_rad_s"] = spec.omega_rad_s;
    s["speed_frac"] = 0.75;
    s["fill_frac"] = 0.30;
    s["p_dem_ring_w"] = *in.p_dem_ring_w;
    s["p_dem_cover1_w"] = 0.0;
    s["p_dem_cover2_w"] = 0.0;
    s["p_dem_mill_w"] = *in.p_dem_mill_w;
    s["window_start_s"] = *in.window_start_s;
    s["window_end_s"] = *in.window_end_s;
    s["geometry"] = {{"diameter_m", spec.geometry.diameter_m},
                     {"length_m", 0.06},
                     {"n_lifters", spec.geometry.n_lifters},
                     {"lifter_height_m", spec.geometry.lifter_height_m},
                     {"lifter_base_width_m", spec.geometry.base_width_m},
                     {"front_face_angle_deg", spec.geometry.front_face_angle_rad * 180 / kPiT}};
    s["sensors"] = nlohmann::json::array();
    for (const auto& si : in.sensors)
        s["sensors"].push_back(
            {{"name", si.name}, {"lifter", si.lifter}, {"theta0_deg", si.theta0_rad * 180 / kPiT}});
    write_text_atomic(dir / "summary.json", s.dump(2));
}

double analytic_p_forces_w(const FixtureSpec& spec, const FaceProfiles& prof, const LeverArms& arms) {
    const double a = spec.geometry.front_face_angle_rad;
    auto mn = [&](Face f) { return prof.normal[face_index(f)].mean_over_revolution(); };
    auto mp = [&](Face f) { return prof.parallel[face_index(f)].mean_over_revolution(); };
    const double t1 = arms.ff_m * (mn(Face::FF) * std::cos(a) + mp(Face::FF) * std::sin(a)) // eq. 27
                      + arms.al_m * mp(Face::AL)                                            // eq. 28
                      - arms.bf_m * mn(Face::BF)                                            // eq. 29
                      + arms.tf_m * mp(Face::TF);                                           // eq. 30
    return spec.omega_rad_s * spec.geometry.n_lifters * t1;
}

namespace {
std::filesystem::path test_root() {
    return std::filesystem::temp_directory_path() / ("millsense_test_analysis_" + std::to_string(::getpid()));
}
// Removes this process's temporary folders when the test program ends.
struct TempCleanup : ::testing::Environment {
    void TearDown() override {
        std::error_code ec;
        std::filesystem::remove_all(test_root(), ec);
    }
};
[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new TempCleanup);
} // namespace

std::filesystem::path fresh_dir(const std::string& name) {
    auto d = test_root() / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

} // namespace ms::analysis::testing
