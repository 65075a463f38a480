// `millsense sweep SWEEP.toml --out DIR` and `millsense sweep-merge DIR`
// (issue 5): the work is in ms_sweep, this file only wires options.
#include <memory>
#include <string>

#include "cli/command_registry.hpp"
#include "cli/number_checks.hpp"
#include "common/error.hpp"
#include "sweep/sweep_runner.hpp"

namespace {

ms::cli::RegisterCommand reg_sweep("sweep", [](CLI::App& app) {
    auto* sub = app.add_subcommand(
        "sweep", "Run simulate + analyze over a grid of operating conditions (default: paper Table 1), "
                 "resumable; under mpirun the ranks share the cases. See docs/sweep.md");
    auto opt = std::make_shared<ms::sweep::SweepOptions>();
    auto shard = std::make_shared<std::string>();
    sub->add_option("SWEEP", opt->sweep_file, "sweep file (TOML): base case and grid");
    sub->add_option("--out", opt->out_dir, "sweep folder (created; a folder of the same sweep is resumed)")
        ->required();
    sub->add_option("--jobs", opt->jobs, "cases run side by side (default: one per core)")
        ->check(ms::cli::whole_number_from(1));
    sub->add_option("--threads", opt->threads, "OpenMP threads of each case (default: cores / jobs)")
        ->check(ms::cli::whole_number_from(1));
    sub->add_option("--shard", *shard,
                    "run only the cases with index % n == i, as i/n (Slurm array: "
                    "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT); then `millsense sweep-merge DIR`");
    sub->add_option("--skip-collected", opt->skip_collected,
                    "do not run the conditions of DIR/summary.csv (a collected study: a study continued "
                    "on a machine without its runs; then scripts/collect-study.sh adds the new ones)");
    sub->add_flag("--merge-only", opt->merge_only,
                  "only build DIR/summary.{csv,json} from the finished cases");
    sub->add_flag("--dry-run", opt->dry_run, "list this process's cases and their state; run nothing");
    sub->add_flag("--reanalyze", opt->reanalyze,
                  "analyse every finished case again (after a change of the analysis), then merge; "
                  "the simulations are kept");
    return std::function<int()>([opt, shard] {
        if (!shard->empty()) opt->shard = ms::sweep::parse_shard(*shard);
        if (!opt->merge_only && opt->sweep_file.empty())
            throw ms::Error(
                "sweep: give a sweep file, e.g. millsense sweep cases/quick-sweep.toml --out runs/qs");
        return ms::sweep::run_sweep(*opt);
    });
});

ms::cli::RegisterCommand reg_merge("sweep-merge", [](CLI::App& app) {
    auto* sub =
        app.add_subcommand("sweep-merge", "Build DIR/summary.{csv,json} from every finished case of a "
                                          "sweep folder (after shards or an interrupted sweep)");
    auto dir = std::make_shared<std::string>();
    sub->add_option("DIR", *dir, "sweep folder (holds sweep.json)")->required();
    return std::function<int()>([dir] { return ms::sweep::merge_sweep(*dir); });
});

} // namespace
