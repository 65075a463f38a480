#pragma once
// One exception type for every user-facing error. The message always says
// where: file, line and key when the error comes from input.
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace ms {

class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Error located in an input file: "case.toml:12: key 'dem.dt': message".
inline Error input_error(const std::string& file, long line, const std::string& key, const std::string& msg) {
    if (line > 0 && !key.empty()) return Error(fmt::format("{}:{}: key '{}': {}", file, line, key, msg));
    if (line > 0) return Error(fmt::format("{}:{}: {}", file, line, msg));
    if (!key.empty()) return Error(fmt::format("{}: key '{}': {}", file, key, msg));
    return Error(fmt::format("{}: {}", file, msg));
}

} // namespace ms
