#include "cli/bench_state.hpp"

#include <filesystem>
#include <functional>
#include <unistd.h>

#include <fmt/format.h>

#include "common/build_info.hpp"
#include "common/error.hpp"
#include "io/case_spec.hpp"
#include "io/file_util.hpp"
#include "mill/operating.hpp"
#include "run/checkpoint.hpp"
#include "run/mill_job.hpp"
#include "run/progress.hpp"

namespace fs = std::filesystem;

namespace ms::cli {

std::string bench_case_text(const BenchCase& c) {
    // The load mass comes from the fill -> mass table of Table 1 (per 60 mm
    // of drum): a drum `scale` times as long holds `scale` times the mass.
    const mill::OperatingSpec defaults;
    std::string fills, masses;
    for (std::size_t k = 0; k < defaults.table_fill.size(); ++k) {
        fills += fmt::format("{}{}", k ? ", " : "", defaults.table_fill[k]);
        masses += fmt::format("{}{}", k ? ", " : "", defaults.table_mass_kg[k] * c.scale);
    }
    return fmt::format("# millsense bench state: SetupD100, drum length x {}\n[mill]\nlength_m = {}\n"
                       "[operating]\nspeed_frac = {}\nfill_frac = {}\nball_diameter_m = {}\n"
                       "table_fill = [{}]\ntable_mass_kg = [{}]\n"
                       "[schedule]\nsettle_s = 0.3\nramp_s = 0.2\n[simulation]\nrolling_model = "
                       "\"epsd\"\nskin_fraction = {}\n",
                       c.scale, 0.060 * c.scale, c.speed, c.fill, c.ball_diameter_m, fills, masses,
                       c.skin_fraction);
}

std::string bench_state_folder(const std::string& state_dir, const BenchCase& c) {
    // FNV-1a of the case, the revolutions and the checkpoint format: the
    // digest names the engine, this names the load and how it is stored
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char ch :
         bench_case_text(c) + fmt::format("rev {}{}", c.revolutions, run::kCheckpointFormat))
        h = (h ^ ch) * 1099511628211ull;
    return (fs::path(state_dir) / fmt::format("c{:.0f}-j{:.0f}-x{}-{}-{:08x}", 100 * c.speed, 100 * c.fill,
                                              c.scale, millsense_physics_digest(), h & 0xffffffffu))
        .string();
}

std::string default_bench_state_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("bench-state") : (exe.parent_path() / "bench-state").string();
}

std::string load_or_make_bench_state(const std::string& state_dir, const BenchCase& c, dem::World& w,
                                     bool quiet) {
    const std::string dir = bench_state_folder(state_dir, c);
    const std::string text = bench_case_text(c);
    const std::string origin = (fs::path(dir) / "case.resolved.toml").string();
    io::CaseSpec spec = io::parse_case(text, origin);
    const std::uint64_t fingerprint = run::case_fingerprint(spec);
    const mill::MillScene sc = run::build_mill_world(spec, w);
    w.setup(run::mill_settings(spec));
    if (fs::exists(run::checkpoint_path(dir))) {
        run::read_checkpoint_world(dir, {"mill", fingerprint, 0}, w);
        return dir;
    }
    const double t_end = sc.ramp_end_s + c.revolutions * sc.revolution_s;
    if (!quiet)
        fmt::print(stderr,
                   "bench: making the state once ({} balls; settle, ramp, {} revolution(s) at {:.0f} % of "
                   "critical: {:.2f} s simulated, {} steps), kept in {}\n",
                   w.particles.size(), c.revolutions, 100 * c.speed, t_end, static_cast<long>(t_end / w.dt()),
                   dir);
    {
        run::ProgressOptions po;
        po.quiet = quiet;
        run::Progress progress(w.time(), t_end, nullptr, po);
        std::uint64_t psteps = 0;
        while (w.time() < t_end) {
            w.step();
            psteps += w.particles.size();
            progress.update(w.time(), psteps);
        }
        progress.finish(w.time(), psteps);
    }
    // A run folder of its own: a kill while it is written leaves no state
    // (made in a temporary folder, renamed whole), and `bench --from DIR`
    // of any build with this checkpoint format times it too.
    const std::string tmp = dir + fmt::format(".tmp{}", static_cast<long>(::getpid()));
    fs::create_directories(tmp);
    io::write_file_atomic((fs::path(tmp) / "case.resolved.toml").string(), text);
    run::write_checkpoint(tmp, {"mill", fingerprint, 0}, w, {});
    std::error_code ec;
    fs::rename(tmp, dir, ec);
    if (ec) { // another bench made it meanwhile: theirs is the same state
        fs::remove_all(tmp, ec);
    }
    return dir;
}

} // namespace ms::cli
