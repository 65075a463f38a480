// `millsense report DIR`: figures and an index page for a run or sweep
// folder; `millsense compare DIR...`: runs or sweeps side by side. The
// plotting is the Python 3 + matplotlib script src/report/millsense_report.py
// (docs/report.md, docs/compare.md); these commands only find the script and
// an interpreter, run it, and turn its failure into an error.
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>

#include <fmt/format.h>

#include "cli/command_registry.hpp"
#include "common/error.hpp"
#include "common/file_schema.hpp"

extern char** environ;

// Set by CMakeLists.txt: the script in the source tree (used when no copy sits
// next to the executable) and the Python found at configure time to have
// matplotlib and numpy (Debian's /usr/bin/python3 when another python3 comes
// first on PATH).
#ifndef MILLSENSE_REPORT_SCRIPT_SOURCE
#define MILLSENSE_REPORT_SCRIPT_SOURCE ""
#endif
#ifndef MILLSENSE_PYTHON_DEFAULT
#define MILLSENSE_PYTHON_DEFAULT "python3"
#endif

namespace {

namespace fs = std::filesystem;
constexpr const char* kScriptName = "millsense_report.py";

std::string env_or_empty(const char* name) {
    const char* v = std::getenv(name);
    return v ? std::string(v) : std::string();
}

fs::path executable_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path();
}

/// Explicit choice (--script, then MILLSENSE_REPORT_SCRIPT), else the copy in
/// the build folder, the installed copy, the source tree, in that order.
fs::path find_script(const std::string& option) {
    for (const auto& [given, what] :
         {std::pair{option, "--script"},
          std::pair{env_or_empty("MILLSENSE_REPORT_SCRIPT"), "MILLSENSE_REPORT_SCRIPT"}}) {
        if (given.empty()) continue;
        if (!fs::is_regular_file(given)) throw ms::Error(fmt::format("{} {}: no such file", what, given));
        return given;
    }
    std::vector<fs::path> places;
    if (const fs::path dir = executable_dir(); !dir.empty()) {
        places.push_back(dir / "report" / kScriptName);
        places.push_back(dir.parent_path() / "share" / "millsense" / "report" / kScriptName);
    }
    if (std::strlen(MILLSENSE_REPORT_SCRIPT_SOURCE) > 0) places.emplace_back(MILLSENSE_REPORT_SCRIPT_SOURCE);
    std::string looked;
    for (const auto& p : places) {
        if (fs::is_regular_file(p)) return p;
        looked += "\n  " + p.string();
    }
    throw ms::Error(fmt::format("report script {} not found; looked in:{}\n(set MILLSENSE_REPORT_SCRIPT "
                                "or pass --script)",
                                kScriptName, looked));
}

std::string find_python(const std::string& option) {
    if (!option.empty()) return option;
    if (std::string env = env_or_empty("MILLSENSE_PYTHON"); !env.empty()) return env;
    return MILLSENSE_PYTHON_DEFAULT;
}

/// Runs argv[0] (searched on PATH) with stdout/stderr shared with ours; its exit status.
int run_process(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // the report takes every file's column names from here (report_io.SCHEMA)
    ::setenv("MILLSENSE_SCHEMA_JSON", ms::schema::schema_json().dump().c_str(), 1);
    pid_t pid = 0;
    const int err = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
    if (err != 0)
        throw ms::Error(
            fmt::format("cannot start the report interpreter '{}': {} (install python3 with "
                        "python3-matplotlib and python3-numpy, or set MILLSENSE_PYTHON or --python)",
                        args[0], std::strerror(err)));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            throw ms::Error(fmt::format("waiting for the report script: {}", std::strerror(errno)));
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

/// --python and --script, shared by `report` and `compare`.
void add_script_options(CLI::App* sub, std::string& python, std::string& script) {
    sub->add_option("--python", python,
                    "Python 3 interpreter (default: $MILLSENSE_PYTHON, else " MILLSENSE_PYTHON_DEFAULT ")");
    sub->add_option("--script", script, "report script (default: found next to the executable)");
}

/// Runs the report script with `args` after it; a failure becomes ms::Error naming `what`.
void run_script(const std::string& python_option, const std::string& script_option,
                const std::vector<std::string>& args, const std::string& what) {
    const fs::path script = find_script(script_option);
    const std::string python = find_python(python_option);
    std::vector<std::string> argv{python, script.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const int code = run_process(argv);
    if (code != 0)
        throw ms::Error(
            fmt::format("{} failed: '{} {}' exited with status {}{}", what, python, script.string(), code,
                        code == 3 ? " (some figures failed, the rest and index.html were written; "
                                    "messages above)"
                                  : " (message above)"));
}

struct ReportArgs {
    std::string dir, out, kind = "auto", python, script;
};

ms::cli::RegisterCommand reg_report("report", [](CLI::App& app) {
    auto* sub =
        app.add_subcommand("report", "Figures (PNG 300 dpi + SVG) and DIR/report/index.html for a run "
                                     "folder (paper Figs. 11-13, 15, 21, 24), a sweep folder "
                                     "(Figs. 25a-f, 16a, 26) or an analyze-experiment folder (measured "
                                     "pulses, Fig. 23); needs Python 3 with matplotlib");
    auto a = std::make_shared<ReportArgs>();
    sub->add_option("DIR", a->dir,
                    "run folder (summary.json, analysis/), sweep folder (summary.csv, cases/) or "
                    "experiment analysis (experiment.json)")
        ->required()
        ->check(CLI::ExistingDirectory);
    sub->add_option("--out", a->out, "output folder (default DIR/report)");
    sub->add_option("--kind", a->kind, "folder kind")
        ->check(CLI::IsMember({"auto", "run", "sweep", "experiment"}))
        ->capture_default_str();
    add_script_options(sub, a->python, a->script);
    return std::function<int()>([a] {
        std::vector<std::string> args{a->dir, "--kind", a->kind};
        if (!a->out.empty()) args.insert(args.end(), {"--out", a->out});
        run_script(a->python, a->script, args, "report of " + a->dir);
        return 0;
    });
});

struct CompareArgs {
    std::vector<std::string> runs, labels;
    std::string out, python, script;
};

// `millsense compare`: the same script in its compare mode, `--compare` first (src/report/report_compare.py).
ms::cli::RegisterCommand reg_compare("compare", [](CLI::App& app) {
    auto* sub = app.add_subcommand(
        "compare",
        "Analysed runs, or sweeps condition by condition, side by side (a liner "
        "design against the baseline, or any change of a case): compare.csv, compare.json with the "
        "changes and their standard errors, figures and index.html; "
        "needs Python 3 with matplotlib (docs/compare.md)");
    auto a = std::make_shared<CompareArgs>();
    sub->add_option("DIR", a->runs,
                    "analysed run folders, or sweep folders compared condition by condition (the first is "
                    "the baseline)")
        ->required()
        ->expected(2, -1)
        ->check(CLI::ExistingDirectory);
    sub->add_option("--out", a->out, "output folder (new, empty, or an earlier comparison)")->required();
    sub->add_option("--label", a->labels, "name of each run, in order (default: the folder names)");
    add_script_options(sub, a->python, a->script);
    return std::function<int()>([a] {
        std::vector<std::string> args{"--compare"};
        args.insert(args.end(), a->runs.begin(), a->runs.end());
        args.insert(args.end(), {"--out", a->out});
        for (const auto& l : a->labels)
            args.insert(args.end(), {"--label", l});
        run_script(a->python, a->script, args, "comparison");
        return 0;
    });
});

} // namespace
