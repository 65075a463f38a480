#include "dem/stl.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::dem {

static_assert(std::endian::native == std::endian::little, "binary STL is little-endian; add byte swapping");

namespace {

constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kBinaryPrefix = 84; // header + triangle count
constexpr std::size_t kBinaryRecord = 50; // normal, 3 vertices (12 floats) + 2-byte attribute

std::string read_file(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status))
        throw input_error(path, 0, "", "cannot open STL file: no such file");
    if (!std::filesystem::is_regular_file(status))
        throw input_error(path, 0, "", "STL path is not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw input_error(path, 0, "", "cannot open STL file for reading");
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw input_error(path, 0, "", "error while reading STL file");
    return data;
}

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const char x = a[i] >= 'A' && a[i] <= 'Z' ? static_cast<char>(a[i] - 'A' + 'a') : a[i];
        if (x != b[i]) return false;
    }
    return true;
}

bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

bool starts_with_solid(const std::string& data) {
    std::size_t i = 0;
    while (i < data.size() && is_space(data[i]))
        ++i;
    return data.size() - i >= 5 && iequals(std::string_view(data).substr(i, 5), "solid");
}

bool looks_binary(const std::string& data) {
    const std::size_t n = std::min<std::size_t>(data.size(), 512);
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = static_cast<unsigned char>(data[i]);
        if (c == 0 || c > 127) return true;
    }
    return false;
}

std::string trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && (is_space(s[b]) || s[b] == '\0'))
        ++b;
    while (e > b && (is_space(s[e - 1]) || s[e - 1] == '\0'))
        --e;
    return std::string(s.substr(b, e - b));
}

// Twice the area must exceed 1e-10 longest-edge^2: a triangle thinner than
// that (collinear or repeated vertices, up to rounding) has no usable normal.
bool degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
    const double twice_area = norm(cross(b - a, c - a));
    const double longest2 = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
    return !(twice_area > 1e-10 * longest2);
}

struct Collector {
    TriangleMesh mesh;
    GroupId group;
    double scale;
    StlReadInfo info;
    std::string path;

    // line: ASCII facet line (0 for binary, where `where` names the triangle).
    void add(const Vec3& a, const Vec3& b, const Vec3& c, const std::string& where, long line) {
        ++info.triangles_in_file;
        const Vec3 sa = a * scale, sb = b * scale, sc = c * scale;
        // Finite coordinates times a finite scale can overflow; without this
        // check the triangle would be dropped as degenerate, hiding the cause.
        for (const Vec3* v : {&a, &b, &c}) {
            const Vec3 sv = *v * scale;
            if (!std::isfinite(sv.x) || !std::isfinite(sv.y) || !std::isfinite(sv.z))
                throw input_error(path, line, "",
                                  fmt::format("STL {}vertex ({}, {}, {}) times scale {} is not finite",
                                              line > 0 ? "" : where + ": ", v->x, v->y, v->z, scale));
        }
        if (degenerate(sa, sb, sc)) {
            if (info.degenerate_dropped++ == 0) info.first_degenerate = where;
            return;
        }
        mesh.add_triangle(sa, sb, sc, group);
    }
};

void read_binary(const std::string& path, const std::string& data, Collector& col) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + kHeaderBytes, 4);
    col.info.binary = true;
    col.info.solid_name = trim(std::string_view(data).substr(0, kHeaderBytes));
    col.mesh.vertices.reserve(3 * std::size_t{n});
    col.mesh.triangles.reserve(n);
    col.mesh.triangle_group.reserve(n);
    for (std::uint32_t t = 0; t < n; ++t) {
        float f[12];
        std::memcpy(f, data.data() + kBinaryPrefix + kBinaryRecord * t, sizeof f);
        Vec3 v[3];
        for (int k = 0; k < 3; ++k) {
            const float* c = f + 3 + 3 * k; // f[0..2] is the stored normal, ignored: winding decides
            if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
                throw input_error(
                    path, 0, "",
                    fmt::format("binary STL triangle {} of {}: vertex {} is not finite ({}, {}, {})", t + 1,
                                n, k + 1, c[0], c[1], c[2]));
            v[k] = Vec3{c[0], c[1], c[2]};
        }
        col.add(v[0], v[1], v[2], fmt::format("triangle {}", t + 1), 0);
    }
}

// Whitespace-separated tokens with the line each starts on.
class Tokens {
  public:
    explicit Tokens(const std::string& s) : s_(s) {}
    std::string_view next() {
        while (pos_ < s_.size() && is_space(s_[pos_])) {
            if (s_[pos_] == '\n') ++line_;
            ++pos_;
        }
        const std::size_t b = pos_;
        while (pos_ < s_.size() && !is_space(s_[pos_]))
            ++pos_;
        if (pos_ > b) token_line_ = line_; // at end of file, stay on the last token's line
        return std::string_view(s_).substr(b, pos_ - b);
    }
    /// The rest of the current line (a solid's name), trimmed.
    std::string rest_of_line() {
        const std::size_t b = pos_;
        while (pos_ < s_.size() && s_[pos_] != '\n')
            ++pos_;
        return trim(std::string_view(s_).substr(b, pos_ - b));
    }
    /// Line of the last token returned.
    long line() const { return token_line_; }

  private:
    const std::string& s_;
    std::size_t pos_ = 0;
    long line_ = 1, token_line_ = 1;
};

class AsciiParser {
  public:
    AsciiParser(const std::string& path, const std::string& data, Collector& col)
        : path_(path), data_(data), tok_(data), col_(col) {}

    void parse() {
        expect("solid");
        col_.info.solid_name = tok_.rest_of_line();
        for (;;) {
            const std::string_view t = tok_.next();
            if (t.empty()) fail("unexpected end of file: missing 'endsolid'");
            if (iequals(t, "endsolid")) {
                tok_.rest_of_line();
                const std::string_view after = tok_.next();
                if (after.empty()) return;
                if (!iequals(after, "solid"))
                    fail(fmt::format("expected 'solid' or end of file after 'endsolid', found '{}'", after));
                tok_.rest_of_line(); // several solids in one file: all get the same group
                continue;
            }
            if (!iequals(t, "facet")) fail(fmt::format("expected 'facet' or 'endsolid', found '{}'", t));
            const long facet_line = tok_.line();
            expect("normal");
            for (int k = 0; k < 3; ++k)
                number("facet normal component");
            expect("outer");
            expect("loop");
            Vec3 v[3];
            for (auto& vk : v) {
                expect("vertex");
                const double x = coordinate(), y = coordinate(), z = coordinate();
                vk = Vec3{x, y, z};
            }
            expect("endloop");
            expect("endfacet");
            col_.add(v[0], v[1], v[2], fmt::format("line {}", facet_line), facet_line);
        }
    }

  private:
    [[noreturn]] void fail(const std::string& msg) const {
        std::string m = "ASCII STL: " + msg;
        if (data_.size() >= kBinaryPrefix && looks_binary(data_)) {
            std::uint32_t n = 0;
            std::memcpy(&n, data_.data() + kHeaderBytes, 4);
            m += fmt::format(
                " (the file looks binary but its size {} bytes is not 84 + 50 x {} = {}: truncated?)",
                data_.size(), n, kBinaryPrefix + kBinaryRecord * std::uint64_t{n});
        }
        throw input_error(path_, tok_.line(), "", m);
    }

    void expect(std::string_view word) {
        const std::string_view t = tok_.next();
        if (t.empty()) fail(fmt::format("unexpected end of file, expected '{}'", word));
        if (!iequals(t, word)) fail(fmt::format("expected '{}', found '{}'", word, t));
    }

    double number(std::string_view what) {
        std::string_view t = tok_.next();
        if (t.empty()) fail(fmt::format("unexpected end of file, expected a {}", what));
        const std::string_view shown = t;
        if (t.front() == '+') t.remove_prefix(1); // from_chars does not take a leading '+'
        double v = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec == std::errc::result_out_of_range) fail(fmt::format("{} '{}' is out of range", what, shown));
        if (ec != std::errc() || end != t.data() + t.size())
            fail(fmt::format("expected a {}, found '{}'", what, shown));
        return v;
    }

    double coordinate() {
        const double v = number("vertex coordinate");
        if (!std::isfinite(v)) fail(fmt::format("vertex coordinate {} is not finite", v));
        return v;
    }

    const std::string& path_;
    const std::string& data_;
    Tokens tok_;
    Collector& col_;
};

} // namespace

TriangleMesh read_stl(const std::string& path, GroupId group, double scale) {
    return read_stl(path, group, scale, nullptr);
}

TriangleMesh read_stl(const std::string& path, GroupId group, double scale, StlReadInfo* info) {
    if (!(scale > 0) || !std::isfinite(scale))
        throw input_error(path, 0, "", fmt::format("STL scale must be positive and finite, got {}", scale));
    const std::string data = read_file(path);
    if (data.empty()) throw input_error(path, 0, "", "STL file is empty");

    Collector col{TriangleMesh{}, group, scale, StlReadInfo{}, path};
    std::uint64_t declared = 0;
    if (data.size() >= kBinaryPrefix) {
        std::uint32_t n = 0;
        std::memcpy(&n, data.data() + kHeaderBytes, 4);
        declared = n;
    }
    const std::uint64_t expected = kBinaryPrefix + kBinaryRecord * declared;
    if (data.size() >= kBinaryPrefix && data.size() == expected) {
        read_binary(path, data, col);
    } else if (starts_with_solid(data)) {
        AsciiParser(path, data, col).parse();
    } else if (data.size() < kBinaryPrefix) {
        throw input_error(
            path, 0, "",
            fmt::format("not an STL file: {} bytes is too short for binary STL (84-byte minimum) "
                        "and the text does not start with 'solid'",
                        data.size()));
    } else {
        throw input_error(
            path, 0, "",
            fmt::format("{} binary STL: the header declares {} triangles ({} bytes) but the file "
                        "has {} bytes",
                        data.size() < expected ? "truncated" : "corrupt", declared, expected, data.size()));
    }

    if (col.info.triangles_in_file == 0) throw input_error(path, 0, "", "STL file contains no triangles");
    if (col.mesh.n_triangles() == 0)
        throw input_error(path, 0, "",
                          fmt::format("all {} triangles of the STL file are degenerate (zero area)",
                                      col.info.triangles_in_file));
    if (info) *info = col.info;
    return std::move(col.mesh);
}

namespace {

template <class Fn>
void for_kept(const TriangleMesh& mesh, bool (*keep)(GroupId, const void*), const void* ctx, Fn&& fn) {
    for (std::size_t t = 0; t < mesh.n_triangles(); ++t) {
        if (keep && !keep(mesh.triangle_group[t], ctx)) continue;
        const auto& tri = mesh.triangles[t];
        fn(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    }
}

void write_all(const std::string& path, const char* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(fmt::format("{}: cannot open for writing", path));
    out.write(data, static_cast<std::streamsize>(size));
    out.close();
    if (!out) throw Error(fmt::format("{}: error while writing", path));
}

std::string one_line(const std::string& s) {
    std::string r = s;
    for (char& c : r)
        if (c == '\n' || c == '\r') c = ' ';
    return r;
}

} // namespace

void write_stl_binary(const std::string& path, const TriangleMesh& mesh, const std::string& solid_name,
                      bool (*keep)(GroupId, const void*), const void* ctx) {
    std::uint64_t count = 0;
    for_kept(mesh, keep, ctx, [&](const Vec3&, const Vec3&, const Vec3&) { ++count; });
    if (count > UINT32_MAX) throw Error(fmt::format("{}: too many triangles for binary STL", path));

    std::string buf(kBinaryPrefix + kBinaryRecord * count, '\0');
    // The header must not start with "solid", or other tools take it for ASCII.
    const std::string header = one_line("millsense binary STL: " + solid_name).substr(0, kHeaderBytes);
    std::memcpy(buf.data(), header.data(), header.size());
    const auto n32 = static_cast<std::uint32_t>(count);
    std::memcpy(buf.data() + kHeaderBytes, &n32, 4);

    std::size_t at = kBinaryPrefix;
    for_kept(mesh, keep, ctx, [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        const Vec3 n = normalized(cross(b - a, c - a));
        const float f[12] = {float(n.x), float(n.y), float(n.z), float(a.x), float(a.y), float(a.z),
                             float(b.x), float(b.y), float(b.z), float(c.x), float(c.y), float(c.z)};
        std::memcpy(buf.data() + at, f, sizeof f);
        at += kBinaryRecord; // attribute bytes stay zero
    });
    write_all(path, buf.data(), buf.size());
}

void write_stl_ascii(const std::string& path, const TriangleMesh& mesh, const std::string& solid_name,
                     bool (*keep)(GroupId, const void*), const void* ctx) {
    const std::string name = one_line(solid_name);
    fmt::memory_buffer buf;
    fmt::format_to(std::back_inserter(buf), "solid {}\n", name);
    for_kept(mesh, keep, ctx, [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        const Vec3 n = normalized(cross(b - a, c - a));
        fmt::format_to(std::back_inserter(buf), "  facet normal {} {} {}\n    outer loop\n", n.x, n.y, n.z);
        for (const Vec3* v : {&a, &b, &c})
            fmt::format_to(std::back_inserter(buf), "      vertex {} {} {}\n", v->x, v->y, v->z);
        fmt::format_to(std::back_inserter(buf), "    endloop\n  endfacet\n");
    });
    fmt::format_to(std::back_inserter(buf), "endsolid {}\n", name);
    write_all(path, buf.data(), buf.size());
}

} // namespace ms::dem
