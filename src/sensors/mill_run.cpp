// The mill job, phase by phase: settle under gravity, ramp the drive, wait for
// a steady state on whole revolutions, then record the analysis window.
#include "sensors/mill_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "common/error.hpp"
#include "dem/contact_models.hpp"
#include "mill/mill_measure.hpp"
#include "sensors/front_view.hpp"
#include "sensors/mill_output.hpp"
#include "sensors/mill_scene.hpp"
#include "sensors/steady_state.hpp"

namespace fs = std::filesystem;

namespace ms::sensors {

namespace {

nlohmann::json condition_json(const io::CaseSpec& spec, const MillScene& sc, double dt) {
    const auto& m = *spec.mill;
    nlohmann::json j;
    j["speed_frac"] = m.operating.speed_frac;
    j["omega_rad_s"] = sc.op.omega_rad_s;
    j["critical_speed_rad_s"] = sc.op.critical_speed_rad_s;
    j["fill_frac"] = m.operating.fill_frac;
    j["load_mass_kg"] = sc.op.loaded_mass_kg;
    j["table_load_mass_kg"] = sc.op.load_mass_kg;
    j["ball_count"] = sc.op.ball_count;
    j["ball_diameter_m"] = 2 * sc.op.ball_radius_m;
    j["dt_s"] = dt;
    j["n_triangles"] = sc.mesh.n_triangles();
    j["normal_model"] = io::normal_model_name(spec.simulation.normal_model);
    j["rolling_model"] = io::rolling_model_name(spec.simulation.rolling_model);
    j["geometry"] = {{"diameter_m", m.geometry.diameter_m},
                     {"length_m", m.geometry.length_m},
                     {"n_lifters", m.geometry.n_lifters},
                     {"lifter_height_m", m.geometry.lifter.height_m},
                     {"lifter_base_width_m", m.geometry.lifter.base_width_m},
                     {"front_face_angle_deg", m.geometry.lifter.front_face_angle_deg},
                     {"first_lifter_back_face_deg", m.geometry.first_lifter_back_face_deg}};
    nlohmann::json sensors = nlohmann::json::array();
    for (const auto& s : sc.layout.sensors)
        sensors.push_back({{"name", s.name}, {"lifter", s.lifter}, {"theta0_deg", s.theta0_deg}});
    j["sensors"] = sensors;
    return j;
}

// dt the engine will choose, computed without building the load (dry run)
double planned_dt(const io::CaseSpec& spec, const MillScene& sc) {
    if (spec.simulation.dt_s > 0) return spec.simulation.dt_s;
    for (const auto& mat : spec.materials)
        if (mat.name == spec.mill->ball_material)
            return spec.simulation.rayleigh_fraction *
                   dem::rayleigh_time(sc.op.ball_radius_m, mat.density_kg_m3, mat.youngs_modulus_pa,
                                      mat.poisson_ratio);
    throw Error(
        fmt::format("{}: ball material '{}' is not defined", spec.source_path, spec.mill->ball_material));
}

int dry_run(const io::CaseSpec& spec, const SimulateOptions& opt) {
    const MillScene sc = describe_mill_scene(spec);
    nlohmann::json j = condition_json(spec, sc, planned_dt(spec, sc));
    if (sc.mesh.n_lifters > 0) {
        const auto a = mill::measure_face_angles(sc.mesh, 0);
        j["gamma_deg"] = a.gamma_deg;
        j["epsilon_deg"] = a.epsilon_deg;
        j["beta_deg"] = a.beta_deg;
        j["xi_deg"] = a.xi_deg;
    }
    j["internal_volume_m3"] = mill::ring_enclosed_volume_m3(sc.mesh.ring);
    if (opt.json) {
        fmt::print("{}\n", j.dump());
    } else {
        fmt::print("{}\n", j.dump(2));
    }
    return 0;
}

} // namespace

int run_mill_case(const io::CaseSpec& spec, const SimulateOptions& opt) {
    if (opt.dry_run) return dry_run(spec, opt);
    if (opt.threads > 0) omp_set_num_threads(opt.threads);

    if (!opt.resume_dir.empty())
        throw Error("--resume: checkpoint/resume of mill runs is not available in this build (issue 6)");
    MillRunFolder out(opt.out_dir, opt.force);
    dem::World w;
    MillScene sc = build_mill_scene(spec, w);
    w.setup(sc.settings);
    const auto& m = *spec.mill;
    out.log(fmt::format("millsense mill run: {} balls of {:.1f} mm, {} triangles, speed {:.0f} % of critical "
                        "({:.4f} rad/s), fill {:.1f} %, dt = {:.3g} s, {} threads",
                        sc.op.ball_count, 2e3 * sc.op.ball_radius_m, sc.mesh.n_triangles(),
                        100 * m.operating.speed_frac, sc.op.omega_rad_s, 100 * m.operating.fill_frac, w.dt(),
                        omp_get_max_threads()));
    for (const auto& wmsg : spec.warnings)
        out.log("warning: " + wmsg);
    for (const auto& wmsg : w.warnings())
        out.log("warning: " + wmsg);

    SignalRecorder rec(sc.layout, 1.0 / m.sensors.sample_rate_hz, sc.motion);
    SteadyStateDetector detector;
    FrontViewGrid front(0.5 * m.geometry.diameter_m, 2 * sc.op.ball_radius_m, m.geometry.length_m);
    out.write_case(io::resolved_toml(spec));
    out.write_geometry(sc.mesh);
    out.open_signals(rec.columns());

    const double T = sc.revolution_s;
    const int revs = std::max(m.schedule.revolutions, 1);
    double next_boundary = sc.ramp_end_s + T;
    double rev_torque = 0, rev_time = 0;
    bool in_window = false, done = false;
    double window_start = 0, window_end = 0;
    WindowSums win;
    const auto wall0 = std::chrono::steady_clock::now();
    const std::uint64_t step0 = w.step_count();
    Progress progress(opt.quiet);

    auto ring_torque = [&]() {
        double t = 0;
        for (dem::GroupId g : sc.layout.ring_groups)
            t += w.group_loads()[g].torque_axis;
        return t;
    };

    while (!done) {
        w.step();
        if (rec.accumulate(w)) out.append_signal(rec.take());
        const double t = w.time(), dt = w.dt();
        if (t > sc.ramp_end_s) {
            rev_torque += ring_torque() * dt;
            rev_time += dt;
        }
        if (in_window) {
            win.add_step(w, sc.layout, dt);
            if (w.step_count() % 20 == 0) front.add(w.particles);
        }
        if (t >= next_boundary) {
            const double mean = rev_time > 0 ? rev_torque / rev_time : 0;
            rev_torque = rev_time = 0;
            if (in_window && t >= window_end - 0.5 * dt) {
                window_end = t;
                done = true;
            } else if (!in_window) {
                const bool start = m.schedule.steady_start_s > 0
                                       ? t >= sc.ramp_end_s + m.schedule.steady_start_s
                                       : detector.add_revolution(mean);
                if (start) {
                    in_window = true;
                    window_start = t;
                    window_end = t + revs * T;
                    win.begin(w);
                    w.reset_triangle_force_sums();
                    out.log(fmt::format(
                        "steady state at t = {:.3f} s{}: window of {} revolutions to {:.3f} s", t,
                        detector.forced() ? " (not detected: started after the transient limit)" : "", revs,
                        window_end));
                }
            }
            next_boundary += T;
        }
        const double t_end_est =
            in_window ? window_end
                      : sc.ramp_end_s + (static_cast<double>(detector.means().size()) + 2 + revs) * T;
        progress.update(t, t_end_est, w.step_count() - step0, w.particles.size(), out);
    }
    progress.finish();
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    out.close_signals();

    nlohmann::json s = condition_json(spec, sc, w.dt());
    const double omega = sc.op.omega_rad_s;
    const WindowResult r = win.result(w, omega);
    s["steps"] = w.step_count();
    s["wall_s"] = wall_s;
    s["threads"] = omp_get_max_threads();
    s["particle_steps_per_s"] =
        static_cast<double>(w.step_count() - step0) * static_cast<double>(w.particles.size()) / wall_s;
    s["p_dem_ring_w"] = r.p_ring_w;
    s["p_dem_cover1_w"] = r.p_cover1_w;
    s["p_dem_cover2_w"] = r.p_cover2_w;
    s["p_dem_covers_w"] = r.p_cover1_w + r.p_cover2_w;
    s["p_dem_mill_w"] = r.p_ring_w + r.p_cover1_w + r.p_cover2_w;
    s["t_dem_ring_nm"] = r.p_ring_w / omega;
    s["drive_power_w"] = r.drive_power_w;
    s["dissipation_w"] = r.dissipation_w;
    s["energy_change_w"] = r.energy_change_w;
    s["energy_balance_rel_err"] =
        r.drive_power_w != 0 ? (r.drive_power_w - r.dissipation_w) / r.drive_power_w : 0.0;
    s["window_start_s"] = window_start;
    s["window_end_s"] = window_end;
    s["window_revolutions"] = revs;
    s["steady_state_detected"] = m.schedule.steady_start_s > 0 ? false : !detector.forced();
    s["revolution_mean_ring_tz_nm"] = detector.means();
    s["mean_overlap_ratio"] = r.mean_overlap_ratio;
    s["max_overlap_ratio"] = r.max_overlap_ratio;
    s["wall_slot_overflows"] = w.slot_overflows();
    s["sign_convention"] =
        "torques *_tz_nm: z-torque of the force exerted by the particles on the wall; powers: "
        "power the drive delivers, -tz * omega";
    nlohmann::json warns = nlohmann::json::array();
    for (const auto& x : w.warnings())
        warns.push_back(x);
    s["warnings"] = warns;
    out.write_front_view(front.to_csv());
    out.write_mesh_average(w, sc.mesh);
    out.write_particles_vtk(w);
    out.write_summary(s.dump(2));
    out.log(fmt::format(
        "done: P_DEM,Ring = {:.2f} W, P_DEM,Mill = {:.2f} W, energy balance {:+.2f} %, {:.1f} s wall, "
        "{:.3g} particle-steps/s",
        r.p_ring_w, s["p_dem_mill_w"].get<double>(), 100 * s["energy_balance_rel_err"].get<double>(), wall_s,
        s["particle_steps_per_s"].get<double>()));
    return 0;
}

} // namespace ms::sensors
