// millsense bench: particle-timesteps per second of the SetupD100 mill (30 %
// fill, 75 % of critical speed, E = 1e8 Pa, dt = 0.2 Rayleigh time), settled
// and turning, timed at 1 and 2 threads from the same saved state.
#include <chrono>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "cli/command_registry.hpp"
#include "io/case_spec.hpp"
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
};

int run_bench(const BenchOptions& o) {
    const std::string text =
        fmt::format("[mill]\n[operating]\nspeed_frac = {}\nfill_frac = {}\nball_diameter_m = {}\n"
                    "[schedule]\nsettle_s = 0.3\nramp_s = 0.2\n[simulation]\nrolling_model = "
                    "\"epsd\"\nskin_fraction = {}\n",
                    o.speed, o.fill, o.ball_diameter_m, o.skin_fraction);
    const ms::io::CaseSpec spec = ms::io::parse_case(text, "<built-in SetupD100 bench case>");
    ms::dem::World w;
    ms::sensors::MillScene sc = ms::sensors::build_mill_scene(spec, w);
    w.setup(sc.settings);
    if (!o.json)
        fmt::print(stderr, "bench: {} balls, spinning up {:.2f} s of simulated time ({} steps) ...\n",
                   w.particles.size(), o.spin_up_s, static_cast<long>(o.spin_up_s / w.dt()));
    while (w.time() < o.spin_up_s)
        w.step();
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
                        {"dt_s", w.dt()}});
    }
    if (o.json) {
        fmt::print("{}\n", nlohmann::json{{"runs", runs}}.dump());
        return 0;
    }
    fmt::print("SetupD100 bench: fill {:.0f} %, speed {:.0f} % of critical, Hertz-Mindlin + EPSD rolling, "
               "E = 1e8 Pa, dt = {:.3g} s\n",
               100 * o.fill, 100 * o.speed, w.dt());
    fmt::print("{:>8} {:>10} {:>8} {:>10} {:>22} {:>20} {:>22}\n", "threads", "particles", "steps", "wall_s",
               "particle_steps_per_s", "wall_s/simulated_s", "contacts_per_particle");
    for (const auto& r : runs)
        fmt::print("{:>8} {:>10} {:>8} {:>10.3f} {:>22.4g} {:>20.1f} {:>22.2f}\n", r["threads"].get<int>(),
                   r["particles"].get<std::size_t>(), r["steps"].get<int>(), r["wall_s"].get<double>(),
                   r["particle_steps_per_s"].get<double>(), r["wall_s_per_simulated_s"].get<double>(),
                   r["contacts_per_particle"].get<double>());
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
    sub->add_flag("--json", o->json, "print one JSON object");
    return std::function<int()>{[o] { return run_bench(*o); }};
});

} // namespace
