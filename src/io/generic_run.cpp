#include "io/generic_run.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <omp.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/build_info.hpp"
#include "common/error.hpp"
#include "common/stop_signals.hpp"
#include "dem/world.hpp"
#include "io/csv_writer.hpp"
#include "io/engine_stats.hpp"
#include "io/file_util.hpp"
#include "io/progress.hpp"
#include "io/run_folder.hpp"
#include "io/scene_builder.hpp"
#include "io/vtk_writer.hpp"
#include "io/world_frames.hpp"

namespace fs = std::filesystem;

namespace ms::io {
namespace {

constexpr const char* kCheckpointMagic = "millsense-generic-checkpoint 1";

/// Whether an output with this interval falls on step s: when t = s dt
/// crosses a multiple of the interval. A pure function of the step count, so
/// a resumed run writes at the same steps as an uninterrupted one.
struct Ticker {
    double interval_s = 0, dt = 1;
    bool on() const { return interval_s > 0; }
    bool due(std::uint64_t s) const {
        if (!on() || s == 0) return false;
        return index(s) > index(s - 1);
    }
    std::uint64_t index(std::uint64_t s) const {
        return static_cast<std::uint64_t>(std::floor(static_cast<double>(s) * dt / interval_s + 1e-9));
    }
};

struct LoopState {
    std::uint64_t vtk_frames = 0, csv_frames = 0;
};

void write_checkpoint(const std::string& dir, const CaseSpec& c, const dem::World& w, const LoopState& s) {
    std::ostringstream out(std::ios::binary);
    out << kCheckpointMagic << "\n"
        << "case " << fmt::format("{:016x}", case_fingerprint(c)) << "\n"
        << "vtk_frames " << s.vtk_frames << "\ncsv_frames " << s.csv_frames << "\nend_header\n";
    w.save_state(out);
    write_file_atomic((fs::path(dir) / "checkpoint.bin").string(), out.str());
}

LoopState read_checkpoint(const std::string& dir, const CaseSpec& c, dem::World& w) {
    const std::string path = (fs::path(dir) / "checkpoint.bin").string();
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(fmt::format(
            "--resume {}: no checkpoint.bin in the folder (was checkpoint_interval_s set?)", dir));
    std::string line, key;
    std::getline(in, line);
    if (line != kCheckpointMagic)
        throw Error(fmt::format("{}: not a checkpoint of this millsense version (header '{}')", path, line));
    LoopState s;
    std::string fp;
    while (std::getline(in, line) && line != "end_header") {
        std::istringstream ls(line);
        ls >> key;
        if (key == "case")
            ls >> fp;
        else if (key == "vtk_frames")
            ls >> s.vtk_frames;
        else if (key == "csv_frames")
            ls >> s.csv_frames;
    }
    if (fp != fmt::format("{:016x}", case_fingerprint(c)))
        throw Error(fmt::format(
            "{}: the checkpoint was written for another case (case.resolved.toml changed?)", path));
    w.load_state(in);
    return s;
}

nlohmann::json world_summary(const CaseSpec& c, const dem::World& w) {
    std::size_t n_tri = 0;
    for (const auto& wall : w.walls)
        n_tri += wall.mesh.n_triangles();
    nlohmann::json j;
    j["case"] = c.source_path;
    j["particles"] = w.particles.size();
    j["walls"] = w.walls.size();
    j["groups"] = w.groups.size();
    j["n_triangles"] = n_tri;
    j["dt_s"] = w.dt();
    j["end_time_s"] = c.simulation.end_time_s;
    j["steps_planned"] = static_cast<std::uint64_t>(std::ceil(c.simulation.end_time_s / w.dt() - 1e-9));
    j["normal_model"] = normal_model_name(c.simulation.normal_model);
    j["rolling_model"] = rolling_model_name(c.simulation.rolling_model);
    j["warnings"] = c.warnings;
    for (const auto& s : w.warnings())
        j["warnings"].push_back(s);
    return j;
}

} // namespace

// The hash is over the resolved case as it was written up to 2026-12-20: a
// mill case then also wrote `end_time_s = 0.0` and `internal_volume_m3 =
// 0.0396`, two lines without effect since removed from case.resolved.toml.
// They are put back here so that the checkpoints of earlier runs resume.
std::uint64_t case_fingerprint(const CaseSpec& c) {
    CaseSpec copy = c;
    copy.source_path.clear();
    std::string text = resolved_toml(copy);
    if (c.mill) {
        const auto sim = text.find("[simulation]\n");
        if (sim != std::string::npos) text.insert(sim + 13, "end_time_s = 0.0\n");
        const auto op = text.find("\n[operating]\n");
        const auto fill = op == std::string::npos ? op : text.find("\nfill_frac = ", op);
        const auto eol = fill == std::string::npos ? fill : text.find('\n', fill + 1);
        if (eol != std::string::npos) text.insert(eol + 1, "internal_volume_m3 = 0.0396\n");
    }
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char ch : text)
        h = (h ^ ch) * 1099511628211ull;
    return h;
}

int run_generic_case(const CaseSpec& c, const SimulateOptions& opts) {
    const int threads = opts.threads > 0 ? opts.threads : c.simulation.threads;
    if (threads > 0) omp_set_num_threads(threads);
    const bool resume = !opts.resume_dir.empty();
    const std::string dir = resume ? opts.resume_dir : opts.out_dir;

    if (opts.dry_run) {
        dem::World w;
        w.set_adaptive_threads(!opts.fixed_threads);
        build_world(c, w);
        w.setup(settings_from(c));
        nlohmann::json j = world_summary(c, w);
        j["threads"] = threads > 0 ? threads : omp_get_max_threads();
        if (opts.json)
            fmt::print("{}\n", j.dump());
        else
            fmt::print("{}", resolved_toml(c)), fmt::print("\n# dry run: {}\n", j.dump());
        return 0;
    }
    if (dir.empty()) throw Error("simulate: --out DIR is required (or --dry-run)");
    // summary.json is written when a run completes, and only then: resuming it
    // would append a second last row to groups.csv and overwrite the summary
    if (resume && fs::exists(fs::path(dir) / "summary.json"))
        throw Error(fmt::format(
            "--resume {}: the run is complete (summary.json); there is nothing to continue", dir));
    if (!resume) {
        prepare_run_folder(dir, opts.force);
        write_file_atomic((fs::path(dir) / "case.resolved.toml").string(), resolved_toml(c));
    }
    RunLog log((fs::path(dir) / "log.txt").string(), resume);
    log.info(fmt::format("millsense simulate {} -> {}{}", c.source_path, dir, resume ? " (resume)" : ""));
    for (const auto& wmsg : c.warnings)
        log.warn(wmsg);

    dem::World w;
    w.set_adaptive_threads(!opts.fixed_threads);
    build_world(c, w);
    w.setup(settings_from(c));
    for (const auto& wmsg : w.warnings())
        log.warn(wmsg);
    LoopState st;
    if (resume) {
        st = read_checkpoint(dir, c, w);
        log.info(fmt::format("resumed at t = {} s, step {}", w.time(), w.step_count()));
    }
    const double dt = w.dt();
    const auto end_step = static_cast<std::uint64_t>(std::ceil(c.simulation.end_time_s / dt - 1e-9));
    const OutputSpec& o = c.output;
    const Ticker k_groups{w.groups.empty() ? 0.0 : o.groups_csv_interval_s, dt};
    const Ticker k_vtk{o.vtk_interval_s, dt}, k_csv{o.particles_csv_interval_s, dt};
    const Ticker k_ckpt{o.checkpoint_interval_s, dt};
    log.info(fmt::format("{} particles, {} walls, {} groups, dt = {:.4g} s, {} steps to t = {} s, {}",
                         w.particles.size(), w.walls.size(), w.groups.size(), dt, end_step,
                         c.simulation.end_time_s, threads_text(w)));

    const std::string groups_path = (fs::path(dir) / "groups.csv").string();
    if (resume && k_groups.on()) truncate_csv_after(groups_path, w.time() + 0.5 * dt);
    std::unique_ptr<GroupSeriesWriter> groups;
    if (k_groups.on())
        groups = std::make_unique<GroupSeriesWriter>(groups_path, w.groups, w.settings(),
                                                     resume ? CsvAppender::Mode::Append
                                                            : CsvAppender::Mode::Create);
    const fs::path vtk_dir = fs::path(dir) / "vtk", csv_dir = fs::path(dir) / "particles";
    if (k_vtk.on()) fs::create_directories(vtk_dir);
    if (k_csv.on()) fs::create_directories(csv_dir);
    PvdSeries pvd_particles((vtk_dir / "particles.pvd").string()), pvd_mesh((vtk_dir / "mesh.pvd").string());
    if (resume && k_vtk.on())
        pvd_particles.load_existing(w.time() + 0.5 * dt), pvd_mesh.load_existing(w.time() + 0.5 * dt);
    const bool meshes = o.vtk_meshes && has_mesh_walls(w);
    auto frame_outputs = [&] {
        const std::uint64_t s = w.step_count();
        if ((k_vtk.on() && s == 0) || k_vtk.due(s)) {
            const std::string name = fmt::format("{:06d}", st.vtk_frames++);
            if (o.vtk_particles) {
                write_particles_vtp((vtk_dir / ("particles_" + name + ".vtp")).string(), w.particles);
                pvd_particles.add(w.time(), "particles_" + name + ".vtp");
            }
            if (meshes) {
                write_mesh_vtp((vtk_dir / ("mesh_" + name + ".vtp")).string(), capture_mesh_frame(w));
                pvd_mesh.add(w.time(), "mesh_" + name + ".vtp");
                w.reset_triangle_force_sums(); // force_time_avg: mean over the interval before each frame
            }
        }
        if ((k_csv.on() && s == 0) || k_csv.due(s))
            write_particles_csv((csv_dir / fmt::format("particles_{:06d}.csv", st.csv_frames++)).string(),
                                w.particles, w.materials, w.time());
    };
    if (!resume) frame_outputs();

    std::optional<StopSignals> stop_signals(std::in_place);
    const std::uint64_t n = w.particles.size(), first_step = w.step_count();
    Progress progress(w.time(), c.simulation.end_time_s, &log,
                      {.quiet = opts.quiet, .json_path = progress_path(dir)});
    const auto wall_start = std::chrono::steady_clock::now();
    auto last_wall_ckpt = wall_start;
    int stopped_by = 0;
    bool ckpt_pending = false;
    while (w.step_count() < end_step) {
        w.step();
        const std::uint64_t s = w.step_count();
        bool at_row = true;
        if (groups) {
            groups->accumulate(w.group_loads());
            at_row = k_groups.due(s);
            if (at_row) groups->write_row(w.time());
        }
        frame_outputs();
        progress.update(w.time(), (s - first_step) * n);
        // Checkpoints wait for a group-row boundary, so no partial mean is lost.
        ckpt_pending = ckpt_pending || k_ckpt.due(s);
        if (!at_row) continue;
        bool ckpt = ckpt_pending;
        ckpt_pending = false;
        if (o.checkpoint_interval_wall_s > 0) {
            const auto now = std::chrono::steady_clock::now();
            if (std::chrono::duration<double>(now - last_wall_ckpt).count() >= o.checkpoint_interval_wall_s)
                ckpt = true, last_wall_ckpt = now;
        }
        if (const int sig = StopSignals::received()) ckpt = true, stopped_by = sig;
        if (ckpt) write_checkpoint(dir, c, w, st);
        if (stopped_by) break;
    }
    stop_signals.reset();
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const std::uint64_t steps_run = w.step_count() - first_step;
    progress.finish(w.time(), steps_run * n);
    if (stopped_by) {
        log.info(
            fmt::format("stopped by signal {} at t = {} s; checkpoint written, continue with --resume {}",
                        static_cast<int>(stopped_by), w.time(), dir));
        return 128 + stopped_by;
    }
    if (groups && w.step_count() > 0 && !k_groups.due(w.step_count()))
        groups->write_row(w.time()); // last partial interval
    if (k_ckpt.on() || o.checkpoint_interval_wall_s > 0) write_checkpoint(dir, c, w, st);

    nlohmann::json j = world_summary(c, w);
    const dem::EnergyReport e = w.energy();
    j["status"] = "completed";
    j["millsense"] = build_json();
    j["steps"] = w.step_count();
    j["steps_this_session"] = steps_run;
    j["time_s"] = w.time();
    j["wall_s"] = wall_s;
    j["threads"] = omp_get_max_threads();
    j["particle_steps_per_s"] = wall_s > 0 ? static_cast<double>(steps_run * n) / wall_s : 0.0;
    j["phase_share"] = phase_share_json(w.phase_times());
    j["thread_governor"] = thread_governor_json(w.thread_governor());
    j["rebuilds"] = w.rebuild_count();
    j["pair_contacts"] = w.pair_contact_count();
    j["wall_contacts"] = w.wall_contact_count();
    j["max_overlap_ratio"] = w.max_overlap_ratio();
    j["kinetic_energy_j"] = e.kinetic_j;
    j["potential_energy_j"] = e.potential_j;
    j["dissipated_j"] = e.dissipated_j;
    j["drive_work_j"] = e.drive_work_j;
    j["resumed"] = resume;
    write_file_atomic((fs::path(dir) / "summary.json").string(), j.dump(2) + "\n");
    std::error_code ec;
    fs::remove(progress_path(dir), ec); // summary.json tells the rest
    log.info(fmt::format("done: {} steps in {}, {:.2f} M particle-steps/s; summary.json written", steps_run,
                         format_duration(wall_s), j["particle_steps_per_s"].get<double>() * 1e-6));
    return 0;
}

} // namespace ms::io
