#include "run/driver.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <omp.h>

#include "common/build_info.hpp"
#include "common/error.hpp"
#include "common/stop_signals.hpp"
#include "io/engine_stats.hpp"
#include "io/file_util.hpp"
#include "run/checkpoint.hpp"

namespace fs = std::filesystem;

namespace ms::run {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

void write_summary(const std::string& dir, const nlohmann::json& s) {
    io::write_file_atomic((fs::path(dir) / "summary.json").string(), s.dump(2) + "\n");
}

} // namespace

std::string claim_run_folder(const SimulateOptions& opts) {
    const bool resume = !opts.resume_dir.empty();
    const std::string dir = resume ? opts.resume_dir : opts.out_dir;
    if (dir.empty()) throw Error("simulate: --out DIR is required (or --dry-run)");
    if (resume)
        refuse_completed_run(dir);
    else
        io::prepare_run_folder(dir, opts.force);
    return dir;
}

int apply_thread_options(const SimulateOptions& opts, const io::CaseSpec& c, dem::World& w) {
    const int threads = opts.threads > 0 ? opts.threads : c.simulation.threads;
    if (threads > 0) omp_set_num_threads(threads);
    w.set_adaptive_threads(!opts.fixed_threads);
    return threads;
}

RunDriver::RunDriver(const io::CaseSpec& c, const SimulateOptions& opts, std::string dir, Scene& scene,
                     std::vector<std::unique_ptr<Observer>> observers)
    : case_(c), opts_(opts), dir_(std::move(dir)), scene_(scene),
      observers_(std::move(observers)), ctx_{scene.world(), log_, dir_, !opts.resume_dir.empty(),
                                             scene.health_limits()},
      case_fp_(case_fingerprint(c)) {}

std::vector<Observer*> RunDriver::observer_list() const {
    std::vector<Observer*> v;
    for (const auto& o : observers_)
        v.push_back(o.get());
    return v;
}

// Called only after a passed full health check, whose commit() has written every held row.
void RunDriver::checkpoint() {
    const CheckpointIdentity id{scene_.kind(), case_fp_, wall_before_ + seconds_since(wall0_)};
    write_checkpoint(dir_, id, ctx_.world, observer_list());
    last_ckpt_t_ = ctx_.world.time();
}

int RunDriver::fail(const dem::HealthReport& r) {
    if (progress_) progress_->stop();
    std::string kept;
    for (auto& o : observers_)
        if (const std::string k = o->discard(ctx_); !k.empty()) kept += (kept.empty() ? "" : ", ") + k;
    for (auto& o : observers_)
        o->close(ctx_);
    log_.info("error: " + r.message());
    kept = kept.empty() ? fmt::format("the outputs up to the last passed health check (step {}) are kept",
                                      last_good_step_)
                        : fmt::format("{}, up to the last passed health check (step {}), are kept", kept,
                                      last_good_step_);
    log_.info(last_ckpt_t_ >= 0 ? fmt::format("the last good checkpoint (t = {:.6g} s) and {}; fix the case "
                                              "and start again with --force",
                                              last_ckpt_t_, kept)
                                : fmt::format("no checkpoint was written; {}", kept));
    nlohmann::json s = scene_.describe();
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
    s["last_healthy_step"] = last_good_step_;
    s["last_checkpoint_s"] = last_ckpt_t_ >= 0 ? nlohmann::json(last_ckpt_t_) : nlohmann::json(nullptr);
    for (const auto& o : observers_)
        o->report(s);
    write_summary(dir_, s);
    return kExitUnstable;
}

int RunDriver::run() {
    dem::World& w = ctx_.world;
    const bool resume = ctx_.resumed;
    // A resumed run touches nothing until its checkpoint has been read and accepted.
    if (resume) {
        wall_before_ = read_checkpoint(dir_, {scene_.kind(), case_fp_, 0}, w, observer_list());
        last_ckpt_t_ = w.time();
    }
    log_.open((fs::path(dir_) / "log.txt").string(), resume);
    for (const auto& line : scene_.start_lines(resume))
        log_.info(line);
    const dem::HealthLimits& limits = ctx_.limits;
    if (resume) {
        log_.info(
            fmt::format("resumed from the checkpoint at t = {:.6g} s, step {}", w.time(), w.step_count()));
    } else {
        for (const auto& m : case_.warnings)
            log_.warn(m);
        for (const auto& m : w.warnings())
            log_.warn(m);
        io::write_file_atomic((fs::path(dir_) / "case.resolved.toml").string(), io::resolved_toml(case_));
        scene_.write_inputs(dir_);
        std::string bounds =
            fmt::format("health bounds: speed {:.3g} m/s, contact overlap {:.3g} of the radius",
                        limits.max_speed_m_s, limits.max_overlap_ratio);
        if (limits.check_container)
            bounds += fmt::format(", inside the drum (r <= {:.4g} m + ball radius, {:.4g} <= z <= {:.4g} m)",
                                  limits.container_radius_m, limits.axial_min_m, limits.axial_max_m);
        if (limits.check_box)
            bounds += fmt::format(", inside ({:.4g}, {:.4g}, {:.4g}) to ({:.4g}, {:.4g}, {:.4g}) m",
                                  limits.box_lo.x, limits.box_lo.y, limits.box_lo.z, limits.box_hi.x,
                                  limits.box_hi.y, limits.box_hi.z);
        log_.info(bounds);
    }
    for (auto& o : observers_)
        o->begin(ctx_);

    // Every step only the one-comparison pass (speed, non-finite): ~0.6 % of a
    // step for 1268 balls; the container and the contacts every kHealthEvery.
    dem::HealthLimits per_step = limits;
    per_step.max_overlap_ratio = 0;
    per_step.check_container = per_step.check_box = false;
    struct Due {
        Trigger trigger;
        Observer* observer;
    };
    std::vector<Due> schedule;
    for (const auto& o : observers_)
        if (const Trigger t = o->trigger(); t.on()) schedule.push_back({t, o.get()});
    const Trigger ckpt_due = Trigger::sim_time(case_.output.checkpoint_interval_s, w.dt());
    const double ckpt_wall_s = case_.output.checkpoint_interval_wall_s;

    wall0_ = std::chrono::steady_clock::now();
    auto last_ckpt_wall = wall0_;
    const std::uint64_t step0 = w.step_count(), n = w.particles.size();
    last_good_step_ = step0;
    progress_ =
        std::make_unique<Progress>(w.time(), scene_.end_estimate_s(), &log_,
                                   ProgressOptions{.quiet = opts_.quiet, .json_path = progress_path(dir_)});
    progress_->set_note([this] { return scene_.phase(); });
    auto particle_steps = [&] { return (w.step_count() - step0) * n; };
    StopSignals stop;
    while (!scene_.done()) {
        try {
            w.step();
        } catch (const Error& e) { // it refuses to take a non-finite state further
            return fail(dem::health_after_step_error(w, e.what()));
        }
        try {
            for (const Due& d : schedule)
                if (d.trigger.due(w.step_count())) d.observer->after_step(ctx_);
        } catch (const RunFailure& f) {
            return fail(f.report);
        }
        if (scene_.done()) break; // no checkpoint of a finished run
        const std::uint64_t s = w.step_count();
        bool ckpt = ckpt_due.due(s);
        if (ckpt_wall_s > 0 && s % kHealthEvery == 0) {
            const auto now = std::chrono::steady_clock::now();
            if (std::chrono::duration<double>(now - last_ckpt_wall).count() >= ckpt_wall_s)
                ckpt = true, last_ckpt_wall = now;
        }
        const int stop_sig = StopSignals::received();
        ckpt = ckpt || stop_sig != 0;
        // Every step: speed and finiteness, so a runaway particle is stopped
        // before the next drift takes it (and the neighbour grid) far away.
        // Every kHealthEvery steps and before a checkpoint: everything; a
        // checkpoint is only taken of a state that passed it.
        const bool full = ckpt || s % kHealthEvery == 0;
        if (const dem::HealthReport r = dem::check_health(w, full ? limits : per_step); !r.ok())
            return fail(r);
        if (full) {
            for (auto& o : observers_)
                o->commit(ctx_);
            last_good_step_ = s;
        }
        if (ckpt) checkpoint();
        if (stop_sig) {
            progress_->stop();
            for (auto& o : observers_)
                o->close(ctx_);
            log_.info(
                fmt::format("stopped by signal {} at t = {:.6g} s (step {}); checkpoint written, continue "
                            "with: millsense simulate --resume {}",
                            stop_sig, w.time(), w.step_count(), dir_));
            return 128 + stop_sig;
        }
        progress_->set_end(scene_.end_estimate_s());
        progress_->update(w.time(), particle_steps());
    }
    progress_->finish(w.time(), particle_steps());
    if (const dem::HealthReport r = dem::check_health(w, limits); !r.ok()) return fail(r);
    const double wall_s = seconds_since(wall0_);
    const std::uint64_t steps_run = w.step_count() - step0;

    nlohmann::json s = scene_.describe();
    s["status"] = "completed";
    s["millsense"] = build_json();
    s["resumed"] = resume;
    s["steps"] = w.step_count();
    s["wall_s"] = wall_before_ + wall_s; // every sitting of the run
    s["wall_s_this_sitting"] = wall_s;
    s["threads"] = omp_get_max_threads();
    s["particle_steps_per_s"] = wall_s > 0 ? static_cast<double>(steps_run * n) / wall_s : 0.0;
    // where this sitting's step time went (World::phase_times): integration,
    // list rebuild, pair contacts, wall contacts, accounting
    s["phase_share"] = io::phase_share_json(w.phase_times());
    s["thread_governor"] = io::thread_governor_json(w.thread_governor());
    nlohmann::json warns = nlohmann::json::array();
    for (const auto& x : case_.warnings)
        warns.push_back(x);
    for (const auto& x : w.warnings())
        warns.push_back(x);
    s["warnings"] = warns;
    const std::size_t logged_warnings = warns.size(); // logged at the start
    scene_.summarize(s, steps_run);
    for (auto& o : observers_)
        o->commit(ctx_);
    for (auto& o : observers_)
        o->finish(ctx_, s);
    for (auto& o : observers_)
        o->close(ctx_);
    write_summary(dir_, s);
    // a completed run is never resumed: its checkpoint (tens of MB) would only
    // fill the disk, 81 times over in a sweep
    std::error_code ec;
    if (fs::remove(checkpoint_path(dir_), ec)) log_.info("checkpoint.bin removed: the run is complete");
    fs::remove(progress_path(dir_), ec); // summary.json tells the rest
    log_.info(scene_.done_line(s));
    for (std::size_t k = logged_warnings; k < s["warnings"].size(); ++k)
        log_.warn(s["warnings"][k].get<std::string>());
    return 0;
}

} // namespace ms::run
