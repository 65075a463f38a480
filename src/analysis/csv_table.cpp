#include "analysis/csv_table.hpp"

#include <cmath>

#include "common/atomic_write.hpp"
#include "common/error.hpp"

namespace ms::analysis {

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
