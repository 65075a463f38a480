// The mill job, phase by phase: settle under gravity, ramp the drive, wait for
// a steady state on whole revolutions, then record the analysis window.
#include "sensors/mill_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "common/build_info.hpp"
#include "common/error.hpp"
#include "common/stop_signals.hpp"
#include "dem/contact_models.hpp"
#include "dem/health.hpp"
#include "io/engine_stats.hpp"
#include "io/file_util.hpp"
#include "io/generic_run.hpp"
#include "io/progress.hpp"
#include "mill/mill_measure.hpp"
#include "sensors/front_view.hpp"
#include "sensors/mill_checkpoint.hpp"
#include "sensors/mill_loop.hpp"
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
        return 0;
    }
    // as for a generic scene: the resolved case, then what it builds
    fmt::print("{}", io::resolved_toml(spec));
    fmt::print(
        "\n# dry run: {} balls of {:.1f} mm ({:.2f} kg), speed {:.0f} % of critical ({:.4f} rad/s), fill "
        "{:.1f} %, dt = {:.3g} s, drum internal volume {:.6f} m3; --json gives every value\n",
        j.value("ball_count", 0), 1e3 * j.value("ball_diameter_m", 0.0), j.value("load_mass_kg", 0.0),
        100 * j.value("speed_frac", 0.0), j.value("omega_rad_s", 0.0), 100 * j.value("fill_frac", 0.0),
        j.value("dt_s", 0.0), j.value("internal_volume_m3", 0.0));
    return 0;
}

constexpr double kEnergyBalanceWarn = 0.05; // |energy_balance_rel_err| above this is a warning
constexpr int kHealthEvery = 100;           // steps between full health checks (particles and contacts)
constexpr double kSpeedFactor = 10;         // speed bound: 10 x (drum tip speed + free-fall speed over D)
constexpr double kOverlapFloor = 0.05;
constexpr double kOverlapFactor = 2; // overlap bound: 2 x the Hertz overlap of a head-on impact at the
                                     // fastest healthy speed (soft reduced moduli reach ~0.15 normally)

dem::HealthLimits mill_health_limits(const dem::World& w, const MillScene& sc, const io::MillCaseSpec& m) {
    const double d = m.geometry.diameter_m;
    const double tip = sc.op.omega_rad_s * 0.5 * d;
    const double fall = std::sqrt(2 * norm(w.settings().gravity) * d);
    dem::HealthLimits lim;
    lim.max_speed_m_s = kSpeedFactor * (tip + fall);
    const double v_impact = std::max(w.settings().expected_impact_speed_m_s, tip + fall);
    lim.max_overlap_ratio = std::max(kOverlapFloor, kOverlapFactor * dem::impact_overlap_ratio(w, v_impact));
    lim.check_container = true;
    lim.axis_point = sc.motion.axis_point;
    lim.axis_dir = sc.motion.axis_dir;
    lim.container_radius_m = 0.5 * d;
    lim.axial_min_m = 0;
    lim.axial_max_m = m.geometry.length_m;
    return lim;
}

bool finite_sample(const SensorSample& s) {
    bool ok = std::isfinite(s.ring_tz_nm) && std::isfinite(s.cover1_tz_nm) && std::isfinite(s.cover2_tz_nm);
    for (double v : s.sheet)
        ok = ok && std::isfinite(v);
    return ok;
}

dem::HealthReport non_finite_signal_report(const dem::World& w) {
    dem::HealthReport r;
    r.problem = dem::HealthProblem::NonFinite;
    r.step = w.step_count();
    r.time_s = w.time();
    r.what = "a virtual-sensor sample is not finite although every particle state is";
    r.likely_cause = dem::time_step_context(w);
    return r;
}

/// --resume on a finished run would append a second window: refuse.
void refuse_completed_run(const std::string& dir) {
    const fs::path p = fs::path(dir) / "summary.json";
    if (!fs::exists(p)) return;
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(io::read_file(p.string()));
    } catch (const nlohmann::json::exception&) {
        return; // unreadable: the checkpoint decides
    }
    if (j.value("status", std::string("completed")) == "completed")
        throw Error(fmt::format(
            "--resume {}: the run is complete (summary.json); there is nothing to continue", dir));
}

// summary.json of a completed run: the condition, the window's powers and
// energy balance, how the window was chosen, and the run's cost.
// What only the finished analysis window can tell: an energy balance that
// does not close, or none at all. In summary.json and, at the end of the
// run, in the log.
std::vector<std::string> window_warnings(const WindowResult& r) {
    std::vector<std::string> out;
    const bool balanced = std::isfinite(r.drive_power_w) && r.drive_power_w > 0;
    if (!balanced) {
        out.push_back(fmt::format("the drive delivered {} W over the analysis window: there is no energy "
                                  "balance (energy_balance_rel_err is null)",
                                  r.drive_power_w));
        return out;
    }
    // The study's 81 conditions balance within 1.2 % and the reduced case
    // within 0.6 %: 5 % means the run is not what it claims to be (a time
    // step too large for the contacts, a charge not in steady state, a
    // centrifuging mill), and its powers should not be used as they are.
    const double err = (r.drive_power_w - r.dissipation_w) / r.drive_power_w;
    if (std::abs(err) <= kEnergyBalanceWarn) return out;
    // which of the two: the stored energy still changing (not steady), or
    // a bookkeeping that does not close (a time step too large)
    const double closure = (r.drive_power_w - r.dissipation_w - r.energy_change_w) / r.drive_power_w;
    const std::string why =
        std::abs(closure) <= kEnergyBalanceWarn
            ? fmt::format("the stored energy still changes by {:+.2f} W: the charge is not steady over the "
                          "window (a longer settle, ramp or steady_start_s)",
                          r.energy_change_w)
            : fmt::format("drive - dissipation - change of stored energy leaves {:+.1f} %: the time step "
                          "is too large for the contacts (a smaller simulation.rayleigh_fraction)",
                          100 * closure);
    out.push_back(
        fmt::format("energy balance {:+.1f} % over the analysis window (drive {:.2f} W, dissipation "
                    "{:.2f} W): beyond {:.0f} %; {}; do not use the powers as they are",
                    100 * err, r.drive_power_w, r.dissipation_w, 100 * kEnergyBalanceWarn, why));
    return out;
}

nlohmann::json completed_summary(const io::CaseSpec& spec, const MillScene& sc, const dem::World& w,
                                 const MillLoop& loop, const WindowResult& r, bool resume, double wall_before,
                                 double wall_s, std::uint64_t steps_this_sitting, std::size_t signal_rows) {
    const auto& m = *spec.mill;
    const double omega = sc.op.omega_rad_s;
    nlohmann::json s = condition_json(spec, sc, w.dt());
    s["status"] = "completed";
    s["millsense"] = build_json();
    s["resumed"] = resume;
    s["steps"] = w.step_count();
    s["wall_s"] = wall_before + wall_s; // every sitting of the run
    s["wall_s_this_sitting"] = wall_s;
    s["threads"] = omp_get_max_threads();
    s["particle_steps_per_s"] =
        static_cast<double>(steps_this_sitting) * static_cast<double>(w.particles.size()) / wall_s;
    // where this sitting's step time went (World::phase_times): integration,
    // list rebuild, pair contacts, wall contacts, accounting
    s["phase_share"] = io::phase_share_json(w.phase_times());
    s["thread_governor"] = io::thread_governor_json(w.thread_governor());
    s["p_dem_ring_w"] = r.p_ring_w;
    s["p_dem_cover1_w"] = r.p_cover1_w;
    s["p_dem_cover2_w"] = r.p_cover2_w;
    s["p_dem_covers_w"] = r.p_cover1_w + r.p_cover2_w;
    s["p_dem_mill_w"] = r.p_ring_w + r.p_cover1_w + r.p_cover2_w;
    s["t_dem_ring_nm"] = r.p_ring_w / omega;
    s["drive_power_w"] = r.drive_power_w;
    s["dissipation_w"] = r.dissipation_w;
    s["energy_change_w"] = r.energy_change_w;
    // relative to the drive power: with none (a drum that did not turn in the
    // window) there is no balance to state, and 0 would read as a perfect one
    const bool balanced = std::isfinite(r.drive_power_w) && r.drive_power_w > 0;
    s["energy_balance_rel_err"] = balanced
                                      ? nlohmann::json((r.drive_power_w - r.dissipation_w) / r.drive_power_w)
                                      : nlohmann::json(nullptr);
    s["window_start_s"] = loop.st.window_start_s;
    s["window_end_s"] = loop.st.window_end_s;
    s["window_revolutions"] = loop.revs;
    s["steady_state_detected"] = m.schedule.steady_start_s > 0 ? false : !loop.detector.forced();
    // how the window start was chosen: "detected" (consecutive revolution means
    // agreed), "set" (schedule.steady_start_s) or "forced" (the transient limit
    // was reached first: the load may still drift; analyze warns)
    s["window_start_rule"] =
        m.schedule.steady_start_s > 0 ? "set" : (loop.detector.forced() ? "forced" : "detected");
    s["revolution_mean_ring_tz_nm"] = loop.detector.means();
    s["mean_overlap_ratio"] = r.mean_overlap_ratio;
    s["max_overlap_ratio"] = r.max_overlap_ratio;
    s["wall_slot_overflows"] = w.slot_overflows();
    s["signal_rows"] = signal_rows;
    s["sign_convention"] =
        "torques *_tz_nm: z-torque of the force exerted by the particles on the wall; powers: "
        "power the drive delivers, -tz * omega";
    nlohmann::json warns = nlohmann::json::array();
    for (const auto& x : spec.warnings)
        warns.push_back(x);
    for (const auto& x : w.warnings())
        warns.push_back(x);
    for (const auto& x : window_warnings(r))
        warns.push_back(x);
    s["warnings"] = warns;
    return s;
}

// summary.json of a run stopped by a failed health check: what failed,
// where, and what is left on disk to look at.
nlohmann::json failed_summary(const io::CaseSpec& spec, const MillScene& sc, const dem::World& w,
                              const dem::HealthReport& r, std::size_t signal_rows,
                              std::uint64_t last_good_step, double last_ckpt_t) {
    nlohmann::json s = condition_json(spec, sc, w.dt());
    s["status"] = "failed";
    s["diagnostic"] = {{"problem", dem::health_problem_name(r.problem)},
                       {"particle_id", r.particle_id},
                       {"step", r.step},
                       {"time_s", r.time_s},
                       {"value", std::isfinite(r.value) ? r.value : 0.0},
                       {"limit", r.limit},
                       {"what", r.what},
                       {"likely_cause", r.likely_cause},
                       {"message", r.message()}};
    s["signal_rows"] = signal_rows;
    s["last_healthy_step"] = last_good_step;
    s["last_checkpoint_s"] = last_ckpt_t >= 0 ? nlohmann::json(last_ckpt_t) : nlohmann::json(nullptr);
    return s;
}

} // namespace

int run_mill_case(const io::CaseSpec& spec, const SimulateOptions& opt) {
    if (opt.dry_run) return dry_run(spec, opt);
    const int threads = opt.threads > 0 ? opt.threads : spec.simulation.threads;
    if (threads > 0) omp_set_num_threads(threads);
    const bool resume = !opt.resume_dir.empty();
    const std::string dir = resume ? opt.resume_dir : opt.out_dir;
    if (dir.empty()) throw Error("simulate: --out DIR is required (or --dry-run)");
    if (resume) refuse_completed_run(dir);

    // A new run claims its folder before the (slower) scene build; a resumed
    // one touches nothing until its checkpoint has been read and accepted.
    std::unique_ptr<MillRunFolder> folder;
    if (!resume) folder = std::make_unique<MillRunFolder>(dir, opt.force);
    dem::World w;
    w.set_adaptive_threads(!opt.fixed_threads);
    MillScene sc = build_mill_scene(spec, w);
    w.setup(sc.settings);
    const auto& m = *spec.mill;
    const std::uint64_t fingerprint = io::case_fingerprint(spec);
    MillLoop loop(sc, m, w);
    double wall_before = 0; // wall time of the earlier sittings of a resumed run
    if (resume) {
        MillLoopState st = read_mill_checkpoint(dir, fingerprint, w);
        wall_before = st.wall_s;
        loop.restore(std::move(st));
        folder = std::make_unique<MillRunFolder>(dir, false, true);
    }
    MillRunFolder& out = *folder;
    out.log(
        fmt::format("millsense mill run{}: {} balls of {:.1f} mm, {} triangles, speed {:.0f} % of critical "
                    "({:.4f} rad/s), fill {:.1f} %, dt = {:.3g} s, {}",
                    resume ? " (resumed)" : "", sc.op.ball_count, 2e3 * sc.op.ball_radius_m,
                    sc.mesh.n_triangles(), 100 * m.operating.speed_frac, sc.op.omega_rad_s,
                    100 * m.operating.fill_frac, w.dt(), io::threads_text(w)));
    if (resume) {
        out.reopen_signals(loop.rec.columns(), loop.st.signal_rows);
        out.log(fmt::format("resumed from the checkpoint at t = {:.6g} s, step {}, {} signal rows", w.time(),
                            w.step_count(), loop.st.signal_rows));
    } else {
        for (const auto& wmsg : spec.warnings)
            out.log("warning: " + wmsg);
        for (const auto& wmsg : w.warnings())
            out.log("warning: " + wmsg);
        out.write_case(io::resolved_toml(spec));
        out.write_geometry(sc.mesh);
        out.open_signals(loop.rec.columns());
    }

    const dem::HealthLimits limits = mill_health_limits(w, sc, m);
    dem::HealthLimits per_step = limits;
    per_step.max_overlap_ratio = 0;   // every step only the one-comparison pass (speed, non-finite):
    per_step.check_container = false; // ~0.6 % of a step for 1268 balls; the rest every kHealthEvery
    if (!resume)
        out.log(fmt::format(
            "health bounds: speed {:.3g} m/s, contact overlap {:.3g} of the radius, inside the "
            "drum (r <= {:.4g} m + ball radius, 0 <= z <= {:.4g} m)",
            limits.max_speed_m_s, limits.max_overlap_ratio, limits.container_radius_m, limits.axial_max_m));
    const double ckpt_s = spec.output.checkpoint_interval_s,
                 ckpt_wall_s = spec.output.checkpoint_interval_wall_s;
    // checkpoint k falls on the first step at or after k * interval: a function of the step count
    auto ckpt_index = [&](std::uint64_t s) {
        return static_cast<std::uint64_t>(std::floor(static_cast<double>(s) * w.dt() / ckpt_s + 1e-9));
    };
    const auto wall0 = std::chrono::steady_clock::now();
    auto last_ckpt_wall = wall0;
    double last_ckpt_t = resume ? w.time() : -1;
    const std::uint64_t step0 = w.step_count();
    io::Progress progress(w.time(), loop.end_estimate_s(), &out.run_log(),
                          {.quiet = opt.quiet, .json_path = io::progress_path(dir)});
    auto particle_steps = [&] { return (w.step_count() - step0) * w.particles.size(); };
    auto checkpoint = [&] {
        out.commit_signals();
        MillLoopState snap = loop.snapshot(out.signal_rows());
        snap.wall_s =
            wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        write_mill_checkpoint(dir, fingerprint, snap, w);
        last_ckpt_t = w.time();
    };
    std::uint64_t last_good_step = w.step_count();
    auto fail = [&](const dem::HealthReport& r) {
        progress.stop();
        const std::size_t dropped = out.discard_signals();
        out.close_signals();
        out.log("error: " + r.message());
        const std::string kept = fmt::format(
            "{} signal rows, up to the last passed health check (step {}), are kept ({} later rows dropped)",
            out.signal_rows(), last_good_step, dropped);
        out.log(last_ckpt_t >= 0
                    ? fmt::format("the last good checkpoint (t = {:.6g} s) and {}; fix the case and "
                                  "start again with --force",
                                  last_ckpt_t, kept)
                    : fmt::format("no checkpoint was written; {}", kept));
        out.write_summary(
            failed_summary(spec, sc, w, r, out.signal_rows(), last_good_step, last_ckpt_t).dump(2));
        return kExitUnstable;
    };

    const double vtk_every_s = spec.output.vtk_particles ? spec.output.vtk_interval_s : 0.0;
    StopSignals stop;
    while (!loop.done) {
        try {
            w.step();
        } catch (const Error& e) {
            return fail(dem::health_after_step_error(w, e.what()));
        }
        if (loop.rec.accumulate(w)) {
            const SensorSample sample = loop.rec.take();
            if (!finite_sample(sample)) {
                dem::HealthReport r = dem::check_health(w, limits);
                if (r.ok()) r = non_finite_signal_report(w);
                return fail(r);
            }
            out.append_signal(sample);
        }
        if (const std::string msg = loop.after_step(); !msg.empty()) out.log(msg);
        if (vtk_every_s > 0) {
            // a frame each time t crosses a multiple of output.vtk_interval_s
            const auto frame = static_cast<std::uint64_t>(std::floor(w.time() / vtk_every_s));
            if (frame > static_cast<std::uint64_t>(std::floor((w.time() - w.dt()) / vtk_every_s)))
                out.write_particles_frame(w, frame, !opt.resume_dir.empty());
        }
        if (loop.done) break; // the window is complete: no checkpoint of a finished loop
        const std::uint64_t s = w.step_count();
        bool ckpt = ckpt_s > 0 && ckpt_index(s) > ckpt_index(s - 1);
        if (ckpt_wall_s > 0 && s % kHealthEvery == 0) {
            const auto now = std::chrono::steady_clock::now();
            if (std::chrono::duration<double>(now - last_ckpt_wall).count() >= ckpt_wall_s)
                ckpt = true, last_ckpt_wall = now;
        }
        const int stop_sig = StopSignals::received();
        ckpt = ckpt || stop_sig != 0;
        // Every step: speed and finiteness, so a runaway particle is stopped
        // before the next drift takes it (and the neighbour grid) far away.
        // Every kHealthEvery steps and before a checkpoint: container and
        // contacts too; a checkpoint is only taken of a state that passed them.
        const bool full = ckpt || s % kHealthEvery == 0;
        if (const dem::HealthReport r = dem::check_health(w, full ? limits : per_step); !r.ok())
            return fail(r);
        if (full) {
            out.commit_signals();
            last_good_step = s;
        }
        if (ckpt) checkpoint();
        if (stop_sig) {
            progress.stop();
            out.close_signals();
            out.log(
                fmt::format("stopped by signal {} at t = {:.6g} s (step {}); checkpoint written, continue "
                            "with: millsense simulate --resume {}",
                            stop_sig, w.time(), w.step_count(), dir));
            return 128 + stop_sig;
        }
        progress.set_end(loop.end_estimate_s());
        progress.update(w.time(), particle_steps());
    }
    progress.finish(w.time(), particle_steps());
    if (const dem::HealthReport r = dem::check_health(w, limits); !r.ok()) return fail(r);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    out.close_signals();

    const WindowResult r = loop.win.result(w, sc.op.omega_rad_s);
    const nlohmann::json s = completed_summary(spec, sc, w, loop, r, resume, wall_before, wall_s,
                                               w.step_count() - step0, out.signal_rows());
    out.write_front_view(loop.front.to_csv());
    out.write_mesh_average(w, sc.mesh);
    out.write_particles_vtk(w);
    out.write_summary(s.dump(2));
    // a completed run is never resumed: its checkpoint (tens of MB) would only
    // fill the disk, 81 times over in a sweep
    std::error_code ec;
    if (std::filesystem::remove(checkpoint_path(dir), ec))
        out.log("checkpoint.bin removed: the run is complete");
    std::filesystem::remove(io::progress_path(dir), ec); // summary.json tells the rest
    out.log(
        fmt::format("done: P_DEM,Ring = {:.2f} W, P_DEM,Mill = {:.2f} W, energy balance {}, {:.1f} s wall, "
                    "{:.3g} particle-steps/s",
                    r.p_ring_w, s["p_dem_mill_w"].get<double>(),
                    s["energy_balance_rel_err"].is_number()
                        ? fmt::format("{:+.2f} %", 100 * s["energy_balance_rel_err"].get<double>())
                        : std::string("none (no drive power)"),
                    wall_s, s["particle_steps_per_s"].get<double>()));
    // the case's and the engine's warnings were logged at the start
    for (const auto& wmsg : window_warnings(r))
        out.log("warning: " + wmsg);
    return 0;
}

} // namespace ms::sensors
