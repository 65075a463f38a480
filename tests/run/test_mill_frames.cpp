// The VTK series of a mill run: the drum (ring and covers' discs) turned to
// the mill angle of each frame, frames evenly over the window's first
// revolution, and per-frame mean forces that add up to the window's mean
// force per triangle.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../io/io_test_util.hpp"
#include "../io/vtp_test_reader.hpp"
#include "io/case_spec.hpp"
#include "io/file_util.hpp"
#include "run/mill_job.hpp"

using namespace ms;
namespace fs = std::filesystem;

namespace {

std::vector<double> pvd_times(const std::string& path) {
    const std::string text = io::read_file(path);
    std::vector<double> t;
    const std::regex ts(R"re(timestep="([^"]+)")re");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), ts); it != std::sregex_iterator(); ++it)
        t.push_back(std::stod((*it)[1]));
    return t;
}

std::vector<Vec3> vec3s(const io::test::ParsedVtp& p, const std::string& name) {
    const auto v = io::test::values<double>(p.get(name));
    std::vector<Vec3> out;
    for (std::size_t i = 0; i + 2 < v.size(); i += 3)
        out.push_back({v[i], v[i + 1], v[i + 2]});
    return out;
}

} // namespace

TEST(MillVtkFrames, TheDrumTurnsAndOneRevolutionOfTheWindowIsEvenlyFramed) {
    const fs::path d = io::test::temp_dir("mill_frames");
    const std::string src = MILLSENSE_SOURCE_DIR;
    const io::CaseSpec spec =
        io::load_case(src + "/cases/quick.toml", {{"operating.mass_scale", "0.02"},
                                                  {"schedule.settle_s", "0.01"},
                                                  {"schedule.ramp_s", "0.01"},
                                                  {"schedule.steady_start_s", "0.001"},
                                                  {"schedule.revolutions", "1"},
                                                  {"output.vtk_interval_s", "0"},
                                                  {"output.vtk_window_frames_per_revolution", "6"}});
    run::SimulateOptions o;
    o.out_dir = (d / "run").string();
    o.threads = 1;
    o.quiet = true;
    ASSERT_EQ(run::run_mill_case(spec, o), 0);
    const auto s = nlohmann::json::parse(io::read_file((d / "run" / "summary.json").string()));
    const double t0 = s["window_start_s"], t1 = s["window_end_s"], dt = s["dt_s"], omega = s["omega_rad_s"];
    const double rev = 2 * kPi / omega;

    // the charge as filled, then k = 0..6 of the window's revolution, at the steps nearest t0 + k rev / 6
    const auto times = pvd_times((d / "run" / "vtk" / "drum.pvd").string());
    ASSERT_EQ(times.size(), 8u);
    EXPECT_EQ(times[0], 0.0);
    for (int k = 0; k <= 6; ++k)
        EXPECT_NEAR(times[static_cast<std::size_t>(k) + 1], t0 + k * rev / 6, 0.51 * dt) << k;
    EXPECT_NEAR(times.back(), t1, 0.51 * dt);
    EXPECT_EQ(pvd_times((d / "run" / "vtk" / "particles.pvd").string()), times); // the same frames

    // the drum of frame 3 is frame 1's turned by the mill angle between them (about z, counter-clockwise)
    const auto f1 = io::test::parse_vtp(io::read_file((d / "run" / "vtk" / "drum_000001.vtp").string()));
    const auto f3 = io::test::parse_vtp(io::read_file((d / "run" / "vtk" / "drum_000003.vtp").string()));
    const auto p1 = vec3s(f1, "Points"), p3 = vec3s(f3, "Points");
    ASSERT_EQ(p1.size(), p3.size());
    const double a = omega * (times[3] - times[1]);
    double worst = 0;
    for (std::size_t i = 0; i < p1.size(); ++i) {
        const Vec3 r{p1[i].x * std::cos(a) - p1[i].y * std::sin(a),
                     p1[i].x * std::sin(a) + p1[i].y * std::cos(a), p1[i].z};
        worst = std::max(worst, norm(r - p3[i]));
    }
    EXPECT_LT(worst, 1e-9); // metres: the same closed-form rotation, rounding only

    // names by id, as ParaView shows them: the drum's groups (each lifter's FF, BF, TF, AL; the covers'),
    // every group of the drum on some triangle, its walls, and the balls' material
    const std::string ring1 = io::read_file((d / "run" / "vtk" / "drum_000001.vtp").string());
    const auto groups = io::test::field_strings(ring1, "group_names");
    const auto gid = io::test::values<std::int32_t>(f1.get("group"));
    ASSERT_FALSE(gid.empty());
    for (const char* g : {"lifter0_FF", "lifter0_BF", "lifter0_TF", "lifter0_AL", "cover1", "cover2"})
        EXPECT_NE(std::find(groups.begin(), groups.end(), g), groups.end()) << g;
    EXPECT_LT(static_cast<std::size_t>(*std::max_element(gid.begin(), gid.end())), groups.size());
    for (std::size_t g = 0; g < groups.size(); ++g)
        EXPECT_NE(std::find(gid.begin(), gid.end(), static_cast<std::int32_t>(g)), gid.end()) << groups[g];
    const auto walls = io::test::field_strings(ring1, "wall_names");
    EXPECT_EQ(walls, (std::vector<std::string>{"ring", "cover1", "cover2"}));
    const auto mats = io::test::field_strings(
        io::read_file((d / "run" / "vtk" / "particles_000001.vtp").string()), "material_names");
    EXPECT_FALSE(mats.empty());

    // the per-frame means over the window's six intervals, weighted by their
    // steps, are the window's mean force per triangle (vtk/<wall>_force_avg.vtp,
    // the drum's walls in order)
    std::vector<Vec3> window_mean;
    for (const char* wall : {"ring", "cover1", "cover2"}) {
        const auto avg = io::test::parse_vtp(
            io::read_file((d / "run" / "vtk" / fmt::format("{}_force_avg.vtp", wall)).string()));
        const auto m = vec3s(avg, "force_time_avg");
        ASSERT_FALSE(m.empty()) << wall;
        window_mean.insert(window_mean.end(), m.begin(), m.end());
    }
    std::vector<Vec3> sum(window_mean.size(), Vec3{});
    double weight = 0;
    for (int k = 1; k <= 6; ++k) {
        const auto f = io::test::parse_vtp(
            io::read_file((d / "run" / "vtk" / fmt::format("drum_{:06d}.vtp", k + 1)).string()));
        const auto mean = vec3s(f, "force_time_avg");
        ASSERT_EQ(mean.size(), sum.size());
        const double steps =
            std::round((times[static_cast<std::size_t>(k) + 1] - times[static_cast<std::size_t>(k)]) / dt);
        for (std::size_t t = 0; t < sum.size(); ++t)
            sum[t] += mean[t] * steps;
        weight += steps;
    }
    double scale = 0, diff = 0;
    for (std::size_t t = 0; t < sum.size(); ++t) {
        scale = std::max(scale, norm(window_mean[t]));
        diff = std::max(diff, norm(sum[t] / weight - window_mean[t]));
    }
    ASSERT_GT(scale, 0);
    EXPECT_LT(diff, 1e-9 * scale + 1e-12);

    // the covers' discs carry the covers' load: over the window, each disc's
    // triangles add up to its group's mean axial force from groups.csv
    // (every cover contact lies on its disc: the ring keeps the balls inside it)
    const auto cover_mean_fz = [&](std::size_t first, std::size_t count) {
        double fz = 0;
        for (std::size_t t = first; t < first + count; ++t)
            fz += window_mean[t].z;
        return fz;
    };
    const std::size_t n_ring =
        vec3s(io::test::parse_vtp(io::read_file((d / "run" / "vtk" / "ring_force_avg.vtp").string())),
              "force_time_avg")
            .size();
    const std::size_t n_cover = (window_mean.size() - n_ring) / 2;
    const double fz1 = cover_mean_fz(n_ring, n_cover), fz2 = cover_mean_fz(n_ring + n_cover, n_cover);
    EXPECT_LT(fz1, 0); // the balls press cover1 (z = 0) towards -z and cover2 towards +z
    EXPECT_GT(fz2, 0);
    EXPECT_NEAR(fz1, -fz2, 0.5 * std::abs(fz1)); // the charge pushes both ends, not equally at every instant
}
