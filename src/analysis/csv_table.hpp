#pragma once
// Small, strict CSV reader for numeric tables (signals, front views, measured
// data). Lines starting with '#' are comments; "# key = value" comment lines
// are kept as metadata so a measured data file can carry its calibration.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ms::analysis {

struct CsvTable {
    std::string source;                      // file name used in error messages
    std::vector<std::string> columns;        // header names, in file order
    std::vector<std::vector<double>> data;   // data[column][row]; empty field or "nan" -> NaN
    std::vector<long> row_line;              // 1-based file line of each row
    std::map<std::string, std::string> meta; // "# key = value" comment lines

    std::size_t rows() const { return row_line.size(); }
    bool has(const std::string& name) const;
    std::size_t index(const std::string& name) const;              // throws ms::Error naming the file
    const std::vector<double>& col(const std::string& name) const; // throws ms::Error naming the file
    /// Metadata value as a number; `fallback` when absent, ms::Error when malformed.
    double meta_number(const std::string& key, double fallback) const;
    bool has_meta(const std::string& key) const { return meta.count(key) != 0; }
};

/// Parse CSV text; `source` names it in errors ("file:line: ...").
CsvTable parse_csv(const std::string& text, const std::string& source);
CsvTable read_csv(const std::filesystem::path& path);

/// Whole file as a string; ms::Error when it cannot be read.
std::string read_text(const std::filesystem::path& path);

/// Write `text` to path.tmp then rename, so a reader never sees half a file.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

/// CSV text from named columns of equal length (NaN written as "nan").
std::string format_csv(const std::vector<std::string>& header,
                       const std::vector<const std::vector<double>*>& columns);

} // namespace ms::analysis
