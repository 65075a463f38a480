#include "io/csv_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <numeric>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/file_schema.hpp"
#include "io/file_util.hpp"

namespace ms::io {
namespace {

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) s.push_back(',');
        s.append(csv_field(v[i]));
    }
    return s;
}

void write_all(int fd, const std::string& data, const std::string& path) {
    std::size_t done = 0;
    while (done < data.size()) {
        const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw Error(fmt::format("{}: write failed: {}", path, std::strerror(errno)));
        done += static_cast<std::size_t>(n);
    }
}

} // namespace

std::string csv_field(const std::string& text) {
    std::string t = text;
    // a spreadsheet runs a cell that starts with one of these as a formula
    if (!t.empty() &&
        (t[0] == '=' || t[0] == '+' || t[0] == '-' || t[0] == '@' || t[0] == '\t' || t[0] == '\r'))
        t.insert(t.begin(), '\'');
    if (t.find_first_of(",\"\r\n") == std::string::npos) return t;
    std::string q = "\"";
    for (char ch : t) {
        if (ch == '"') q.push_back('"');
        q.push_back(ch);
    }
    q.push_back('"');
    return q;
}

CsvAppender::CsvAppender(std::string path, const std::vector<std::string>& comments,
                         const std::vector<std::string>& columns, Mode mode)
    : path_(std::move(path)), n_columns_(columns.size()) {
    if (mode == Mode::Append) {
        const std::string text = read_file(path_);
        const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
        const CsvTable existing = read_csv(path_);
        if (existing.columns != columns)
            throw Error(fmt::format("{}: cannot append, its columns differ from this run's", path_));
        if (::truncate(path_.c_str(), static_cast<off_t>(complete)) != 0)
            throw Error(fmt::format("{}: cannot truncate: {}", path_, std::strerror(errno)));
        fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    } else {
        fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    }
    if (fd_ < 0) throw Error(fmt::format("{}: cannot open for writing: {}", path_, std::strerror(errno)));
    if (mode == Mode::Create) {
        std::string header;
        for (const auto& c : comments)
            header += "# " + c + "\n";
        header += join(columns) + "\n";
        write_all(fd_, header, path_);
    }
}

CsvAppender::~CsvAppender() {
    try {
        flush();
    } catch (...) {
        // a destructor must not throw; the rows already on disk stay valid
    }
    if (fd_ >= 0) ::close(fd_);
}

void CsvAppender::row(std::span<const double> values) {
    if (values.size() != n_columns_)
        throw Error(fmt::format("{}: row has {} values, expected {}", path_, values.size(), n_columns_));
    char buf[32];
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (i) buffer_.push_back(',');
        // shortest round-trip text: a resumed run writes the same bytes
        const auto r = std::to_chars(buf, buf + sizeof buf, values[i]);
        buffer_.append(buf, r.ptr);
    }
    buffer_.push_back('\n');
    if (buffer_.size() > (1u << 20)) flush();
}

void CsvAppender::flush() {
    if (buffer_.empty() || fd_ < 0) return;
    write_all(fd_, buffer_, path_);
    buffer_.clear();
}

CsvTable read_csv(const std::string& path) {
    return ms::read_csv(path, kOwnCsv);
}

namespace {
void truncate_file(const std::string& path, std::size_t size) {
    if (::truncate(path.c_str(), static_cast<off_t>(size)) != 0)
        throw Error(fmt::format("{}: cannot truncate: {}", path, std::strerror(errno)));
}
} // namespace

// Both cuts go through parse_csv, so what they keep as rows is what
// read_csv reads as rows (comments, blank and CRLF lines alike).
void truncate_csv_rows(const std::string& path, std::uint64_t rows) {
    const std::string text = read_file(path);
    CsvOptions opt = kOwnCsv;
    opt.max_rows = rows;
    const CsvTable t = parse_csv(text, path, opt);
    if (t.rows() < rows)
        throw Error(
            fmt::format("{}: {} complete rows, the checkpoint was taken after {}: the file was changed "
                        "or cut; start the run again with --force",
                        path, t.rows(), rows));
    truncate_file(path, end_of_line(text, rows == 0 ? t.header_line : t.row_line.back()));
}

std::size_t truncate_csv_after(const std::string& path, double t_max) {
    const std::string text = read_file(path);
    const CsvTable t = parse_csv(text, path, kOwnCsv);
    std::size_t kept = 0;
    while (kept < t.rows() && !t.data.empty() && t.data[0][kept] <= t_max)
        ++kept;
    truncate_file(path, end_of_line(text, kept == 0 ? t.header_line : t.row_line[kept - 1]));
    return kept;
}

void write_particles_csv(const std::string& path, const dem::Particles& p,
                         const dem::MaterialTable& materials, double time_s) {
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    std::string out = fmt::format("# particle states at t = {} s; world frame; force = total force on the "
                                  "particle (contacts and gravity), N\n",
                                  time_s);
    out +=
        "id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,fx_N,fy_N,fz_N,radius_m,material\n";
    for (std::size_t k : order) {
        const Vec3 &x = p.pos[k], &v = p.vel[k], &w = p.omega[k], &f = p.force[k];
        fmt::format_to(
            std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.id[k], x.x, x.y, x.z,
            v.x, v.y, v.z, w.x, w.y, w.z, f.x, f.y, f.z, p.radius[k],
            csv_field(p.material[k] < materials.size() ? materials[p.material[k]].name : std::string("?")));
    }
    write_file_atomic(path, out);
}

std::vector<std::string> group_columns(const std::vector<dem::WallGroup>& groups) {
    std::vector<std::string> names;
    for (const auto& g : groups)
        names.push_back(g.name);
    return schema::groups_columns(names);
}

std::vector<std::string> group_comments(const dem::EngineSettings& s) {
    const Vec3 &p = s.torque_axis_point, &d = s.torque_axis_dir;
    return {"wall-group loads: force exerted by the particles on the wall, N, world frame (the case file's "
            "x, y, z)",
            fmt::format(
                "torque_axis: torque of that force about the axis through ({}, {}, {}) m along ({}, {}, {}), "
                "N m",
                p.x, p.y, p.z, d.x, d.y, d.z),
            "each row: mean over the steps since the previous row, ending at t_s"};
}

} // namespace ms::io
