#include "common/csv_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/error.hpp"

namespace ms {
namespace {

std::string_view trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r'))
        ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r'))
        --e;
    return s.substr(b, e - b);
}

std::vector<std::string_view> split_commas(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    for (std::size_t i = 0; i <= line.size(); ++i) {
        if (i == line.size() || line[i] == ',') {
            out.push_back(line.substr(start, i - start));
            start = i + 1;
        }
    }
    return out;
}

// One numeric field; false when it is not a number (the caller names the column).
bool parse_number(std::string_view field, double& value, bool empty_is_nan) {
    if ((empty_is_nan && field.empty()) || field == "nan" || field == "NaN" || field == "NAN" ||
        field == "-nan") {
        value = std::numeric_limits<double>::quiet_NaN();
        return true;
    }
    if (field.empty()) return false;
    const char* begin = field.data();
    const char* end = begin + field.size();
    if (*begin == '+') ++begin; // from_chars rejects a leading '+'
    auto [ptr, ec] = std::from_chars(begin, end, value);
    return ec == std::errc() && ptr == end;
}

} // namespace

std::vector<double> CsvTable::row(std::size_t i) const {
    std::vector<double> r(data.size());
    for (std::size_t c = 0; c < data.size(); ++c)
        r[c] = data[c].at(i);
    return r;
}

bool CsvTable::has(const std::string& name) const {
    for (const auto& c : columns)
        if (c == name) return true;
    return false;
}

std::size_t CsvTable::index(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i] == name) return i;
    throw input_error(source, 0, name, "required column is missing");
}

const std::vector<double>& CsvTable::col(const std::string& name) const {
    return data[index(name)];
}

double CsvTable::meta_number(const std::string& key, double fallback) const {
    auto it = meta.find(key);
    if (it == meta.end()) return fallback;
    double v = 0;
    if (!parse_number(trim(it->second), v, false) || !std::isfinite(v))
        throw input_error(source, 0, key,
                          fmt::format("header value '{}' is not a finite number", it->second));
    return v;
}

CsvTable parse_csv(std::string_view text, const std::string& source, const CsvOptions& opt) {
    CsvTable t;
    t.source = source;
    long line_no = 0;
    bool have_header = false;
    std::size_t pos = 0;
    while (pos < text.size() && (t.rows() < opt.max_rows || !have_header)) {
        std::size_t nl = text.find('\n', pos);
        if (nl == std::string_view::npos) {
            if (opt.last_line_needs_newline) {
                t.had_partial_line = true; // killed mid-write: not a row
                break;
            }
            nl = text.size();
        }
        const std::string_view line = text.substr(pos, nl - pos);
        pos = nl + 1;
        ++line_no;
        const std::string_view stripped = trim(line);
        if (stripped.empty()) continue;
        if (stripped[0] == '#') {
            std::string_view body = stripped.substr(1);
            if (!body.empty() && body[0] == ' ') body.remove_prefix(1);
            t.comments.emplace_back(body);
            // "# key = value  # optional remark" -> metadata
            if (auto hash = body.find('#'); hash != std::string_view::npos) body = body.substr(0, hash);
            if (auto eq = body.find('='); eq != std::string_view::npos) {
                const std::string_view key = trim(body.substr(0, eq));
                if (!key.empty() && key.find(' ') == std::string_view::npos)
                    t.meta[std::string(key)] = std::string(trim(body.substr(eq + 1)));
            }
            continue;
        }
        const auto fields = split_commas(stripped);
        if (!have_header) {
            for (auto f : fields) {
                const std::string name(trim(f));
                if (name.empty()) throw input_error(source, line_no, "", "empty column name in header row");
                if (t.has(name)) throw input_error(source, line_no, name, "duplicate column name");
                t.columns.push_back(name);
            }
            t.data.resize(t.columns.size());
            t.header_line = line_no;
            have_header = true;
            continue;
        }
        if (fields.size() != t.columns.size())
            throw input_error(source, line_no, "",
                              fmt::format("expected {} fields, found {}", t.columns.size(), fields.size()));
        for (std::size_t c = 0; c < fields.size(); ++c) {
            double v = 0;
            const std::string_view f = trim(fields[c]);
            if (!parse_number(f, v, opt.empty_is_nan))
                throw input_error(source, line_no, t.columns[c], fmt::format("not a number: '{}'", f));
            t.data[c].push_back(v);
        }
        t.row_line.push_back(line_no);
    }
    if (!have_header) throw input_error(source, 0, "", "no header row (file is empty or only comments)");
    return t;
}

std::size_t end_of_line(std::string_view text, long line) {
    std::size_t pos = 0;
    for (long k = 0; k < line; ++k) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string_view::npos) return text.size();
        pos = nl + 1;
    }
    return pos;
}

std::string read_file(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(fmt::format("{}: cannot open file", path.string()));
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

CsvTable read_csv(const std::filesystem::path& path, const CsvOptions& opt) {
    return parse_csv(read_file(path), path.string(), opt);
}

} // namespace ms
