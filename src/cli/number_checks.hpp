#pragma once
// Checks of numeric options whose messages say what is wanted. CLI11's own
// PositiveNumber answers `--speed -1` with "Value -1 not in range 0.000000 to
// 1797693134862315708..." (the whole double maximum), and `--threads abc`
// with the same range message.
#include <charconv>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

namespace ms::cli {

namespace detail {
inline bool parse_double(const std::string& s, double& v) {
    const char* b = s.data();
    const char* e = b + s.size();
    if (b != e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    return r.ec == std::errc() && r.ptr == e;
}
inline bool parse_int(const std::string& s, long& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}
} // namespace detail

/// A number > 0.
inline CLI::Validator positive_number() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            double v = 0;
            if (!detail::parse_double(s, v)) return "'" + s + "' is not a number";
            return v > 0 ? std::string() : "must be > 0, got " + s;
        },
        "> 0");
}

/// A number in [lo, hi].
inline CLI::Validator number_in(double lo, double hi) {
    return CLI::Validator(
        [lo, hi](std::string& s) -> std::string {
            double v = 0;
            if (!detail::parse_double(s, v)) return "'" + s + "' is not a number";
            if (v >= lo && v <= hi) return {};
            return fmt::format("must be in [{}, {}], got {}", lo, hi, s);
        },
        fmt::format("in [{}, {}]", lo, hi));
}

/// A whole number >= min.
inline CLI::Validator whole_number_from(long min) {
    return CLI::Validator(
        [min](std::string& s) -> std::string {
            long v = 0;
            if (!detail::parse_int(s, v)) return "'" + s + "' is not a whole number";
            return v >= min ? std::string() : "must be >= " + std::to_string(min) + ", got " + s;
        },
        "whole number >= " + std::to_string(min));
}

} // namespace ms::cli
