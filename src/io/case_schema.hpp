#pragma once
// The set of tables and keys a case file may contain. Checked before any value
// is read, so a typo is reported as a typo ("did you mean") rather than as the
// missing value it leaves behind.
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace ms::io {

struct TableSchema {
    std::string path;              // "simulation", "walls", "walls.rotation", "mill.lifter"
    bool array_of_tables;          // [[walls]] rather than [walls]
    std::vector<std::string> keys; // value keys (not sub-tables)
};

const std::vector<TableSchema>& case_schema();

/// Throws ms::input_error for unknown tables or keys (with a suggestion) and
/// for a [table] written where [[table]] is expected (or the reverse).
/// Keys in `overridden` (and tables they created) are reported as "command
/// line" rather than as a line of the file.
void check_case_schema(const toml::table& root, const std::string& file,
                       const std::vector<std::string>& overridden = {});

/// Set a dotted key ("operating.speed_frac") to a TOML value given as text.
/// In an array of tables the next part picks elements: by `name`
/// ("materials.steel.youngs_modulus_pa"), by the pair of an interaction in
/// either order ("interactions.steel:technyl.mu_rolling"), or all of them
/// ("materials.*.youngs_modulus_pa"). Returns the keys it set as the case's
/// readers name them ("materials[0].youngs_modulus_pa"), so that an error in
/// a value set this way is reported as the command line's.
std::vector<std::string> apply_toml_override(toml::table& root, const std::string& key,
                                             const std::string& value);

} // namespace ms::io
