#pragma once
// Typed, located reads from a toml++ table. Every error names file, line and
// the full key ("particles[2].radius_m"), so a user can go straight to it.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "common/error.hpp"
#include "common/vec3.hpp"

namespace ms::io {

/// Levenshtein distance (for "did you mean").
std::size_t edit_distance(std::string_view a, std::string_view b);
/// The candidate closest to `word` if it is close enough to be a likely typo, else "".
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

class TomlReader {
  public:
    /// file: for messages; prefix: the table's key path ("" for the root, "walls[1]").
    /// overridden: full keys set from the command line (reported as such).
    TomlReader(const toml::table& table, std::string file, std::string prefix,
               const std::vector<std::string>* overridden = nullptr)
        : table_(table), file_(std::move(file)), prefix_(std::move(prefix)), overridden_(overridden) {}

    bool has(std::string_view key) const { return table_.contains(key); }
    std::string full_key(std::string_view key) const;
    /// Line of the key's value, or of the table when the key is absent (0 if unknown).
    long line(std::string_view key) const;
    long table_line() const { return static_cast<long>(table_.source().begin.line); }
    /// Source named in messages: the file, or "command line" for overridden values.
    std::string where(std::string_view key) const;
    [[noreturn]] void fail(std::string_view key, const std::string& msg) const;

    double number(std::string_view key, double fallback) const;
    double number(std::string_view key) const; // required
    std::optional<double> number_opt(std::string_view key) const;
    int integer(std::string_view key, int fallback) const;
    std::optional<int> integer_opt(std::string_view key) const;
    bool boolean(std::string_view key, bool fallback) const;
    std::string string(std::string_view key, const std::string& fallback) const;
    std::string string(std::string_view key) const; // required
    Vec3 vec3(std::string_view key, const Vec3& fallback) const;
    Vec3 vec3(std::string_view key) const; // required
    std::vector<double> numbers(std::string_view key, const std::vector<double>& fallback) const;
    std::vector<std::string> strings(std::string_view key, const std::vector<std::string>& fallback) const;
    std::vector<std::string> strings(std::string_view key) const; // required
    /// An array of [a, b] number pairs, e.g. [[0.0, 0.0], [0.065, 0.017]].
    std::vector<std::array<double, 2>> pairs(std::string_view key,
                                             const std::vector<std::array<double, 2>>& fallback) const;

    const toml::table& table() const { return table_; }
    const std::string& file() const { return file_; }
    const std::string& prefix() const { return prefix_; }
    /// A reader of the sub-table `key` (an empty table when absent), with the
    /// same file and command-line keys.
    TomlReader sub(std::string_view key) const;
    /// Readers of the entries of the array of tables `key` ("charge" gives
    /// "operating.charge[0]", ...); none when absent.
    std::vector<TomlReader> array_of_tables(std::string_view key) const;

  private:
    const toml::table& table_;
    std::string file_, prefix_;
    const std::vector<std::string>* overridden_;
    const toml::node& required(std::string_view key, const char* what) const;
    double as_number(const toml::node& n, std::string_view key) const;
    Vec3 as_vec3(const toml::node& n, std::string_view key) const;
};

/// Human name of a TOML node type ("a string", "an array", ...).
const char* toml_type_name(const toml::node& n);

} // namespace ms::io
