// millsense bench: particle-timesteps per second of the SetupD100 mill (30 %
// fill, 75 % of critical speed, E = 1e8 Pa, dt = 0.2 Rayleigh time), settled
// and turning, timed at 1 and 2 threads from the same saved state. With
// --from RUN_DIR it times a real run's state instead (its checkpoint.bin): a
// load in its steady tumbling regime, which a short spin-up never reaches.
#include <chrono>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "cli/bench_state.hpp"
#include "cli/command_registry.hpp"
#include "cli/number_checks.hpp"
#include "common/build_info.hpp"
#include "common/error.hpp"
#include "io/case_spec.hpp"
#include "io/engine_stats.hpp"
#include "io/file_util.hpp"
#include "run/checkpoint.hpp"
#include "run/mill_job.hpp"

namespace {

struct BenchOptions {
    ms::cli::BenchCase c;
    double spin_up_s = 0; // > 0: time a bed spun up this long (not kept) instead of the study state
    int steps = 3000;
    std::vector<int> threads{1, 2};
    bool json = false;
    std::string from_dir;       // a mill run folder with checkpoint.bin: time its state
    std::string state_dir;      // where the study state is kept ("": beside the executable)
    bool skin_given = false;    // --skin on the command line (with --from: replaces the run's skin)
    bool fixed_threads = false; // exactly N threads, no thread governor (scaling measurements)
};

/// The case and state to time: the study state (kept), a spun-up bed, or a
/// run folder's resolved case and checkpoint. Returns a description.
std::string prepare_world(const BenchOptions& o, ms::dem::World& w) {
    const auto& c = o.c;
    if (o.from_dir.empty() && o.spin_up_s <= 0) {
        const std::string dir = ms::cli::load_or_make_bench_state(
            o.state_dir.empty() ? ms::cli::default_bench_state_dir() : o.state_dir, c, w, o.json);
        return fmt::format("SetupD100 study state ({}): fill {:.0f} %, speed {:.0f} % of critical, drum "
                           "length x {}, t = {:.3f} s after {} revolution(s) at speed, Hertz-Mindlin + EPSD "
                           "rolling, E = 1e8 Pa",
                           dir, 100 * c.fill, 100 * c.speed, c.scale, w.time(), c.revolutions);
    }
    std::string text, origin;
    if (o.from_dir.empty()) {
        text = ms::cli::bench_case_text(c);
        origin = "<built-in SetupD100 bench case>";
    } else {
        origin = (std::filesystem::path(o.from_dir) / "case.resolved.toml").string();
        if (!std::filesystem::exists(origin))
            throw ms::Error(
                fmt::format("bench --from {}: no case.resolved.toml; is it a mill run folder?", o.from_dir));
        text = ms::io::read_file(origin);
    }
    ms::io::CaseSpec spec = ms::io::parse_case(text, origin);
    if (!spec.mill) throw ms::Error(fmt::format("bench: {} is not a mill case", origin));
    const std::uint64_t fingerprint = ms::run::case_fingerprint(spec); // of the case as the run wrote it
    if (!o.from_dir.empty() && o.skin_given) spec.simulation.engine.skin_fraction = c.skin_fraction;
    ms::run::build_mill_world(spec, w);
    w.setup(ms::run::mill_settings(spec));
    const auto& op = spec.mill->operating;
    if (!o.from_dir.empty()) {
        ms::run::read_checkpoint_world(o.from_dir, {"mill", fingerprint, 0}, w, /*any_physics=*/true);
        if (o.skin_given) w.rebuild_neighbor_lists(); // the saved lists were built for the run's skin
        return fmt::format(
            "{}: fill {:.1f} %, speed {:.0f} % of critical, from its checkpoint at t = {:.3f} s", o.from_dir,
            100 * op.fill_frac, 100 * op.speed_frac, w.time());
    }
    if (!o.json)
        fmt::print(stderr, "bench: {} balls, spinning up {:.2f} s of simulated time ({} steps) ...\n",
                   w.particles.size(), o.spin_up_s, static_cast<long>(o.spin_up_s / w.dt()));
    while (w.time() < o.spin_up_s)
        w.step();
    return fmt::format("SetupD100 bench, spun up {:.2f} s: fill {:.0f} %, speed {:.0f} % of critical, drum "
                       "length x {}, Hertz-Mindlin + EPSD rolling, E = 1e8 Pa",
                       o.spin_up_s, 100 * c.fill, 100 * c.speed, c.scale);
}

int run_bench(const BenchOptions& o) {
    ms::dem::World w;
    const std::string what = prepare_world(o, w);
    std::stringstream state;
    w.save_state(state);
    const std::string saved = state.str();

    nlohmann::json runs = nlohmann::json::array();
    for (int th : o.threads) {
        std::stringstream in(saved);
        w.load_state(in);
        omp_set_num_threads(th);
        w.set_adaptive_threads(!o.fixed_threads);
        w.reset_phase_times();
        const auto t0 = std::chrono::steady_clock::now();
        double contacts = 0, listed = 0, wall_cands = 0;
        const std::uint64_t rebuilds0 = w.rebuild_count();
        for (int k = 0; k < o.steps; ++k) {
            w.step();
            if (k % 100 == 0) {
                contacts += static_cast<double>(w.pair_contact_count() + w.wall_contact_count());
                listed += static_cast<double>(w.pair_list_size());
                wall_cands += static_cast<double>(w.wall_candidate_count());
            }
        }
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double n = static_cast<double>(w.particles.size());
        // FNV-1a of the exact state after the timed steps: equal digests mean
        // bitwise-equal runs (1 and 2 threads, or two builds of one physics)
        std::stringstream after;
        w.save_state(after);
        std::uint64_t digest = 1469598103934665603ull;
        for (const unsigned char ch : after.str())
            digest = (digest ^ ch) * 1099511628211ull;
        const double samples = (o.steps + 99) / 100;
        const auto rebuilds = w.rebuild_count() - rebuilds0;
        runs.push_back({{"threads", th},
                        {"particles", w.particles.size()},
                        {"steps", o.steps},
                        {"wall_s", s},
                        {"particle_steps_per_s", n * o.steps / s},
                        {"wall_s_per_simulated_s", s / (o.steps * w.dt())},
                        {"contacts_per_particle", contacts / samples / n},
                        {"listed_pairs_per_particle", listed / samples / n},
                        {"wall_candidates_per_particle", wall_cands / samples / n},
                        {"list_rebuilds", rebuilds},
                        {"rebuilds_per_step", static_cast<double>(rebuilds) / o.steps},
                        {"phase_share", ms::io::phase_share_json(w.phase_times())},
                        {"state_digest", fmt::format("{:016x}", digest)},
                        {"thread_governor", ms::io::thread_governor_json(w.thread_governor())},
                        {"dt_s", w.dt()}});
    }
    if (o.json) {
        fmt::print("{}\n", nlohmann::json{{"state", what},
                                          {"physics_digest", ms::millsense_physics_digest()},
                                          {"commit", ms::millsense_commit()},
                                          {"runs", runs}}
                               .dump());
        return 0;
    }
    fmt::print("{}, dt = {:.3g} s\n", what, w.dt());
    fmt::print(
        "{:>7} {:>9} {:>6} {:>8} {:>20} {:>18} {:>20} {:>13}   share of the step: integrate / rebuild / "
        "pairs / walls / accounting\n",
        "threads", "particles", "steps", "wall_s", "particle_steps_per_s", "wall_s/simulated_s",
        "contacts_per_particle", "steps/rebuild");
    for (const auto& r : runs) {
        const auto& ph = r["phase_share"];
        fmt::print(
            "{:>7} {:>9} {:>6} {:>8.3f} {:>20.4g} {:>18.1f} {:>20.2f} {:>13.1f}   {:.0f} / {:.0f} / {:.0f} / "
            "{:.0f} / {:.0f} %\n",
            r["threads"].get<int>(), r["particles"].get<std::size_t>(), r["steps"].get<int>(),
            r["wall_s"].get<double>(), r["particle_steps_per_s"].get<double>(),
            r["wall_s_per_simulated_s"].get<double>(), r["contacts_per_particle"].get<double>(),
            r["steps"].get<double>() / std::max<double>(1.0, r["list_rebuilds"].get<double>()),
            100 * ph["integration"].get<double>(), 100 * ph["list_rebuild"].get<double>(),
            100 * ph["pair_contacts"].get<double>(), 100 * ph["wall_contacts"].get<double>(),
            100 * ph["accounting"].get<double>());
    }
    return 0;
}

ms::cli::RegisterCommand reg("bench", [](CLI::App& app) {
    auto* sub =
        app.add_subcommand("bench", "Benchmark the engine on the SetupD100 mill (particle-timesteps/s)");
    auto o = std::make_shared<BenchOptions>();
    sub->add_option("--steps", o->steps, "timed steps per thread count (default 3000)")
        ->check(ms::cli::whole_number_from(1));
    sub->add_option("--threads", o->threads, "thread counts to time")->check(ms::cli::whole_number_from(1));
    sub->add_flag("--fixed-threads", o->fixed_threads,
                  "use exactly each thread count (by default the engine's governor may use fewer when that "
                  "is faster, as in a run)");
    sub->add_option("--speed", o->c.speed, "fraction of critical speed")
        ->check(ms::cli::number_in(0.05, 2.0));
    sub->add_option("--fill", o->c.fill, "fill fraction")->check(ms::cli::number_in(0.25, 0.45));
    sub->add_option("--spin-up", o->spin_up_s,
                    "time a bed spun up this many simulated seconds from the fill (not kept) instead of the "
                    "study state")
        ->check(ms::cli::positive_number());
    sub->add_option("--revolutions", o->c.revolutions,
                    "whole revolutions at speed after the ramp in the study state (default 1)")
        ->check(ms::cli::number_in(0.1, 100.0));
    sub->add_option("--scale", o->c.scale,
                    "drum length x SCALE at the same fill: SCALE x the balls (the O(N) check: 4, 16)")
        ->check(ms::cli::number_in(0.25, 64.0));
    sub->add_option("--state", o->state_dir,
                    "folder that keeps the study states, one per physics digest and load (default: "
                    "bench-state/ beside the executable)");
    sub->add_option("--ball-diameter", o->c.ball_diameter_m, "ball diameter, m (0.011 for SetupD100)");
    sub->add_option("--skin", o->c.skin_fraction, "Verlet skin, fraction of the smallest radius")
        ->check(ms::cli::positive_number())
        ->capture_default_str();
    sub->add_option(
           "--from", o->from_dir,
           "time the state of a mill run folder (its case.resolved.toml and checkpoint.bin) instead "
           "of the built-in case (--speed, --fill, --ball-diameter and --spin-up do not apply; --skin "
           "replaces the run's skin)")
        ->check(CLI::ExistingDirectory);
    sub->add_flag("--json", o->json, "print one JSON object");
    return std::function<int()>{[o, sub] {
        o->skin_given = sub->count("--skin") > 0;
        return run_bench(*o);
    }};
});

} // namespace
