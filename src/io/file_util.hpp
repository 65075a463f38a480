#pragma once
// Crash-safe file output: whole files go to a temporary name and are renamed
// (rename is atomic on POSIX), so a reader or a kill -9 never sees half a file.
#include <string>
#include <string_view>

namespace ms::io {

/// Write content to path via path.tmp.<pid> + fsync + rename. Throws ms::Error.
void write_file_atomic(const std::string& path, std::string_view content);
/// Whole file as a string; throws ms::Error naming the file.
std::string read_file(const std::string& path);
/// Format a double with the shortest text that reads back to the same value.
std::string format_double(double v);

} // namespace ms::io
