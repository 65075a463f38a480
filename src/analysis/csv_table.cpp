#include "analysis/csv_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/atomic_write.hpp"
#include "common/error.hpp"

namespace ms::analysis {
namespace {

std::string trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r'))
        ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r'))
        --e;
    return std::string(s.substr(b, e - b));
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

// Parse one numeric field; nullopt-like via bool so the caller can report the column.
bool parse_number(const std::string& field, double& value) {
    if (field.empty() || field == "nan" || field == "NaN" || field == "NAN" || field == "-nan") {
        value = std::numeric_limits<double>::quiet_NaN();
        return true;
    }
    const char* begin = field.data();
    const char* end = begin + field.size();
    if (*begin == '+') ++begin; // from_chars rejects a leading '+'
    auto [ptr, ec] = std::from_chars(begin, end, value);
    return ec == std::errc() && ptr == end;
}

} // namespace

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
    if (!parse_number(it->second, v) || !std::isfinite(v))
        throw input_error(source, 0, key,
                          fmt::format("header value '{}' is not a finite number", it->second));
    return v;
}

CsvTable parse_csv(const std::string& text, const std::string& source) {
    CsvTable t;
    t.source = source;
    std::istringstream in(text);
    std::string line;
    long line_no = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
        ++line_no;
        const std::string stripped = trim(line);
        if (stripped.empty()) continue;
        if (stripped[0] == '#') {
            // "# key = value  # optional remark" -> metadata
            std::string body = stripped.substr(1);
            if (auto hash = body.find('#'); hash != std::string::npos) body = body.substr(0, hash);
            if (auto eq = body.find('='); eq != std::string::npos) {
                std::string key = trim(body.substr(0, eq));
                if (!key.empty() && key.find(' ') == std::string::npos)
                    t.meta[key] = trim(body.substr(eq + 1));
            }
            continue;
        }
        auto fields = split_commas(stripped);
        if (!have_header) {
            for (auto f : fields) {
                std::string name = trim(f);
                if (name.empty()) throw input_error(source, line_no, "", "empty column name in header row");
                if (t.has(name)) throw input_error(source, line_no, name, "duplicate column name");
                t.columns.push_back(name);
            }
            t.data.resize(t.columns.size());
            have_header = true;
            continue;
        }
        if (fields.size() != t.columns.size())
            throw input_error(source, line_no, "",
                              fmt::format("expected {} fields, found {}", t.columns.size(), fields.size()));
        for (std::size_t c = 0; c < fields.size(); ++c) {
            double v = 0;
            const std::string f = trim(fields[c]);
            if (!parse_number(f, v))
                throw input_error(source, line_no, t.columns[c], fmt::format("not a number: '{}'", f));
            t.data[c].push_back(v);
        }
        t.row_line.push_back(line_no);
    }
    if (!have_header) throw input_error(source, 0, "", "no header row (file is empty or only comments)");
    return t;
}

std::string read_text(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(fmt::format("{}: cannot open file", path.string()));
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

CsvTable read_csv(const std::filesystem::path& path) {
    return parse_csv(read_text(path), path.string());
}

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
    ms::write_file_atomic(path.string(), text); // fsynced, a temporary per process
}

std::string format_csv(const std::vector<std::string>& header,
                       const std::vector<const std::vector<double>*>& columns) {
    if (header.size() != columns.size()) throw Error("format_csv: header and column counts differ");
    std::size_t rows = columns.empty() ? 0 : columns[0]->size();
    for (const auto* c : columns)
        if (c->size() != rows) throw Error("format_csv: columns of different length");
    std::string out;
    for (std::size_t i = 0; i < header.size(); ++i)
        out += (i ? "," : "") + header[i];
    out += '\n';
    for (std::size_t r = 0; r < rows; ++r) {
        for (std::size_t i = 0; i < columns.size(); ++i) {
            const double v = (*columns[i])[r];
            if (i) out += ',';
            out += std::isfinite(v) ? fmt::format("{}", v) : std::string("nan");
        }
        out += '\n';
    }
    return out;
}

} // namespace ms::analysis
