#include "run/generic_job.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>
#include <omp.h>

#include "dem/health.hpp"
#include "io/engine_stats.hpp"
#include "run/driver.hpp"
#include "run/frames.hpp"
#include "run/groups_csv.hpp"
#include "run/progress.hpp"
#include "run/scene_builder.hpp"

namespace ms::run {
namespace {

constexpr double kSpeedFactor = 10; // as for a mill: 10 x the fastest speed a healthy scene reaches
constexpr double kOverlapFloor = 0.05;
constexpr double kOverlapFactor = 2;

/// Bounds of a healthy generic scene, from what it holds at t = 0: a
/// reference speed (the fastest particle, the fastest wall surface, and the
/// free-fall speed over the scene's size), 10 times it as the speed bound;
/// the Hertz overlap of a head-on impact at it, twice, as the overlap
/// bound; the scene's box, widened by its size and by the distance the
/// reference speed and gravity carry a particle over the run, as its
/// container (a particle beyond it is gone, and would stretch the
/// neighbour grid).
dem::HealthLimits generic_health_limits(const dem::World& w, double end_time_s) {
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    auto grow = [&](const Vec3& x) {
        lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
        hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    };
    double v0 = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
        grow(w.particles.pos[i]);
        v0 = std::max(v0, norm(w.particles.vel[i]));
    }
    for (const auto& wall : w.walls) {
        for (const Vec3& v : wall.mesh.vertices)
            grow(wall.pose_at(0).to_world(v));
        for (const auto& p : wall.planes)
            grow(p.point);
    }
    dem::HealthLimits lim;
    if (lo.x > hi.x) return lim; // nothing in the scene
    const double size = norm(hi - lo);
    double v_wall = 0;
    for (const auto& wall : w.walls) {
        const double omega = std::abs(wall.kinematics.omega_rad_s);
        if (omega == 0) continue;
        double r = 0; // farthest point of the scene from the wall's axis
        for (const Vec3& c : {lo, hi, Vec3{lo.x, lo.y, hi.z}, Vec3{lo.x, hi.y, lo.z}, Vec3{hi.x, lo.y, lo.z},
                              Vec3{hi.x, hi.y, lo.z}, Vec3{hi.x, lo.y, hi.z}, Vec3{lo.x, hi.y, hi.z}}) {
            const Vec3 d = c - wall.kinematics.axis_point;
            r = std::max(r, norm(d - wall.kinematics.axis_dir * dot(d, wall.kinematics.axis_dir)));
        }
        v_wall = std::max(v_wall, omega * r);
    }
    const double g = norm(w.settings().gravity);
    const double v_ref = v0 + v_wall + std::sqrt(2 * g * size);
    if (v_ref <= 0) return lim; // nothing can move
    lim.max_speed_m_s = kSpeedFactor * v_ref;
    const double v_impact = std::max(w.settings().expected_impact_speed_m_s, v_ref);
    lim.max_overlap_ratio = std::max(kOverlapFloor, kOverlapFactor * dem::impact_overlap_ratio(w, v_impact));
    const double margin = size + v_ref * end_time_s + 0.5 * g * end_time_s * end_time_s;
    lim.check_box = true;
    lim.box_lo = lo - Vec3{margin, margin, margin};
    lim.box_hi = hi + Vec3{margin, margin, margin};
    return lim;
}

class GenericScene final : public Scene {
  public:
    GenericScene(const io::CaseSpec& c, dem::World& w)
        : c_(c), w_(w),
          end_step_(static_cast<std::uint64_t>(std::ceil(c.simulation.end_time_s / w.dt() - 1e-9))),
          limits_(generic_health_limits(w, c.simulation.end_time_s)) {}
    dem::World& world() override { return w_; }
    std::string kind() const override { return "generic"; }
    bool done() const override { return w_.step_count() >= end_step_; }
    double end_estimate_s() const override { return c_.simulation.end_time_s; }
    dem::HealthLimits health_limits() const override { return limits_; }
    std::vector<std::string> start_lines(bool resumed) const override {
        return {fmt::format("millsense simulate {}{}", c_.source_path, resumed ? " (resume)" : ""),
                fmt::format("{} particles, {} walls, {} groups, dt = {:.4g} s, {} steps to t = {} s, {}",
                            w_.particles.size(), w_.walls.size(), w_.groups.size(), w_.dt(), end_step_,
                            c_.simulation.end_time_s, io::threads_text(w_))};
    }
    nlohmann::json describe() const override {
        std::size_t n_tri = 0;
        for (const auto& wall : w_.walls)
            n_tri += wall.mesh.n_triangles();
        nlohmann::json j;
        j["case"] = c_.source_path;
        j["particles"] = w_.particles.size();
        j["walls"] = w_.walls.size();
        j["groups"] = w_.groups.size();
        j["n_triangles"] = n_tri;
        j["dt_s"] = w_.dt();
        j["end_time_s"] = c_.simulation.end_time_s;
        j["steps_planned"] = end_step_;
        j["normal_model"] = io::normal_model_name(c_.simulation.engine.normal);
        j["rolling_model"] = io::rolling_model_name(c_.simulation.engine.rolling);
        return j;
    }
    void summarize(nlohmann::json& j, std::uint64_t steps_this_sitting) const override {
        const dem::EnergyReport e = w_.energy();
        j["time_s"] = w_.time();
        j["steps_this_session"] = steps_this_sitting;
        j["rebuilds"] = w_.rebuild_count();
        j["pair_contacts"] = w_.pair_contact_count();
        j["wall_contacts"] = w_.wall_contact_count();
        j["max_overlap_ratio"] = w_.max_overlap_ratio();
        j["kinetic_energy_j"] = e.kinetic_j;
        j["potential_energy_j"] = e.potential_j;
        j["dissipated_j"] = e.dissipated_j;
        j["drive_work_j"] = e.drive_work_j;
    }
    std::string done_line(const nlohmann::json& s) const override {
        return fmt::format("done: {} steps in {}, {:.2f} M particle-steps/s; summary.json written",
                           s["steps_this_session"].get<std::uint64_t>(),
                           format_duration(s["wall_s_this_sitting"].get<double>()),
                           s["particle_steps_per_s"].get<double>() * 1e-6);
    }

  private:
    const io::CaseSpec& c_;
    dem::World& w_;
    std::uint64_t end_step_;
    dem::HealthLimits limits_;
};

int dry_run(const io::CaseSpec& c, const SimulateOptions& opts) {
    dem::World w;
    const int threads = apply_thread_options(opts, c, w);
    build_world(c, w);
    w.setup(settings_from(c));
    GenericScene scene(c, w);
    nlohmann::json j = scene.describe();
    j["warnings"] = c.warnings;
    for (const auto& s : w.warnings())
        j["warnings"].push_back(s);
    j["threads"] = threads > 0 ? threads : omp_get_max_threads();
    if (opts.json)
        fmt::print("{}\n", j.dump());
    else
        fmt::print("{}", io::resolved_toml(c)), fmt::print("\n# dry run: {}\n", j.dump());
    return 0;
}

} // namespace

int run_generic_case(const io::CaseSpec& c, const SimulateOptions& opts) {
    if (opts.dry_run) return dry_run(c, opts);
    const std::string dir = claim_run_folder(opts);
    dem::World w;
    apply_thread_options(opts, c, w);
    build_world(c, w);
    w.setup(settings_from(c));
    GenericScene scene(c, w);
    const io::OutputSpec& o = c.output;
    std::vector<std::unique_ptr<Observer>> obs;
    if (!w.groups.empty() && o.groups_csv_interval_s > 0)
        obs.push_back(std::make_unique<GroupsCsv>(o.groups_csv_interval_s, w.dt(), w.groups.size()));
    if (o.vtk_interval_s > 0)
        obs.push_back(std::make_unique<VtkFrames>(VtkFrames::Options{.interval_s = o.vtk_interval_s,
                                                                     .particles = o.vtk_particles,
                                                                     .meshes = o.vtk_meshes},
                                                  w.dt()));
    if (o.particles_csv_interval_s > 0)
        obs.push_back(std::make_unique<ParticleCsvFrames>(o.particles_csv_interval_s, w.dt()));
    RunDriver driver(c, opts, dir, scene, std::move(obs));
    return driver.run();
}

} // namespace ms::run
