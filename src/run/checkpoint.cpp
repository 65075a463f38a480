#include "run/checkpoint.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/build_info.hpp"
#include "common/error.hpp"
#include "io/file_util.hpp"
#include "run/binary_io.hpp"

namespace fs = std::filesystem;

namespace ms::run {
namespace {

constexpr std::uint64_t kTrailer = 0x3254504b432d534dull; // "MS-CKPT2": the file is complete
// the formats before the one container (mill and generic runs had their own)
constexpr const char* kOldFormats[] = {"millsense-mill-checkpoint 1", "millsense-generic-checkpoint 1"};

std::string hex(std::uint64_t v) {
    return fmt::format("{:016x}", v);
}

struct Header {
    std::string kind, version, physics, case_fp;
    double wall_s = 0;
};

/// The key-value lines after the format line, up to end_header (the stream
/// is left after it and fails when there is none).
Header read_header(std::istream& in) {
    Header h;
    std::string line;
    while (std::getline(in, line) && line != "end_header") {
        std::istringstream ls(line);
        std::string key;
        ls >> key;
        if (key == "kind")
            ls >> h.kind;
        else if (key == "millsense_version")
            ls >> h.version;
        else if (key == "physics")
            ls >> h.physics;
        else if (key == "case")
            ls >> h.case_fp;
        else if (key == "wall_s")
            ls >> h.wall_s;
    }
    return h;
}

} // namespace

std::string checkpoint_path(const std::string& run_dir) {
    return (fs::path(run_dir) / "checkpoint.bin").string();
}

std::uint64_t case_fingerprint(const io::CaseSpec& c) {
    io::CaseSpec copy = c;
    copy.source_path.clear();
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char ch : io::resolved_toml(copy))
        h = (h ^ ch) * 1099511628211ull;
    return h;
}

void write_checkpoint(const std::string& run_dir, const CheckpointIdentity& id, const dem::World& w,
                      const std::vector<Observer*>& observers) {
    std::ostringstream o(std::ios::binary);
    std::string names;
    for (const Observer* ob : observers) {
        if (!names.empty()) names += ',';
        names += ob->name();
    }
    // Text header first: `head checkpoint.bin` tells a user what the file is.
    o << kCheckpointFormat << "\nkind " << id.kind << "\nmillsense_version " << kMillsenseVersion
      << "\nphysics " << millsense_physics_digest() << "\ncase " << hex(id.case_fp) << "\ntime_s "
      << fmt::format("{}", w.time()) << "\nstep " << w.step_count() << "\nwall_s "
      << fmt::format("{}", id.wall_s) << "\nsections " << (names.empty() ? "-" : names) << "\nend_header\n";
    w.save_state(o);
    put<std::uint32_t>(o, static_cast<std::uint32_t>(observers.size()));
    for (const Observer* ob : observers) {
        std::ostringstream sec(std::ios::binary);
        ob->save(sec);
        const std::string name = ob->name(), bytes = sec.str();
        put<std::uint16_t>(o, static_cast<std::uint16_t>(name.size()));
        o.write(name.data(), static_cast<std::streamsize>(name.size()));
        put<std::uint64_t>(o, bytes.size());
        o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    put(o, kTrailer);
    io::write_file_atomic(checkpoint_path(run_dir), o.str());
}

double checkpoint_wall_s(const std::string& run_dir) {
    std::ifstream in(checkpoint_path(run_dir), std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || line != kCheckpointFormat) return 0;
    const double v = read_header(in).wall_s;
    return in && std::isfinite(v) && v > 0 ? v : 0;
}

namespace {

double read_any(const std::string& run_dir, const CheckpointIdentity& expect, dem::World& w, bool any_physics,
                const std::vector<Observer*>* observers) {
    const std::string path = checkpoint_path(run_dir);
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(fmt::format(
            "--resume {}: no checkpoint.bin: the run stopped before its first checkpoint (checkpoints are "
            "written every output.checkpoint_interval_wall_s of wall time, every "
            "output.checkpoint_interval_s of simulated time, and on Ctrl-C); start it again with --force",
            run_dir));
    std::string line;
    std::getline(in, line);
    for (const char* old : kOldFormats)
        if (line == old)
            throw Error(fmt::format(
                "{}: a checkpoint of the older format '{}' (before the one run driver); this millsense reads "
                "'{}' only. Finish the run with the millsense that started it (its version is on the "
                "file's second line), or start it again with --force",
                path, old, kCheckpointFormat));
    if (line != kCheckpointFormat)
        throw Error(fmt::format("{}: not a millsense checkpoint (first line '{}', expected '{}')", path,
                                line.substr(0, 60), kCheckpointFormat));
    const Header h = read_header(in);
    if (!in) throw Error(fmt::format("{}: the checkpoint is truncated (no end of header)", path));
    const std::string& version = h.version.empty() ? std::string("(unknown)") : h.version;
    if (h.version != kMillsenseVersion)
        throw Error(fmt::format(
            "{}: written by millsense {}, this is millsense {}: a run continues only with the version that "
            "started it (the continuation is bit for bit). Finish it with millsense {}, or start it again "
            "with --force",
            path, version, kMillsenseVersion, version));
    if (h.physics != millsense_physics_digest() && !any_physics)
        throw Error(fmt::format(
            "{}: written by a build whose engine computes other bits (physics digest {}, this build {}): "
            "the continuation would not be the run it claims to be. Finish it with that build, or start it "
            "again with --force",
            path, h.physics, millsense_physics_digest()));
    if (h.kind != expect.kind)
        throw Error(fmt::format("{}: a checkpoint of a {} run, and this case is a {} run", path, h.kind,
                                expect.kind));
    if (h.case_fp != hex(expect.case_fp) && !any_physics)
        throw Error(fmt::format(
            "{}: written for another case (case fingerprint {}, this case {}): case.resolved.toml was edited "
            "or the checkpoint was copied from another run. Restore the file, or start the run again with "
            "--force",
            path, h.case_fp, hex(expect.case_fp)));
    const std::string what = "the checkpoint is ";
    try {
        w.load_state(in);
    } catch (const Error& e) {
        throw Error(fmt::format("{}: {}", path, e.what()));
    }
    if (!observers) return 0;
    try {
        const auto n = get<std::uint32_t>(in);
        if (n != observers->size())
            throw Error(fmt::format("corrupt ({} observer sections, this run has {})", n, observers->size()));
        for (Observer* ob : *observers) {
            const auto len = get<std::uint16_t>(in);
            std::string name(len, '\0');
            if (!in.read(name.data(), len)) throw Error("truncated");
            if (name != ob->name())
                throw Error(fmt::format("corrupt (section '{}' where '{}' belongs)", name, ob->name()));
            const auto size = get<std::uint64_t>(in);
            if (size > (1ull << 36)) throw Error("corrupt (a section of " + std::to_string(size) + " bytes)");
            std::string bytes(size, '\0');
            if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) throw Error("truncated");
            std::istringstream sec(bytes, std::ios::binary);
            try {
                ob->restore(sec);
            } catch (const Error& e) {
                throw Error(fmt::format("{} (section '{}')", e.what(), name));
            }
            if (sec.peek() != std::char_traits<char>::eof())
                throw Error(fmt::format("corrupt (section '{}' has bytes this build does not read)", name));
        }
        if (get<std::uint64_t>(in) != kTrailer) throw Error("corrupt (bad trailer)");
    } catch (const Error& e) {
        throw Error(fmt::format("{}: {}{}", path, what, e.what()));
    }
    return std::isfinite(h.wall_s) && h.wall_s > 0 ? h.wall_s : 0;
}

} // namespace

double read_checkpoint(const std::string& run_dir, const CheckpointIdentity& expect, dem::World& w,
                       const std::vector<Observer*>& observers) {
    return read_any(run_dir, expect, w, false, &observers);
}

void read_checkpoint_world(const std::string& run_dir, const CheckpointIdentity& expect, dem::World& w,
                           bool any_physics) {
    read_any(run_dir, expect, w, any_physics, nullptr);
}

} // namespace ms::run
