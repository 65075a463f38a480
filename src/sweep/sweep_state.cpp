#include "sweep/sweep_state.hpp"

#include <chrono>
#include <filesystem>

#include <fmt/format.h>
#include <unistd.h>

#include "common/build_info.hpp"
#include "common/error.hpp"
#include "io/file_util.hpp"

namespace fs = std::filesystem;

namespace ms::sweep {

std::string case_dir(const std::string& sweep_dir, const std::string& name) {
    return (fs::path(sweep_dir) / "cases" / name).string();
}
std::string done_path(const std::string& d, const std::string& n) {
    return case_dir(d, n) + "/DONE";
}
std::string failed_path(const std::string& d, const std::string& n) {
    return case_dir(d, n) + "/FAILED";
}
std::string case_log_path(const std::string& d, const std::string& n) {
    return case_dir(d, n) + "/sweep.log";
}
std::string manifest_path(const std::string& d) {
    return (fs::path(d) / "sweep.json").string();
}

bool case_done(const std::string& sweep_dir, const std::string& name) {
    return fs::is_regular_file(done_path(sweep_dir, name));
}

nlohmann::json manifest_json(const SweepSpec& s, const std::vector<SweepCase>& cases) {
    nlohmann::json m;
    m["format"] = "millsense sweep 1";
    m["base_case"] = s.base_case;
    m["base_case_fnv1a64"] = s.base_case_digest;
    m["set"] = s.sets;
    m["analyze_args"] = s.analyze_args;
    m["speed_frac"] = s.speeds_frac;
    m["fill_frac"] = s.fills_frac;
    auto& list = m["cases"] = nlohmann::json::array();
    for (const auto& c : cases)
        list.push_back(
            {{"index", c.index}, {"name", c.name}, {"speed_frac", c.speed_frac}, {"fill_frac", c.fill_frac}});
    return m;
}

void write_or_check_manifest(const std::string& sweep_dir, const nlohmann::json& manifest) {
    const std::string path = manifest_path(sweep_dir);
    if (fs::exists(path)) {
        const nlohmann::json old = read_manifest(sweep_dir);
        for (const char* key : {"base_case", "set", "analyze_args", "cases"})
            if (old.value(key, nlohmann::json()) != manifest[key])
                throw Error(fmt::format("{} describes a different sweep ({} differs): finished cases there "
                                        "belong to another study. Use another --out, or delete the folder",
                                        path, key));
        const std::string was = old.value("base_case_fnv1a64", "");
        if (!was.empty() && was != manifest.value("base_case_fnv1a64", ""))
            throw Error(fmt::format(
                "{}: the base case {} has changed since this sweep started (its digest was "
                "{}, is {}): finished cases there were run on the old file. Restore it, "
                "or use another --out",
                path, manifest.value("base_case", ""), was, manifest.value("base_case_fnv1a64", "")));
        if (was.empty()) // a manifest from before digests: record the file as it is now
            io::write_file_atomic(path, [&] {
                nlohmann::json m = old;
                m["base_case_fnv1a64"] = manifest["base_case_fnv1a64"];
                return m.dump(2) + "\n";
            }());
        return;
    }
    fs::create_directories(sweep_dir);
    io::write_file_atomic(path, manifest.dump(2) + "\n");
}

nlohmann::json read_manifest(const std::string& sweep_dir) {
    const std::string path = manifest_path(sweep_dir);
    if (!fs::exists(path))
        throw Error(
            fmt::format("{}: no sweep.json; is {} a sweep folder (millsense sweep --out)?", path, sweep_dir));
    try {
        nlohmann::json m = nlohmann::json::parse(io::read_file(path));
        if (!m.contains("cases") || !m["cases"].is_array()) throw Error("no case list");
        return m;
    } catch (const std::exception& e) {
        throw Error(fmt::format("{}: not a sweep manifest: {}", path, e.what()));
    }
}

std::vector<SweepCase> manifest_cases(const nlohmann::json& manifest) {
    std::vector<SweepCase> out;
    for (const auto& c : manifest.at("cases"))
        out.push_back({c.at("index").get<int>(), c.at("name").get<std::string>(),
                       c.at("speed_frac").get<double>(), c.at("fill_frac").get<double>()});
    return out;
}

void record_failure(const std::string& sweep_dir, const CaseFailure& f) {
    const nlohmann::json j{
        {"name", f.name}, {"step", f.step}, {"status", f.status}, {"log_tail", f.log_tail}};
    io::write_file_atomic(failed_path(sweep_dir, f.name), j.dump(2) + "\n");
}

CaseFailure read_failure(const std::string& sweep_dir, const std::string& name) {
    const std::string path = failed_path(sweep_dir, name);
    if (!fs::exists(path)) return {name, "", "", ""};
    try {
        const auto j = nlohmann::json::parse(io::read_file(path));
        return {name, j.value("step", "?"), j.value("status", ""), j.value("log_tail", "")};
    } catch (const std::exception& e) {
        return {name, "?", fmt::format("unreadable FAILED file: {}", e.what()), ""};
    }
}

void record_done(const std::string& sweep_dir, const SweepCase& c, double simulate_wall_s,
                 double analyze_wall_s) {
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    const nlohmann::json j{{"name", c.name},
                           {"speed_frac", c.speed_frac},
                           {"fill_frac", c.fill_frac},
                           {"simulate_wall_s", simulate_wall_s},
                           {"analyze_wall_s", analyze_wall_s},
                           {"host", host},
                           {"millsense", build_json()},
                           {"finished_unix_s", static_cast<long long>(now)}};
    io::write_file_atomic(done_path(sweep_dir, c.name), j.dump(2) + "\n");
}

/// The case's simulate finished: its summary.json says "completed". (It is
/// written last, atomically, after every other output of the run.)
bool simulation_completed(const std::string& cdir) {
    const fs::path p = fs::path(cdir) / "summary.json";
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) return false;
    try {
        const nlohmann::json j = nlohmann::json::parse(io::read_file(p.string()));
        return j.value("status", std::string()) == "completed";
    } catch (const std::exception&) {
        return false; // unreadable: not a finished run
    }
}

} // namespace ms::sweep
