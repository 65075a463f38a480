// A mill run whose window is sized by its error: it ends on a revolution
// boundary between min_revolutions and max_revolutions, summary.json gives
// the revolutions, each revolution's powers and the batch-means standard
// errors, and they are those of its own revolution powers; the window's mean
// power is the mean of the revolutions' (equal lengths, to a step).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../io/io_test_util.hpp"
#include "common/error.hpp"
#include "io/case_spec.hpp"
#include "io/file_util.hpp"
#include "run/mill_job.hpp"

using namespace ms;
namespace fs = std::filesystem;

namespace {
// The 25-ball quick mill, settled and ramped in 0.01 s each, its window from the first boundary, no
// VTK, run at 1 thread into dir with the given keys added: its summary.json.
nlohmann::json run_quick_mill(const fs::path& dir, std::vector<io::Override> keys) {
    for (io::Override k : std::vector<io::Override>{{"operating.mass_scale", "0.02"},
                                                    {"schedule.settle_s", "0.01"},
                                                    {"schedule.ramp_s", "0.01"},
                                                    {"schedule.steady_start_s", "0.001"},
                                                    {"output.vtk_interval_s", "0"},
                                                    {"output.vtk_window_frames_per_revolution", "0"}})
        keys.push_back(std::move(k));
    const io::CaseSpec spec = io::load_case(std::string(MILLSENSE_SOURCE_DIR) + "/cases/quick.toml", keys);
    run::SimulateOptions o;
    o.out_dir = dir.string();
    o.threads = 1;
    o.quiet = true;
    EXPECT_EQ(run::run_mill_case(spec, o), 0) << dir;
    return nlohmann::json::parse(io::read_file((dir / "summary.json").string()));
}
} // namespace

TEST(SizedWindowRun, EndsWhenTheErrorsMeetTheTargetAndRecordsThem) {
    const fs::path d = io::test::temp_dir("sized_window");
    // 25 balls: the powers scatter by tens of % between revolutions, so a 0.1 % target is never met
    // and the window runs to its maximum; a 90 % target is met at the minimum
    for (const auto& [target, expect_revs, met] : {std::tuple{"0.001", 4, false}, {"0.9", 2, true}}) {
        const auto s = run_quick_mill(d / target, {{"schedule.window_rel_stderr", target},
                                                   {"schedule.min_revolutions", "2"},
                                                   {"schedule.max_revolutions", "4"}});
        EXPECT_EQ(s["window_rule"], "sized");
        EXPECT_EQ(s["window_revolutions"].get<int>(), expect_revs) << target;
        EXPECT_EQ(s["window_target_met"].get<bool>(), met) << target;
        const double omega = s["omega_rad_s"], rev = 2 * 3.141592653589793 / omega, dt = s["dt_s"];
        const double t0 = s["window_start_s"], t1 = s["window_end_s"];
        EXPECT_NEAR(t1 - t0, expect_revs * rev, 1.01 * dt);
        const auto ring = s["revolution_p_dem_ring_w"].get<std::vector<double>>();
        const auto mill = s["revolution_p_dem_mill_w"].get<std::vector<double>>();
        ASSERT_EQ(ring.size(), static_cast<std::size_t>(expect_revs));
        ASSERT_EQ(mill.size(), ring.size());
        double mean = 0, ss = 0;
        for (double p : ring)
            mean += p / static_cast<double>(ring.size());
        for (double p : ring)
            ss += (p - mean) * (p - mean);
        const double se =
            std::sqrt(ss / static_cast<double>(ring.size() - 1) / static_cast<double>(ring.size()));
        EXPECT_NEAR(s["p_dem_ring_stderr_w"].get<double>(), se, 1e-9 * (1 + se));
        // revolutions of equal length to a step: their mean is the window's power to about dt / rev
        EXPECT_NEAR(mean, s["p_dem_ring_w"].get<double>(), 0.01 * std::abs(mean) + 1e-9);
        if (!met) {
            bool warned = false;
            for (const auto& w : s["warnings"])
                warned = warned || w.get<std::string>().find("max_revolutions") != std::string::npos;
            EXPECT_TRUE(warned);
        }
    }
}

// A fixed window of N revolutions holds N revolutions, wherever the steps fall against its
// boundaries: the start and the end boundary each fall up to a step late, by different amounts
// at different speeds (a tolerance of half a step let the window run one revolution over when
// the start fell later in its step than the end did).
TEST(SizedWindowRun, AFixedWindowHoldsItsRevolutionsAtAnySpeed) {
    const fs::path d = io::test::temp_dir("fixed_window");
    for (const char* speed : {"0.712", "0.728", "0.732", "0.742", "0.778", "0.791"}) {
        const auto s =
            run_quick_mill(d / speed, {{"operating.speed_frac", speed}, {"schedule.revolutions", "2"}});
        EXPECT_EQ(s["window_revolutions"].get<int>(), 2) << speed;
        EXPECT_EQ(s["revolution_p_dem_ring_w"].size(), 2u) << speed;
        const double omega = s["omega_rad_s"], rev = 2 * 3.141592653589793 / omega, dt = s["dt_s"];
        EXPECT_NEAR(s["window_end_s"].get<double>() - s["window_start_s"].get<double>(), 2 * rev, 1.01 * dt)
            << speed;
    }
}

TEST(SizedWindowRun, MinAboveMaxIsRefusedWithTheKey) {
    const std::string src = MILLSENSE_SOURCE_DIR;
    try {
        (void)io::load_case(src + "/cases/quick.toml", {{"schedule.window_rel_stderr", "0.01"},
                                                        {"schedule.min_revolutions", "8"},
                                                        {"schedule.max_revolutions", "6"}});
        FAIL() << "accepted min_revolutions > max_revolutions";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("max_revolutions"), std::string::npos) << m;
        EXPECT_NE(m.find("min_revolutions = 8"), std::string::npos) << m;
    }
}
