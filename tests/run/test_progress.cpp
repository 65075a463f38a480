// run::Progress: the one progress reporter of generic and mill runs.
#include <cmath>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "../io/io_test_util.hpp"
#include "io/file_util.hpp"
#include "run/progress.hpp"

namespace fs = std::filesystem;
using namespace ms::io;
using namespace ms::run;
using ms::io::test::temp_dir;

TEST(Progress, DurationsReadAsAUserExpects) {
    EXPECT_EQ(format_duration(8.24), "8.2s");
    EXPECT_EQ(format_duration(72), "1m12s");
    EXPECT_EQ(format_duration(2 * 3600 + 3 * 60 + 10), "2h03m");
    EXPECT_EQ(format_duration(NAN), "?");
    EXPECT_EQ(format_duration(-1), "?");
}

TEST(Progress, EtaCountsThisSittingOnlyAndTheFractionTheWholeRun) {
    // A run resumed at t = 6 s of 10 s: after 0.05 s of wall time it is at 8 s,
    // half of what this sitting has to do, so the ETA is the elapsed time again;
    // the fraction of the whole run is 80 %.
    Progress p(6.0, 10.0, nullptr, {.force_plain = true, .json_path = ""});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto j = p.status(8.0, 1000);
    EXPECT_DOUBLE_EQ(j["fraction"].get<double>(), 0.8);
    const double el = j["elapsed_this_sitting_s"].get<double>();
    EXPECT_NEAR(j["eta_s"].get<double>(), el, 1e-12 + 1e-9 * el);
    EXPECT_NEAR(j["particle_steps_per_s"].get<double>(), 1000 / el, 1e-6 * 1000 / el);
    EXPECT_NE(p.line(8.0, 1000).find(" 80 %"), std::string::npos) << p.line(8.0, 1000);
    // a moving end estimate (a mill run's steady state) moves both
    p.set_end(16.0);
    EXPECT_DOUBLE_EQ(p.status(8.0, 1000)["fraction"].get<double>(), 0.5);
    // nothing done yet: no ETA rather than infinity
    EXPECT_TRUE(p.status(6.0, 0)["eta_s"].is_null());
}

TEST(Progress, WritesProgressJsonForScriptsAndTheSweep) {
    const fs::path d = temp_dir("progress");
    const std::string path = progress_path(d.string());
    {
        Progress p(0.0, 2.0, nullptr, {.quiet = true, .json_path = path});
        // the first progress.json comes about a second after the start
        for (int k = 0; k < 64 * 400 && !fs::exists(path); ++k) {
            p.update(0.5, 10);
            if (k % 64 == 63) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    }
    ASSERT_TRUE(fs::exists(path));
    EXPECT_DOUBLE_EQ(progress_fraction(d.string()), 0.25);
    EXPECT_EQ(progress_fraction((d / "absent").string()), -1);
    ms::io::write_file_atomic(path, "{ not json");
    EXPECT_EQ(progress_fraction(d.string()), -1);
}
