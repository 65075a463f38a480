#pragma once
// The one reader of numeric CSV tables: the simulation's own files (signals,
// group series, read back on resume) and the files a user brings (measured
// signals, front views). Lines starting with '#' are comments; "# key = value"
// comment lines are also kept as metadata, so a measured data file can carry
// its calibration. Errors name the file, the line and the column.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ms {

struct CsvOptions {
    /// A last line without '\n' is a write cut short (a run killed mid-write):
    /// it is not a row, and had_partial_line says it was there. Off: such a
    /// line is an ordinary row (a file saved by hand often lacks the final newline).
    bool last_line_needs_newline = false;
    /// Empty fields read as NaN (missing samples of a measured signal). Off:
    /// an empty field is an error (a file this program wrote never has one).
    bool empty_is_nan = true;
    /// Stop after this many rows (a resume that keeps the first n rows reads no further).
    std::size_t max_rows = static_cast<std::size_t>(-1);
};

struct CsvTable {
    std::string source;                      // file name used in error messages
    std::vector<std::string> comments;       // comment lines, without the leading "# "
    std::vector<std::string> columns;        // header names, in file order
    std::vector<std::vector<double>> data;   // data[column][row]; "nan" (and empty if allowed) -> NaN
    std::vector<long> row_line;              // 1-based file line of each row
    long header_line = 0;                    // 1-based file line of the header
    std::map<std::string, std::string> meta; // "# key = value" comment lines
    bool had_partial_line = false;           // see CsvOptions::last_line_needs_newline

    std::size_t rows() const { return row_line.size(); }
    /// Row i across the columns (a copy: the table is stored by column).
    std::vector<double> row(std::size_t i) const;
    bool has(const std::string& name) const;
    std::size_t index(const std::string& name) const;              // throws ms::Error naming the file
    const std::vector<double>& col(const std::string& name) const; // throws ms::Error naming the file
    /// Metadata value as a number; `fallback` when absent, ms::Error when malformed.
    double meta_number(const std::string& key, double fallback) const;
    bool has_meta(const std::string& key) const { return meta.count(key) != 0; }
};

/// Parse CSV text; `source` names it in errors ("file:line: ...").
CsvTable parse_csv(std::string_view text, const std::string& source, const CsvOptions& opt = {});
CsvTable read_csv(const std::filesystem::path& path, const CsvOptions& opt = {});

/// Byte offset just past 1-based line `line` of text (its '\n' included).
std::size_t end_of_line(std::string_view text, long line);

/// Whole file as a string; ms::Error naming the file when it cannot be read.
std::string read_file(const std::filesystem::path& path);

} // namespace ms
