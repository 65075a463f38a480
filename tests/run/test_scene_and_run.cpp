// Scene builder (blocks without overlaps, initial-state checks), the run
// folder's no-overwrite rule, and a short generic run with checkpoint/resume.
#include "../io/io_test_util.hpp"
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "dem/world.hpp"
#include "io/case_spec.hpp"
#include "io/csv_writer.hpp"
#include "io/file_util.hpp"
#include "io/run_folder.hpp"
#include "run/checkpoint.hpp"
#include "run/driver.hpp"
#include "run/generic_job.hpp"
#include "run/scene_builder.hpp"

using namespace ms;
using namespace ms::io;
using namespace ms::run;
namespace fs = std::filesystem;

namespace {

using ms::io::test::temp_dir;

void expect_no_overlap(const std::vector<Sphere>& s) {
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j)
            ASSERT_GE(norm(s[i].x - s[j].x), (s[i].r + s[j].r) * (1 - 1e-12)) << i << " " << j;
}

const std::string kBox = R"(
[simulation]
end_time_s = 0.02
[[materials]]
name = "steel"
density_kg_m3 = 7800
youngs_modulus_pa = 1e7
[[interactions]]
materials = ["steel", "steel"]
restitution = 0.5
mu_static = 0.3
[[walls]]
name = "floor"
type = "plane"
material = "steel"
point_m = [0, 0, 0]
normal = [0, 1, 0]
[[walls]]
name = "side"
type = "plane"
material = "steel"
point_m = [-0.05, 0, 0]
normal = [1, 0, 0]
)";

std::string with_block(int count) {
    return kBox +
           "[[blocks]]\nmaterial = \"steel\"\nradius_min_m = 0.003\nradius_max_m = 0.005\nmin_corner_m = "
           "[-0.05, 0.0, -0.05]\nmax_corner_m = [0.05, 0.05, 0.05]\narrangement = \"random\"\ncount = " +
           std::to_string(count) + "\nseed = 4\n";
}

std::string replace_end_time(std::string s, const std::string& t) {
    const std::string from = "end_time_s = 0.02";
    return s.replace(s.find(from), from.size(), "end_time_s = " + t);
}

} // namespace

TEST(SceneBuilder, LatticeBlockSitesAndCount) {
    BlockSpec b;
    b.radius_min_m = b.radius_max_m = 0.1;
    b.min_corner_m = {0, 0, 0};
    b.max_corner_m = {1, 1, 1};
    b.spacing_m = 0.2; // centres 0.1 .. 0.9: 5 per axis
    const auto all = fill_block(b, 0, {});
    EXPECT_EQ(all.size(), 125u);
    expect_no_overlap(all);
    b.count = 30;
    EXPECT_EQ(fill_block(b, 0, {}).size(), 30u);
    b.count = 200;
    EXPECT_THROW(fill_block(b, 0, {}), Error);
    // sites taken by an existing sphere are skipped
    b.count = 0;
    EXPECT_EQ(fill_block(b, 0, {{{0.1, 0.1, 0.1}, 0.1}}).size(), 124u);
}

TEST(SceneBuilder, RandomPolydisperseBlockIsDeterministicAndInside) {
    BlockSpec b;
    b.arrangement = Arrangement::Random;
    b.radius_min_m = 0.01, b.radius_max_m = 0.02;
    b.min_corner_m = {0, 0, 0}, b.max_corner_m = {0.3, 0.2, 0.2};
    b.count = 200;
    b.seed = 11;
    const auto a = fill_block(b, 0, {}), again = fill_block(b, 0, {});
    ASSERT_EQ(a.size(), 200u);
    expect_no_overlap(a);
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].x.x, again[i].x.x);
        EXPECT_GE(a[i].r, 0.01);
        EXPECT_LE(a[i].r, 0.02);
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(a[i].x[k] - a[i].r, b.min_corner_m[k] - 1e-15);
            EXPECT_LE(a[i].x[k] + a[i].r, b.max_corner_m[k] + 1e-15);
        }
    }
    b.count = 5000; // far beyond random jamming: a clear error, not a hang
    try {
        fill_block(b, 2, {});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("blocks[2]: placed only"), std::string::npos) << e.what();
    }
}

TEST(SceneBuilder, OverlapsAndParticlesOutsideArereported) {
    const std::string two =
        kBox + "[[particles]]\nposition_m = [0, 0.1, 0]\nradius_m = 0.01\nmaterial = "
               "\"steel\"\n[[particles]]\nposition_m = [0.015, 0.1, 0]\nradius_m = 0.01\nmaterial "
               "= \"steel\"\n[[particles]]\nposition_m = [0, -0.02, 0]\nradius_m = 0.01\nmaterial "
               "= \"steel\"\n";
    dem::World w;
    try {
        build_world(parse_case(two, "case.toml"), w);
        FAIL();
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("particles 0 and 1 overlap"), std::string::npos) << msg;
        EXPECT_NE(msg.find("particle 2 at (0, -0.02, 0) m is outside plane wall 'floor'"), std::string::npos)
            << msg;
    }
    // touching within the tolerance (1e-3 of the radius) is accepted
    const std::string touching = kBox +
                                 "[[particles]]\nposition_m = [0, 0.00999, 0]\nradius_m = 0.01\nmaterial = "
                                 "\"steel\"\n";
    dem::World ok;
    EXPECT_NO_THROW(build_world(parse_case(touching, "case.toml"), ok));
    EXPECT_EQ(ok.groups.size(), 2u);
    EXPECT_EQ(ok.groups[1].name, "side");
}

TEST(RunFolder, ExistingRunIsNeverOverwritten) {
    const fs::path d = temp_dir("folder");
    prepare_run_folder((d / "new").string(), false); // created
    EXPECT_TRUE(fs::is_directory(d / "new"));
    { std::ofstream(d / "new" / "notes.txt") << "mine"; }
    prepare_run_folder((d / "new").string(), false); // no run in it yet: fine
    { std::ofstream(d / "new" / "summary.json") << "{}"; }
    { std::ofstream(d / "new" / "log.txt") << "old log"; }
    try {
        prepare_run_folder((d / "new").string(), false);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("already holds a run (summary.json)"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(read_file((d / "new" / "log.txt").string()), "old log"); // nothing changed
    prepare_run_folder((d / "new").string(), true);
    EXPECT_FALSE(fs::exists(d / "new" / "summary.json"));
    EXPECT_FALSE(fs::exists(d / "new" / "log.txt"));
    EXPECT_TRUE(fs::exists(d / "new" / "notes.txt")); // not ours: kept
}

TEST(GenericRun, WritesOutputsAndRefusesASecondRun) {
    const fs::path d = temp_dir("run");
    const CaseSpec c =
        parse_case(with_block(60) + "[output]\nvtk_interval_s = 0.01\nparticles_csv_interval_s = "
                                    "0.01\ngroups_csv_interval_s = 0.001\n",
                   (d / "case.toml").string());
    SimulateOptions o;
    o.out_dir = (d / "out").string();
    o.threads = 1;
    EXPECT_EQ(run_generic_case(c, o), 0);
    for (const char* f : {"case.resolved.toml", "log.txt", "summary.json", "groups.csv", "vtk/particles.pvd",
                          "vtk/particles_000002.vtp", "particles/particles_000000.csv"})
        EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
    const auto j = nlohmann::json::parse(read_file((d / "out" / "summary.json").string()));
    EXPECT_EQ(j["particles"].get<int>(), 60);
    EXPECT_GT(j["steps"].get<int>(), 0);
    EXPECT_GT(j["particle_steps_per_s"].get<double>(), 0);
    const CsvTable g = read_csv((d / "out" / "groups.csv").string());
    EXPECT_EQ(g.columns.at(1), "floor_fx_N");
    EXPECT_NE(g.comments.at(0).find("force exerted by the particles on the wall, N"), std::string::npos);
    EXPECT_NEAR(g.data[0].back(), 0.02, 1e-4); // the last step ends within one dt (~9e-5 s) past end_time
    // the resolved case reproduces the spec
    const CaseSpec back = load_case((d / "out" / "case.resolved.toml").string());
    EXPECT_EQ(case_fingerprint(back), case_fingerprint(c));

    const auto before = read_file((d / "out" / "summary.json").string());
    EXPECT_THROW(run_generic_case(c, o), Error);
    EXPECT_EQ(read_file((d / "out" / "summary.json").string()), before);
    o.force = true;
    EXPECT_EQ(run_generic_case(c, o), 0);
}

extern "C" void ignore_signal(int) {}

TEST(GenericRun, InterruptedRunResumesToTheSameSignals) {
    // Balls settling on a floor; a SIGINT mid-run writes a checkpoint and
    // returns 130; --resume completes it. Same thread count, so the group
    // series and the last particle states must be byte-identical to an
    // uninterrupted run's.
    const fs::path d = temp_dir("resume");
    const std::string text = replace_end_time(with_block(60), "0.15") +
                             "[output]\ngroups_csv_interval_s = 0.0005\nparticles_csv_interval_s = 0.05\n";
    const CaseSpec c = parse_case(text, (d / "case.toml").string());
    SimulateOptions o;
    o.threads = 1;
    o.out_dir = (d / "whole").string();
    ASSERT_EQ(run_generic_case(c, o), 0);

    auto old = std::signal(SIGINT, ignore_signal); // a late signal must not end the test
    o.out_dir = (d / "cut").string();
    const std::string groups = (d / "cut" / "groups.csv").string();
    std::thread interrupter([&] {
        for (int k = 0; k < 20000; ++k) {
            if (fs::exists(groups) && fs::file_size(groups) > 20000) break;
            ::usleep(200);
        }
        std::raise(SIGINT);
    });
    const int rc = run_generic_case(c, o);
    interrupter.join();
    std::signal(SIGINT, old);
    ASSERT_EQ(rc, 130) << "the run finished before the interrupt arrived";
    EXPECT_TRUE(fs::exists(d / "cut" / "checkpoint.bin"));
    EXPECT_FALSE(fs::exists(d / "cut" / "summary.json"));

    SimulateOptions r;
    r.threads = 1;
    r.resume_dir = (d / "cut").string();
    const CaseSpec again = load_case((d / "cut" / "case.resolved.toml").string());
    ASSERT_EQ(run_generic_case(again, r), 0);
    EXPECT_EQ(read_file(groups), read_file((d / "whole" / "groups.csv").string()));
    EXPECT_EQ(read_file((d / "cut" / "particles" / "particles_000003.csv").string()),
              read_file((d / "whole" / "particles" / "particles_000003.csv").string()));
    // a completed run is not resumed again (it would add a second last row)
    try {
        run_generic_case(again, r);
        ADD_FAILURE() << "a completed run was resumed";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("the run is complete"), std::string::npos) << e.what();
    }
    EXPECT_EQ(read_file(groups), read_file((d / "whole" / "groups.csv").string()));
}

// A generic scene has the health checks of a mill run: a time step 0.86 of
// the Rayleigh time makes the contacts gain energy until a ball flies off at
// 27 m/s (step ~187); the run stops there with exit code 2, a diagnostic in
// summary.json, the last good checkpoint, and groups.csv cut at the last
// passed full check (rows are held back until then).
TEST(GenericRun, UnstableRunStopsWithADiagnosticAndKeepsOnlySoundRows) {
    const fs::path d = temp_dir("unstable");
    const std::string text = replace_end_time(with_block(60), "1.0") +
                             "[output]\ngroups_csv_interval_s = 0.001\ncheckpoint_interval_s = 0.02\n";
    CaseSpec c = parse_case(text, (d / "case.toml").string());
    c.simulation.engine.dt_s = 4e-4;
    SimulateOptions o;
    o.threads = 1;
    o.quiet = true;
    o.out_dir = (d / "out").string();
    ASSERT_EQ(run_generic_case(c, o), kExitUnstable);
    const auto j = nlohmann::json::parse(read_file((d / "out" / "summary.json").string()));
    EXPECT_EQ(j["status"], "failed");
    EXPECT_EQ(j["diagnostic"]["problem"], "too_fast");
    const std::string msg = j["diagnostic"]["message"];
    EXPECT_NE(msg.find("time step too large for the stiffness"), std::string::npos) << msg;
    const auto last_good = j["last_healthy_step"].get<std::uint64_t>();
    EXPECT_GT(last_good, 0u);
    EXPECT_GT(j["diagnostic"]["step"].get<std::uint64_t>(), last_good);
    ASSERT_FALSE(j["last_checkpoint_s"].is_null());
    EXPECT_LE(j["last_checkpoint_s"].get<double>(), static_cast<double>(last_good) * 4e-4 + 1e-12);
    EXPECT_TRUE(fs::exists(d / "out" / "checkpoint.bin"));
    const CsvTable g = read_csv((d / "out" / "groups.csv").string());
    ASSERT_GT(g.rows(), 0u);
    // every row ends at or before the last passed check, and the rows reach it
    EXPECT_LE(g.data[0].back(), static_cast<double>(last_good) * 4e-4 + 1e-12);
    EXPECT_GT(g.data[0].back(), static_cast<double>(last_good) * 4e-4 - 1e-3 - 1e-12);
    EXPECT_NE(read_file((d / "out" / "log.txt").string()).find("group rows"), std::string::npos);
}

// Checkpoints are on by default, by wall-clock time: a killed run loses at
// most five minutes, and the resolved case says so.
TEST(GenericRun, WallClockCheckpointsAreOnByDefault) {
    const CaseSpec c = parse_case(with_block(4), "case.toml");
    EXPECT_EQ(c.output.checkpoint_interval_wall_s, 300.0);
    EXPECT_NE(resolved_toml(c).find("checkpoint_interval_wall_s = 300"), std::string::npos);
    const CaseSpec off =
        parse_case(with_block(4) + "[output]\ncheckpoint_interval_wall_s = 0\n", "case.toml");
    EXPECT_EQ(off.output.checkpoint_interval_wall_s, 0.0);
}
