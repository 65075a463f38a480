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

#include "cli/command_registry.hpp"
#include "common/error.hpp"
#include "io/case_spec.hpp"
#include "io/file_util.hpp"
#include "io/generic_run.hpp"
#include "sensors/mill_checkpoint.hpp"
#include "sensors/mill_scene.hpp"

namespace {

struct BenchOptions {
    double speed = 0.75, fill = 0.30;
    double spin_up_s = 0.6; // simulated time before timing: settle 0.3 s, ramp 0.2 s, 0.1 s turning
    int steps = 1000;
    std::vector<int> threads{1, 2};
    bool json = false;
    double ball_diameter_m = 0.011;
    double skin_fraction = 0.4; // Verlet skin / largest radius (the engine default)
    std::string from_dir;       // a mill run folder with checkpoint.bin: time its state
    bool skin_given = false;    // --skin on the command line (with --from: replaces the run's skin)
};

/// The case and state to time: the built-in bench case spun up, or a run
/// folder's resolved case and checkpoint. Returns a description for the header.
std::string prepare_world(const BenchOptions& o, ms::dem::World& w) {
    std::string text, origin;
    if (o.from_dir.empty()) {
        text = fmt::format("[mill]\n[operating]\nspeed_frac = {}\nfill_frac = {}\nball_diameter_m = {}\n"
                           "[schedule]\nsettle_s = 0.3\nramp_s = 0.2\n[simulation]\nrolling_model = "
                           "\"epsd\"\nskin_fraction = {}\n",
                           o.speed, o.fill, o.ball_diameter_m, o.skin_fraction);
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
    const std::uint64_t fingerprint = ms::io::case_fingerprint(spec); // of the case as the run wrote it
    if (!o.from_dir.empty() && o.skin_given) spec.simulation.skin_fraction = o.skin_fraction;
    ms::sensors::MillScene sc = ms::sensors::build_mill_scene(spec, w);
    w.setup(sc.settings);
    const auto& op = spec.mill->operating;
    if (!o.from_dir.empty()) {
        ms::sensors::read_mill_checkpoint(o.from_dir, fingerprint, w);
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
    return fmt::format("SetupD100 bench: fill {:.0f} %, speed {:.0f} % of critical, Hertz-Mindlin + EPSD "
                       "rolling, E = 1e8 Pa",
                       100 * o.fill, 100 * o.speed);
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
        const auto t0 = std::chrono::steady_clock::now();
        double contacts = 0;
        const std::uint64_t rebuilds0 = w.rebuild_count();
        for (int k = 0; k < o.steps; ++k) {
            w.step();
            if (k % 100 == 0)
                contacts += static_cast<double>(w.pair_contact_count() + w.wall_contact_count());
        }
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double n = static_cast<double>(w.particles.size());
        const double samples = (o.steps + 99) / 100;
        runs.push_back({{"threads", th},
                        {"particles", w.particles.size()},
                        {"steps", o.steps},
                        {"wall_s", s},
                        {"particle_steps_per_s", n * o.steps / s},
                        {"wall_s_per_simulated_s", s / (o.steps * w.dt())},
                        {"contacts_per_particle", contacts / samples / n},
                        {"list_rebuilds", w.rebuild_count() - rebuilds0},
                        {"dt_s", w.dt()}});
    }
    if (o.json) {
        fmt::print("{}\n", nlohmann::json{{"state", what}, {"runs", runs}}.dump());
        return 0;
    }
    fmt::print("{}, dt = {:.3g} s\n", what, w.dt());
    fmt::print("{:>8} {:>10} {:>8} {:>10} {:>22} {:>20} {:>22} {:>14}\n", "threads", "particles", "steps",
               "wall_s", "particle_steps_per_s", "wall_s/simulated_s", "contacts_per_particle",
               "steps/rebuild");
    for (const auto& r : runs)
        fmt::print("{:>8} {:>10} {:>8} {:>10.3f} {:>22.4g} {:>20.1f} {:>22.2f} {:>14.1f}\n",
                   r["threads"].get<int>(), r["particles"].get<std::size_t>(), r["steps"].get<int>(),
                   r["wall_s"].get<double>(), r["particle_steps_per_s"].get<double>(),
                   r["wall_s_per_simulated_s"].get<double>(), r["contacts_per_particle"].get<double>(),
                   r["steps"].get<double>() / std::max<double>(1.0, r["list_rebuilds"].get<double>()));
    return 0;
}

ms::cli::RegisterCommand reg("bench", [](CLI::App& app) {
    auto* sub =
        app.add_subcommand("bench", "Benchmark the engine on the SetupD100 mill (particle-timesteps/s)");
    auto o = std::make_shared<BenchOptions>();
    sub->add_option("--steps", o->steps, "timed steps per thread count")->check(CLI::PositiveNumber);
    sub->add_option("--threads", o->threads, "thread counts to time");
    sub->add_option("--speed", o->speed, "fraction of critical speed")->check(CLI::Range(0.05, 2.0));
    sub->add_option("--fill", o->fill, "fill fraction")->check(CLI::Range(0.25, 0.45));
    sub->add_option("--spin-up", o->spin_up_s, "simulated seconds before timing")->check(CLI::PositiveNumber);
    sub->add_option("--ball-diameter", o->ball_diameter_m, "ball diameter, m (0.011 for SetupD100)");
    sub->add_option("--skin", o->skin_fraction, "Verlet skin, fraction of the ball radius")
        ->check(CLI::PositiveNumber)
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
