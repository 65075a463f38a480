#include "io/file_util.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/atomic_write.hpp"
#include "common/error.hpp"

namespace ms::io {

void write_file_atomic(const std::string& path, std::string_view content) {
    ms::write_file_atomic(path, content);
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open", path));
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string format_double(double v) {
    return fmt::format("{}", v);
}

} // namespace ms::io
