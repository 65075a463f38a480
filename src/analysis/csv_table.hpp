#pragma once
// The analysis reads tables with the shared reader (common/csv_table.hpp,
// missing samples as NaN, a hand-saved last line without '\n' as a row) and
// writes its own outputs as CSV text, atomically.
#include <filesystem>
#include <string>
#include <vector>

#include "common/csv_table.hpp"

namespace ms::analysis {

using ms::CsvTable;
using ms::parse_csv;
using ms::read_csv;

/// Whole file as a string; ms::Error when it cannot be read.
inline std::string read_text(const std::filesystem::path& path) {
    return ms::read_file(path);
}

/// Write `text` to path.tmp then rename, so a reader never sees half a file.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

/// CSV text from named columns of equal length (NaN written as "nan").
std::string format_csv(const std::vector<std::string>& header,
                       const std::vector<const std::vector<double>*>& columns);

} // namespace ms::analysis
