#pragma once
// Every key of a case file, declared once: its table, name, type, unit,
// allowed range, documentation and where its value goes. The declaration
// drives the parser (unknown keys and "did you mean", reading and range
// checks of the plain keys), case.resolved.toml (which keys, in which order,
// from which member) and the key tables of docs/case-format.md (`millsense
// case-keys`; a test fails when the committed doc differs).
//
// A plain key (`ref` set) is read, range-checked and written by the code
// here. A rule key (no `ref`) has a rule the parser applies by hand (a
// choice of names, a default that depends on another key, a file path, a
// material name that must exist); its `write` gives its resolved text.
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/vec3.hpp"
#include "io/case_spec.hpp"

namespace ms::io {

class TomlReader;

// Pairs: an array of [a, b] number pairs (a rule key: read and written by its table's code)
enum class KeyType { Number, Integer, Boolean, String, Vec3, Numbers, Strings, Pairs };
const char* key_type_name(KeyType t); // "number", "integer", ...

/// Where a plain key's value lives in its table's struct.
using ValueRef =
    std::variant<double*, int*, bool*, std::string*, Vec3*, std::vector<double>*, std::vector<std::string>*>;

/// Allowed values of a number: lo < v (or <=) and v < hi (or <=).
struct Range {
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    bool lo_closed = true, hi_closed = true;
    bool contains(double v) const;
    std::string text() const; // "> 0", ">= 2", "in (0, 1]"
};
Range positive();
Range non_negative();
Range at_least(double lo);
Range between(double lo, bool lo_closed, double hi, bool hi_closed);

/// The struct a table's keys live in: SimulationSpec for [simulation],
/// dem::Material for [[materials]], MillCaseSpec for every mill table, ...
struct CaseTable {
    std::string path;     // "simulation", "walls.rotation"
    bool array_of_tables; // [[walls]]
    bool mill;            // exists only in a mill case
    std::string doc;      // one line for the generated doc
};

struct CaseKey {
    std::string table{}, name{};
    KeyType type = KeyType::Number;
    std::string unit{}; // "s", "m", "Pa"; "" when dimensionless
    std::string doc{};
    std::function<ValueRef(void*)> ref{}; // plain keys
    std::optional<Range> range{};         // plain numbers and integers
    bool required = false;                // plain keys without a default
    std::string default_doc{};            // the doc's default where the struct's is not it
    /// Resolved text of a rule key (or of a plain key written only sometimes);
    /// "" leaves it out. The CaseSpec is the whole case (a mill case writes no end_time_s).
    std::function<std::string(const void*, const CaseSpec&)> write{};
    bool removed = false; // accepted for old files (rule), never written, documented as removed
};

const std::vector<CaseTable>& case_tables();
const std::vector<CaseKey>& case_keys();
/// The keys of one table, in declaration order (that of case.resolved.toml).
std::vector<const CaseKey*> keys_of(const std::string& table);

/// Read the plain keys of `table` from r into `object` (the table's struct;
/// an absent key keeps the struct's value, its default), with type and range
/// checks that name file, line and key.
void read_plain_keys(const TomlReader& r, const std::string& table, void* object);

/// The "key = value" lines of `table` for case.resolved.toml.
std::string resolved_lines(const std::string& table, const void* object, const CaseSpec& c);

/// TOML text of values, shortest round-trip numbers (parse gives back the same double).
std::string toml_number(double v);
std::string toml_string(const std::string& s);
std::string toml_value(const ValueRef& v);

/// The Markdown table of one case table's keys for docs/case-format.md.
std::string case_keys_markdown(const std::string& table);
/// docs/case-format.md with every generated table (between "<!-- case-keys TABLE -->" and
/// "<!-- end case-keys -->") replaced by the current declaration.
std::string with_generated_key_tables(const std::string& doc_text);

} // namespace ms::io
