#include "io/file_util.hpp"

#include <fmt/format.h>

#include "common/atomic_write.hpp"
#include "common/csv_table.hpp"

namespace ms::io {

void write_file_atomic(const std::string& path, std::string_view content) {
    ms::write_file_atomic(path, content);
}

std::string read_file(const std::string& path) {
    return ms::read_file(path);
}

std::string format_double(double v) {
    return fmt::format("{}", v);
}

} // namespace ms::io
