#include "sensors/mill_checkpoint.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/error.hpp"
#include "io/file_util.hpp"

namespace fs = std::filesystem;

namespace ms::sensors {

namespace {

constexpr const char* kFormat = "millsense-mill-checkpoint 1";
constexpr std::uint64_t kTrailer = 0x444e452d4c4c494dull; // "MILL-END": the file is complete

/// The text lines after the format line, up to end_header (the stream is
/// left after it; it fails when end_header is missing).
struct CheckpointHeader {
    std::string version, case_fp;
    double wall_s = 0; // absent in older checkpoints: 0
};
CheckpointHeader read_header(std::istream& in) {
    CheckpointHeader h;
    std::string line;
    while (std::getline(in, line) && line != "end_header") {
        std::istringstream ls(line);
        std::string key;
        ls >> key;
        if (key == "millsense_version")
            ls >> h.version;
        else if (key == "case")
            ls >> h.case_fp;
        else if (key == "wall_s")
            ls >> h.wall_s;
    }
    return h;
}

template <class T> void put(std::ostream& o, const T& v) {
    o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
void put_vec(std::ostream& o, const std::vector<double>& v) {
    put<std::uint64_t>(o, v.size());
    o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
}
template <class T> void get(std::istream& i, T& v, const std::string& path) {
    if (!i.read(reinterpret_cast<char*>(&v), sizeof(T)))
        throw Error(fmt::format("{}: the checkpoint is truncated", path));
}
void get_vec(std::istream& i, std::vector<double>& v, const std::string& path) {
    std::uint64_t n = 0;
    get(i, n, path);
    if (n > (1ull << 32)) throw Error(fmt::format("{}: the checkpoint is corrupt (array size {})", path, n));
    v.resize(n);
    if (n && !i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(double))))
        throw Error(fmt::format("{}: the checkpoint is truncated", path));
}

std::string hex(std::uint64_t v) {
    return fmt::format("{:016x}", v);
}

} // namespace

std::string checkpoint_path(const std::string& run_dir) {
    return (fs::path(run_dir) / "checkpoint.bin").string();
}

void write_mill_checkpoint(const std::string& run_dir, std::uint64_t case_fp, const MillLoopState& s,
                           const dem::World& w) {
    std::ostringstream o(std::ios::binary);
    // Text header first: `head checkpoint.bin` tells a user what the file is.
    o << kFormat << "\nmillsense_version " << kMillsenseVersion << "\ncase " << hex(case_fp) << "\ntime_s "
      << fmt::format("{}", w.time()) << "\nstep " << w.step_count() << "\nsignal_rows " << s.signal_rows
      << "\nwall_s " << fmt::format("{}", s.wall_s) << "\nend_header\n";
    put(o, s.next_boundary_s);
    put(o, s.rev_torque_nms);
    put(o, s.rev_time_s);
    put<std::uint8_t>(o, s.in_window ? 1 : 0);
    put(o, s.window_start_s);
    put(o, s.window_end_s);
    put(o, s.signal_rows);
    for (const auto* v : {&s.recorder, &s.detector, &s.window, &s.front})
        put_vec(o, *v);
    w.save_state(o);
    put(o, kTrailer);
    io::write_file_atomic(checkpoint_path(run_dir), o.str());
}

double checkpoint_wall_s(const std::string& run_dir) {
    std::ifstream in(checkpoint_path(run_dir), std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || line != kFormat) return 0;
    const double v = read_header(in).wall_s;
    return in && std::isfinite(v) && v > 0 ? v : 0;
}

MillLoopState read_mill_checkpoint(const std::string& run_dir, std::uint64_t case_fp, dem::World& w) {
    const std::string path = checkpoint_path(run_dir);
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(fmt::format(
            "--resume {}: no checkpoint.bin: the run stopped before its first checkpoint (set "
            "output.checkpoint_interval_s or output.checkpoint_interval_wall_s, or stop runs with Ctrl-C, "
            "which writes one); start it again with --force",
            run_dir));
    std::string line;
    std::getline(in, line);
    if (line != kFormat)
        throw Error(fmt::format("{}: not a mill-run checkpoint of this format (first line '{}', expected "
                                "'{}'): it was written by another millsense version or for a generic scene",
                                path, line.substr(0, 60), kFormat));
    const CheckpointHeader h = read_header(in);
    const std::string &version = h.version, &fp = h.case_fp;
    const double wall_s = h.wall_s;
    if (!in) throw Error(fmt::format("{}: the checkpoint is truncated (no end of header)", path));
    if (version != kMillsenseVersion)
        throw Error(fmt::format(
            "{}: written by millsense {}, this is millsense {}: a run continues only with the version that "
            "started it (the continuation is bit for bit). Finish it with millsense {}, or start it again "
            "with --force",
            path, version.empty() ? "(unknown)" : version, kMillsenseVersion,
            version.empty() ? "(unknown)" : version));
    if (fp != hex(case_fp))
        throw Error(fmt::format(
            "{}: written for another case (case fingerprint {}, this case {}): case.resolved.toml was edited "
            "or the checkpoint was copied from another run. Restore the file, or start the run again with "
            "--force",
            path, fp, hex(case_fp)));
    MillLoopState s;
    s.wall_s = std::isfinite(wall_s) && wall_s > 0 ? wall_s : 0;
    get(in, s.next_boundary_s, path);
    get(in, s.rev_torque_nms, path);
    get(in, s.rev_time_s, path);
    std::uint8_t flag = 0;
    get(in, flag, path);
    s.in_window = flag != 0;
    get(in, s.window_start_s, path);
    get(in, s.window_end_s, path);
    get(in, s.signal_rows, path);
    for (auto* v : {&s.recorder, &s.detector, &s.window, &s.front})
        get_vec(in, *v, path);
    try {
        w.load_state(in);
    } catch (const Error& e) {
        throw Error(fmt::format("{}: {}", path, e.what()));
    }
    std::uint64_t trailer = 0;
    get(in, trailer, path);
    if (trailer != kTrailer) throw Error(fmt::format("{}: the checkpoint is corrupt (bad trailer)", path));
    return s;
}

} // namespace ms::sensors
