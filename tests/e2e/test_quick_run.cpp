// End-to-end checks of the mill job on the reduced SetupD100 case (issue 3
// "Tests" and issue 4 item 2), all on one shared run of cases/quick.toml.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "quick_run.hpp"

namespace fs = std::filesystem;
using e2e::quick_run_dir;
using e2e::read_json;

TEST(E2E, QuickRunPowersArePositiveAndAddUp) {
    const auto s = read_json(quick_run_dir() + "/summary.json");
    const double ring = s["p_dem_ring_w"], c1 = s["p_dem_cover1_w"], c2 = s["p_dem_cover2_w"];
    RecordProperty("p_dem_ring_w", std::to_string(ring));
    EXPECT_GT(ring, 0.0);
    EXPECT_GT(c1, 0.0);
    EXPECT_GT(c2, 0.0);
    // eq. 7 against a sum that does not share its terms: P_DEM,Mill is the
    // ring's and the covers' torques times omega; the drive power is booked by
    // the engine contact by contact (F . v_wall + M_rolling . Omega). Equal in
    // exact arithmetic; measured 4.4e-12 relative (rounding of ~1e5 contact
    // terms per step), guarded at 1e-9.
    const double mill = s["p_dem_mill_w"].get<double>();
    EXPECT_NEAR(mill, s["drive_power_w"].get<double>(), 1e-9 * mill);
    EXPECT_NEAR(mill, ring + c1 + c2, 1e-12 * mill); // and the file says what it sums
    // the two covers see the same load (paper §3.3.1): within 15 % on 4 revolutions
    EXPECT_NEAR(c1 / c2, 1.0, 0.15);
}

TEST(E2E, QuickRunEnergyBalance) {
    // issue 3 item 6: over the window, drive power = dissipation + the rate of
    // change of the stored (kinetic + potential) energy. The tangential and
    // rolling losses are booked as their forces' work on the relative motion
    // (exact on 36 oblique impacts to 7e-5, tests/dem/test_verification_energy_books.cpp;
    // the earlier books, work minus the change of 1/2 kt s^2, gave +0.09 % here
    // but were 5-33 % high on sliding impacts). What is left is an error of
    // the time step: measured -2.27 % at the Rayleigh fraction 0.2 on this
    // case, and on the 5.5 m ball mill -7.5 % at 0.2, -2.3 % at 0.1
    // (docs/verification.md, "The energy books"). Guarded at 3 %, the run's
    // own warning threshold.
    const auto s = read_json(quick_run_dir() + "/summary.json");
    const double err = s["energy_balance_rel_err"];
    RecordProperty("energy_balance_rel_err", std::to_string(err));
    const double drive = s["drive_power_w"], diss = s["dissipation_w"], change = s["energy_change_w"];
    EXPECT_LT(std::abs(drive - diss - change) / drive, 0.03);
    EXPECT_LT(std::abs(err), 0.03);
}

TEST(E2E, QuickRunBackFaceTorqueOpposesFrontFace) {
    const auto a = read_json(quick_run_dir() + "/analysis/analysis.json");
    const double ff = a["t_ff_nm"], bf = a["t_bf_nm"];
    EXPECT_GT(ff, 0.0) << "front face resists the rotation";
    EXPECT_LT(bf, 0.0) << "back face is pushed in the sense of rotation (eq. 29)";
    EXPECT_LT(a["t_bf_exact_nm"].get<double>(), 0.0);
    EXPECT_GT(a["t_ff_exact_nm"].get<double>(), 0.0);
}

TEST(E2E, QuickRunPowerFromForces) {
    // issue 4: P_Forces from the virtual sensors against P_DEM,Ring from the
    // engine; the paper's largest difference is 2.69 %. Measured for
    // cases/quick.toml (every lifter recorded, window fixed 2 revolutions
    // after the ramp): 0.42 % in 2026-11, 3.30 % with the engine of
    // 2026-12-20 (exact sheet torques 0.66 % and 1.44 %): each engine change
    // takes another chaotic trajectory, and P_Forces' own standard error on
    // this short window is 13 %. The guard is 5 %, 1.5x the largest value
    // measured; issue 18 owns the method's bias. The value is recorded per run.
    const auto a = read_json(quick_run_dir() + "/analysis/analysis.json");
    const double diff = a["diff_forces_dem_pct"];
    RecordProperty("diff_forces_dem_pct", std::to_string(diff));
    RecordProperty("diff_forces_exact_dem_pct", std::to_string(a["diff_forces_exact_dem_pct"].get<double>()));
    EXPECT_LE(diff, 5.0);
    EXPECT_GE(a["n_pulses"].get<int>(), 30); // every lifter is recorded in the reduced case
    // The sheets of all lifters are the ring: their window-mean torques times
    // omega (no pulses, no lever arms) equal the ring power summed from the
    // same signals, to round-off (16 digits agree on the SetupD100 cases).
    const double direct = a["p_direct_exact_w"], ring = a["p_ring_from_signals_w"];
    EXPECT_NEAR(direct, ring, 1e-9 * std::abs(ring));
    // The exact sheet torques through the pulse averages differ from the ring
    // only by what the pulses cover (whole revolutions per lifter against the
    // whole window): measured 0.66 % and 1.44 % on two trajectories; 3 % is
    // twice the larger.
    EXPECT_LE(a["diff_forces_exact_dem_pct"].get<double>(), 3.0);
}

// Issue 18: the gap P_Forces - P_DEM,Ring splits into the method's frames
// against the sheets' real centroids, the centre of pressure against the
// centroid, and the window and pulses; the parts add up to the gap (the
// same sums regrouped: 1e-9 of the ring power). With the mesh's frames (the
// default for a run that records its sheets) the frame part is zero to
// round-off, and the direct sums over lifters tell the same story: the force
// at each sheet's centroid minus the exact torques is the recorded moment.
// Each centre of pressure lies on its sheet: within half the sheet's extent
// of its centroid (17 mm on the 34 mm faces, 7 mm on the top face of
// 14.1 mm; the AL is 5.9 deg = 49 mm of liner wide).
TEST(E2E, QuickRunGapSplitsIntoFramesCentreOfPressureAndWindow) {
    const auto a = read_json(quick_run_dir() + "/analysis/analysis.json");
    ASSERT_EQ(a["frames"], "mesh");
    const auto& g = a["p_forces_gap"];
    const double total = g["total_w"], frame = g["frame_w"], cop = g["centre_of_pressure_w"],
                 window = g["window_pulse_w"], ring = a["p_dem_ring_w"];
    EXPECT_NEAR(frame + cop + window, total, 1e-9 * ring);
    EXPECT_NEAR(total, a["p_forces_w"].get<double>() - ring, 1e-9 * ring);
    EXPECT_LT(std::abs(frame), 1e-9 * ring);
    RecordProperty("centre_of_pressure_pct", std::to_string(g["centre_of_pressure_pct"].get<double>()));
    RecordProperty("paper_frame_pct", std::to_string(g["paper_frame_pct"].get<double>()));
    const double direct = a["p_direct_w"], direct_centroid = a["p_direct_centroid_w"];
    EXPECT_NEAR(direct, direct_centroid, 1e-9 * ring);
    for (const auto& [face, half_mm] : {std::pair{"FF", 17.0}, {"BF", 17.0}, {"TF", 7.1}, {"AL", 24.5}}) {
        const double off = a["centre_of_pressure"][face]["offset_mm"];
        EXPECT_LT(std::abs(off), half_mm) << face;
        EXPECT_GT(a["centre_of_pressure"][face]["mean_normal_force_n"].get<double>(), 0) << face;
    }
}

TEST(E2E, QuickRunFolderHoldsEveryOutput) {
    const std::string d = quick_run_dir();
    for (const char* f :
         {"case.resolved.toml", "signals.csv", "summary.json", "log.txt", "front_view.csv",
          "geometry/ring.stl", "vtk/ring_force_avg.vtp", "vtk/cover1_force_avg.vtp",
          "vtk/cover2_force_avg.vtp", "vtk/particles_final.vtp", "vtk/particles.pvd", "vtk/drum.pvd",
          "analysis/analysis.json", "analysis/average_forces.csv", "analysis/torques.csv"})
        EXPECT_TRUE(fs::exists(fs::path(d) / f)) << f;
    const auto s = read_json(d + "/summary.json");
    for (const char* k :
         {"speed_frac", "omega_rad_s", "fill_frac", "load_mass_kg", "ball_count", "dt_s", "steps", "wall_s",
          "particle_steps_per_s", "p_dem_ring_w", "p_dem_cover1_w", "p_dem_cover2_w", "p_dem_mill_w",
          "energy_balance_rel_err", "window_start_s", "window_end_s", "window_start_rule"})
        EXPECT_TRUE(s.contains(k)) << k;
    const std::string rule = s["window_start_rule"];
    EXPECT_TRUE(rule == "detected" || rule == "set" || rule == "forced") << rule;
    // the window spans whole revolutions
    const double revs = (s["window_end_s"].get<double>() - s["window_start_s"].get<double>()) *
                        s["omega_rad_s"].get<double>() / (2 * M_PI);
    EXPECT_NEAR(revs, s["window_revolutions"].get<double>(), 0.01);
}

TEST(E2E, SimulateRefusesARunFolderWithoutForce) {
    const std::string d = quick_run_dir();
    const auto before = fs::last_write_time(fs::path(d) / "summary.json");
    const auto size = fs::file_size(fs::path(d) / "signals.csv");
    const int rc = e2e::run(e2e::binary() + " simulate " + std::string(MILLSENSE_SOURCE_DIR) +
                                "/cases/quick.toml --out " + d,
                            d + ".refuse.log");
    EXPECT_NE(rc, 0);
    EXPECT_EQ(fs::last_write_time(fs::path(d) / "summary.json"), before);
    EXPECT_EQ(fs::file_size(fs::path(d) / "signals.csv"), size);
}

TEST(E2E, DryRunJsonReportsConditionAndMeasuredGeometry) {
    const std::string log = (fs::temp_directory_path() / "millsense-e2e-dry.json").string();
    const int rc = e2e::run(e2e::binary() + " simulate " + std::string(MILLSENSE_SOURCE_DIR) +
                                "/cases/setupd100.toml --speed 0.75 --fill 0.30 --dry-run --json 2>/dev/null",
                            log);
    ASSERT_EQ(rc, 0);
    const auto j = read_json(log);
    for (const char* k :
         {"speed_frac", "omega_rad_s", "fill_frac", "load_mass_kg", "ball_count", "dt_s", "n_triangles",
          "gamma_deg", "epsilon_deg", "beta_deg", "xi_deg", "internal_volume_m3"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_NEAR(j["omega_rad_s"].get<double>(), 0.75 * 4.5567, 1e-3);
    EXPECT_NEAR(j["gamma_deg"].get<double>(), 1.836, 0.01);
    EXPECT_NEAR(j["epsilon_deg"].get<double>(), 4.762, 0.01);
    EXPECT_NEAR(j["beta_deg"].get<double>(), 5.853, 0.01);
    EXPECT_NEAR(j["xi_deg"].get<double>(), 8.927, 0.01);
    EXPECT_EQ(j["ball_count"].get<int>(), 10143); // 55.49 kg of 11 mm balls at 7850 kg/m^3
}

// A liner designer's round trip: the built drum exported as one STL per group,
// given back as mill.user_stl, is the same mill: same balls (filled clear of
// the user's triangles and on their particle side), same measured lifter
// angles, sensors at the user's back faces (float STL: within 1e-5 deg).
// A second export into the same folder is refused.
TEST(E2E, ExportedGeometryRunsAsAUserLiner) {
    const fs::path dir = fs::temp_directory_path() / "millsense-e2e-geometry";
    fs::remove_all(dir);
    const std::string quick = std::string(MILLSENSE_SOURCE_DIR) + "/cases/quick.toml";
    const std::string log = dir.string() + ".log";
    ASSERT_EQ(e2e::run(e2e::binary() + " simulate " + quick + " --export-geometry " + dir.string(), log), 0);
    EXPECT_TRUE(fs::exists(dir / "lifter29_AL.stl"));
    EXPECT_TRUE(fs::exists(dir / "cover2.stl"));
    EXPECT_NE(e2e::run(e2e::binary() + " simulate " + quick + " --export-geometry " + dir.string(), log), 0);
    std::string list;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename() != "ring.stl")
            list += (list.empty() ? "\\\"" : ",\\\"") + e.path().string() + "\\\"";
    const std::string param = dir.string() + ".param.json", user = dir.string() + ".user.json";
    ASSERT_EQ(e2e::run(e2e::binary() + " simulate " + quick + " --dry-run --json 2>/dev/null", param), 0);
    ASSERT_EQ(e2e::run(e2e::binary() + " simulate " + quick + " --dry-run --json --set \"mill.user_stl=[" +
                           list + "]\" 2>/dev/null",
                       user),
              0);
    const auto a = read_json(param), b = read_json(user);
    EXPECT_EQ(b["ball_count"], a["ball_count"]);
    EXPECT_EQ(b["n_triangles"], a["n_triangles"]);
    EXPECT_NEAR(b["epsilon_deg"].get<double>(), a["epsilon_deg"].get<double>(), 1e-4);
    ASSERT_EQ(b["sensors"].size(), a["sensors"].size());
    for (std::size_t k = 0; k < a["sensors"].size(); ++k) {
        EXPECT_EQ(b["sensors"][k]["lifter"], a["sensors"][k]["lifter"]);
        EXPECT_NEAR(b["sensors"][k]["theta0_deg"].get<double>(), a["sensors"][k]["theta0_deg"].get<double>(),
                    1e-5);
    }
    fs::remove_all(dir);
}
