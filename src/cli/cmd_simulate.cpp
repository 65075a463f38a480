// `millsense simulate CASE.toml --out DIR`: generic scenes go to
// run::run_generic_case, cases with a [mill] table to run::run_mill_case;
// both run in the one driver (run/driver.hpp).
#include <filesystem>

#include <fmt/format.h>

#include "cli/command_registry.hpp"
#include "cli/number_checks.hpp"
#include "common/error.hpp"
#include "io/case_spec.hpp"
#include "mill/mill_mesh.hpp"
#include "mill/mill_scene.hpp"
#include "run/generic_job.hpp"
#include "run/mill_job.hpp"

namespace ms::cli {
namespace {

struct SimulateArgs {
    std::string case_path, out_dir, resume_dir, export_dir;
    bool force = false, dry_run = false, json = false, quiet = false;
    int threads = 0;
    bool fixed_threads = false;
    double speed = -1, fill = -1;
    std::vector<std::string> sets;
};

/// The mill's meshes as one STL per group (lifter{i}_BF/TF/FF/AL, cover1,
/// cover2) plus ring.stl: a liner designer edits them and gives the group
/// files back as mill.user_stl. Existing STL files are never overwritten
/// without --force.
int export_geometry(const io::CaseSpec& spec, const std::string& dir, bool force) {
    namespace fs = std::filesystem;
    if (!spec.mill)
        throw Error(
            "--export-geometry: the case has no [mill] table (a generic scene's walls are its own files)");
    std::error_code ec;
    if (!force && fs::is_directory(dir, ec))
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.path().extension() == ".stl")
                throw Error(
                    fmt::format("--export-geometry {}: the folder already holds STL files ({}); nothing "
                                "was changed. Choose another folder or pass --force",
                                dir, e.path().filename().string()));
    const mill::MillScene sc = mill::describe_mill_scene(*spec.mill);
    mill::export_stl(sc.mesh, dir, true);
    fmt::print("{} groups written to {} (one STL per group, binary, metres; ring.stl is the whole ring). Use "
               "them as mill.user_stl = [\"{}/lifter0_BF.stl\", ...] without ring.stl\n",
               sc.mesh.group_names.size(), dir, dir);
    return 0;
}

int run_simulate(const SimulateArgs& a) {
    run::SimulateOptions opts;
    opts.out_dir = a.out_dir;
    opts.force = a.force;
    opts.threads = a.threads;
    opts.fixed_threads = a.fixed_threads;
    opts.dry_run = a.dry_run;
    opts.json = a.json;
    opts.quiet = a.quiet;
    opts.resume_dir = a.resume_dir;
    if (a.speed >= 0) opts.overrides.push_back(io::speed_override(a.speed));
    if (a.fill >= 0) opts.overrides.push_back(io::fill_override(a.fill));
    for (const auto& s : a.sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw Error(
                fmt::format("--set '{}': expected KEY=VALUE, e.g. --set simulation.end_time_s=0.5", s));
        opts.overrides.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    }
    if (!a.resume_dir.empty()) {
        if (!opts.overrides.empty())
            throw Error("--resume continues a run exactly as it was set up: --speed, --fill and --set cannot "
                        "be used");
        if (!a.out_dir.empty() && a.out_dir != a.resume_dir)
            throw Error("--resume DIR continues in DIR itself; drop --out");
        opts.case_path = (std::filesystem::path(a.resume_dir) / "case.resolved.toml").string();
        if (!std::filesystem::exists(opts.case_path))
            throw Error(fmt::format("--resume {}: no case.resolved.toml in the folder; is it a run folder?",
                                    a.resume_dir));
    } else {
        if (a.case_path.empty()) throw Error("simulate: give a CASE.toml (or --resume DIR)");
        opts.case_path = a.case_path;
        if (a.out_dir.empty() && !a.dry_run && a.export_dir.empty())
            throw Error("simulate: --out DIR is required (or --dry-run, --export-geometry DIR)");
    }
    const io::CaseSpec spec = io::load_case(opts.case_path, opts.overrides);
    if (!a.export_dir.empty()) return export_geometry(spec, a.export_dir, a.force);
    if (spec.mill) return run::run_mill_case(spec, opts);
    if (a.speed >= 0 || a.fill >= 0)
        throw Error("--speed and --fill apply only to mill cases (with a [mill] table)");
    return run::run_generic_case(spec, opts);
}

const RegisterCommand kRegister{
    "simulate", [](CLI::App& app) -> std::function<int()> {
        auto args = std::make_shared<SimulateArgs>();
        CLI::App* sub =
            app.add_subcommand("simulate", "Run a case file (generic DEM scene or mill condition)");
        sub->add_option("case", args->case_path, "Case file (TOML), see docs/case-format.md");
        sub->add_option("--out", args->out_dir, "Run folder to create (refused if it already holds a run)");
        sub->add_flag("--force", args->force, "Replace a run already in --out");
        sub->add_option("--threads", args->threads,
                        "OpenMP threads (default: the case's simulation.threads, "
                        "0 = all cores)")
            ->check(whole_number_from(0));
        sub->add_flag("--fixed-threads", args->fixed_threads,
                      "Use all --threads at every step (by default the engine measures and uses fewer when "
                      "that is faster, as on a core shared with another process; results are identical)");
        sub->add_option("--speed", args->speed,
                        "Mill speed, fraction of critical speed (operating.speed_frac), > 0; the paper's "
                        "study spans 0.55-0.95, and above 1 the charge centrifuges")
            ->check(positive_number());
        sub->add_option("--fill", args->fill,
                        "Mill fill level, fraction of the internal volume (operating.fill_frac), in (0, 1) "
                        "and within the load-mass table (Table 1: 0.25-0.45)")
            ->check(positive_number());
        sub->add_option("--set", args->sets, "Override any case value: KEY=VALUE (TOML value), repeatable");
        sub->add_flag("--dry-run", args->dry_run,
                      "Resolve the case and build the scene; run and write nothing");
        sub->add_flag("--json", args->json,
                      "With --dry-run: print the resolved condition as one JSON object");
        sub->add_flag("--quiet", args->quiet,
                      "No live progress line: a progress line a minute goes to log.txt (and stderr) instead");
        sub->add_option("--export-geometry", args->export_dir,
                        "Mill case: write the drum as one STL per group into this folder (to edit and give "
                        "back as mill.user_stl) and run nothing");
        sub->add_option("--resume", args->resume_dir,
                        "Continue the run in this folder from its last checkpoint");
        return [args] { return run_simulate(*args); };
    }};

} // namespace
} // namespace ms::cli
