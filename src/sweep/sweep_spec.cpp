#include "sweep/sweep_spec.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "common/error.hpp"
#include "io/file_util.hpp"
#include "io/toml_reader.hpp"

namespace fs = std::filesystem;

namespace ms::sweep {
namespace {

double round_grid(double v) {
    return std::round(v * 1e9) / 1e9;
}

/// A grid axis: an array of numbers or a { from, to, step } table.
std::vector<double> read_axis(const io::TomlReader& r, std::string_view key, std::vector<double> fallback) {
    if (!r.has(key)) return fallback;
    if (const auto* t = r.table().get(key)->as_table()) {
        const io::TomlReader sub(*t, r.file(), r.full_key(key));
        for (const auto& [k, v] : *t)
            if (k.str() != "from" && k.str() != "to" && k.str() != "step")
                sub.fail(k.str(), "unknown key (a range has from, to and step)");
        const double from = sub.number("from"), to = sub.number("to"), step = sub.number("step");
        if (!(step > 0)) sub.fail("step", "must be > 0");
        if (to < from) sub.fail("to", fmt::format("must be >= from ({})", from));
        if ((to - from) / step > 10000) sub.fail("step", "gives more than 10000 values");
        return grid_range(from, to, step);
    }
    std::vector<double> v = r.numbers(key, {});
    if (v.empty()) r.fail(key, "needs at least one value");
    for (double& x : v)
        x = round_grid(x);
    return v;
}

/// `conditions = [[0.55, 0.30], [0.95, 0.45]]`: (speed, fill) pairs.
std::vector<std::array<double, 2>> read_conditions(const io::TomlReader& r, std::string_view key) {
    const toml::array* list = r.table().get(key)->as_array();
    if (!list || list->empty()) r.fail(key, "expected a non-empty list of [speed_frac, fill_frac] pairs");
    std::vector<std::array<double, 2>> out;
    for (const auto& e : *list) {
        const toml::array* pair = e.as_array();
        const auto v = pair && pair->size() == 2 ? (*pair)[0].value<double>() : std::nullopt;
        const auto j = pair && pair->size() == 2 ? (*pair)[1].value<double>() : std::nullopt;
        if (!v || !j)
            r.fail(key, fmt::format("element {} is not a [speed_frac, fill_frac] pair of numbers",
                                    out.size() + 1));
        out.push_back({round_grid(*v), round_grid(*j)});
    }
    return out;
}

std::string percent_text(double frac) {
    std::string s = fmt::format("{:.3f}", 100 * frac);
    while (s.back() == '0')
        s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
}

} // namespace

std::vector<double> table1_speeds_frac() {
    return grid_range(0.55, 0.95, 0.05);
}
std::vector<double> table1_fills_frac() {
    return grid_range(0.25, 0.45, 0.025);
}

std::vector<double> grid_range(double from, double to, double step) {
    std::vector<double> v;
    const auto n = static_cast<long>(std::floor((to - from) / step + 1e-3));
    for (long i = 0; i <= n; ++i)
        v.push_back(round_grid(from + static_cast<double>(i) * step));
    return v;
}

SweepSpec load_sweep(const std::string& path) {
    return parse_sweep(io::read_file(path), path);
}

SweepSpec parse_sweep(const std::string& toml_text, const std::string& path) {
    toml::table root;
    try {
        root = toml::parse(toml_text, path);
    } catch (const toml::parse_error& e) {
        throw input_error(path, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
    }
    for (const auto& [k, v] : root)
        if (k.str() != "sweep")
            throw input_error(path, static_cast<long>(v.source().begin.line), std::string(k.str()),
                              "unknown table (a sweep file has one table, [sweep])");
    const auto* table = root["sweep"].as_table();
    if (!table) throw input_error(path, 0, "sweep", "missing [sweep] table");
    const io::TomlReader r(*table, path, "sweep");
    const std::vector<std::string> known{"base_case", "speed_frac",   "fill_frac", "conditions",
                                         "set",       "analyze_args", "order"};
    for (const auto& [k, v] : *table)
        if (std::find(known.begin(), known.end(), k.str()) == known.end()) {
            const std::string near = io::closest_match(k.str(), known);
            r.fail(k.str(),
                   near.empty() ? "unknown key" : fmt::format("unknown key (did you mean '{}'?)", near));
        }

    SweepSpec s;
    s.source_path = path;
    const fs::path dir = fs::absolute(fs::path(path)).parent_path();
    const std::string base = r.string("base_case");
    s.base_case = fs::weakly_canonical(dir / base).string();
    if (!fs::is_regular_file(s.base_case))
        r.fail("base_case",
               fmt::format("no such file: {} (paths are relative to the sweep file)", s.base_case));
    s.base_case_digest = file_digest(s.base_case);
    if (r.has("conditions")) {
        for (const char* axis : {"speed_frac", "fill_frac"})
            if (r.has(axis))
                r.fail(axis,
                       "give either `conditions` (a list of [speed, fill] pairs) or the grid axes, not both");
        s.conditions = read_conditions(r, "conditions");
        std::set<double> speeds, fills;
        for (const auto& [v, j] : s.conditions) {
            speeds.insert(v);
            fills.insert(j);
        }
        s.speeds_frac.assign(speeds.begin(), speeds.end());
        s.fills_frac.assign(fills.begin(), fills.end());
    } else {
        s.speeds_frac = read_axis(r, "speed_frac", table1_speeds_frac());
        s.fills_frac = read_axis(r, "fill_frac", table1_fills_frac());
    }
    for (double v : s.speeds_frac)
        if (!(v > 0 && v < 2))
            r.fail("speed_frac", fmt::format("{} is not a fraction of critical speed in (0, 2)", v));
    for (double v : s.fills_frac)
        if (!(v > 0 && v < 1)) r.fail("fill_frac", fmt::format("{} is not a fill fraction in (0, 1)", v));
    s.sets = r.strings("set", {});
    for (const auto& kv : s.sets) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) r.fail("set", fmt::format("'{}': expected KEY=VALUE", kv));
        const std::string key = kv.substr(0, eq);
        if (key == "operating.speed_frac" || key == "operating.fill_frac")
            r.fail("set", fmt::format("'{}': the grid sets {}; use speed_frac / fill_frac", kv, key));
    }
    s.analyze_args = r.strings("analyze_args", {});
    s.order = r.string("order", "grid");
    if (s.order != "grid" && s.order != "coarse_first")
        r.fail("order", fmt::format("'{}': expected \"grid\" or \"coarse_first\"", s.order));
    if (s.order == "coarse_first" && !s.conditions.empty())
        r.fail("order", "\"coarse_first\" refines a grid; a `conditions` list runs in its own order");
    std::set<std::string> names;
    for (const auto& c : sweep_cases(s))
        if (!names.insert(c.name).second)
            r.fail(s.conditions.empty() ? "speed_frac" : "conditions",
                   fmt::format("two conditions share the case name {} (duplicate values?)", c.name));
    return s;
}

std::string case_name(double speed_frac, double fill_frac) {
    return fmt::format("c{}-j{}", percent_text(speed_frac), percent_text(fill_frac));
}

std::vector<SweepCase> sweep_cases(const SweepSpec& s) {
    std::vector<SweepCase> out;
    if (!s.conditions.empty()) {
        for (const auto& [v, j] : s.conditions)
            out.push_back({static_cast<int>(out.size()), case_name(v, j), v, j});
        return out;
    }
    for (double v : s.speeds_frac)
        for (double j : s.fills_frac)
            out.push_back({static_cast<int>(out.size()), case_name(v, j), v, j});
    return out;
}

std::string file_digest(const std::string& path) {
    std::uint64_t h = 14695981039346656037ull;
    for (const unsigned char ch : io::read_file(path)) {
        h ^= ch;
        h *= 1099511628211ull;
    }
    return fmt::format("{:016x}", h);
}

std::vector<int> bisection_levels(int n) {
    std::vector<int> level(static_cast<std::size_t>(std::max(n, 0)), 0);
    // breadth-first bisection of [0, n-1]: each interval's midpoint gets the
    // interval's depth + 1
    struct Span {
        int a, b, depth;
    };
    std::vector<Span> spans{{0, n - 1, 0}}, next;
    while (!spans.empty()) {
        next.clear();
        for (const Span& sp : spans) {
            if (sp.b - sp.a < 2) continue;
            const int mid = (sp.a + sp.b) / 2;
            level[static_cast<std::size_t>(mid)] = sp.depth + 1;
            next.push_back({sp.a, mid, sp.depth + 1});
            next.push_back({mid, sp.b, sp.depth + 1});
        }
        spans.swap(next);
    }
    return level;
}

std::vector<SweepCase> run_order(const SweepSpec& s, std::vector<SweepCase> cases) {
    if (s.order != "coarse_first") return cases;
    const int n_fills = static_cast<int>(s.fills_frac.size());
    const std::vector<int> ls = bisection_levels(static_cast<int>(s.speeds_frac.size())),
                           lf = bisection_levels(n_fills);
    // The paper's figures are curves against speed, one per fill: within a
    // refinement level, the speed axis of the fills already run is refined
    // before new fills start (coarser fills first, then coarser speeds).
    const auto key = [&](const SweepCase& c) {
        const int l_speed = ls[static_cast<std::size_t>(c.index / n_fills)],
                  l_fill = lf[static_cast<std::size_t>(c.index % n_fills)];
        return std::array<int, 4>{std::max(l_speed, l_fill), l_fill, l_speed, c.index};
    };
    std::sort(cases.begin(), cases.end(),
              [&](const SweepCase& x, const SweepCase& y) { return key(x) < key(y); });
    return cases;
}

Shard parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    Shard s;
    try {
        if (slash == std::string::npos) throw std::invalid_argument("no slash");
        std::size_t used = 0;
        s.index = std::stoi(text.substr(0, slash), &used);
        if (used != slash) throw std::invalid_argument("trailing");
        const std::string n = text.substr(slash + 1);
        s.count = std::stoi(n, &used);
        if (used != n.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
        throw Error(fmt::format("--shard '{}': expected i/n, e.g. --shard 0/4 (Slurm: "
                                "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)",
                                text));
    }
    if (s.count < 1 || s.index < 0 || s.index >= s.count)
        throw Error(fmt::format("--shard {}: need 0 <= i < n", text));
    return s;
}

io::CaseSpec load_sweep_case(const SweepSpec& s, const SweepCase& c) {
    std::vector<io::Override> o{io::speed_override(c.speed_frac), io::fill_override(c.fill_frac)};
    for (const auto& kv : s.sets) {
        const auto eq = kv.find('=');
        o.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    return io::load_case(s.base_case, o);
}

} // namespace ms::sweep
