#pragma once
// Pieces of the case parser shared between its translation units.
#include <functional>
#include <string>

#include "io/case_spec.hpp"
#include "io/toml_reader.hpp"

namespace ms::io {

/// Table 2 of the paper: steel balls, technyl ring and lifters, acrylic covers,
/// with their contact parameters (mu_r = 0.01 for every pair).
void add_table2_materials(CaseSpec& c);

using TableFn = std::function<TomlReader(const std::string&)>;
using PathFn = std::function<std::string(const std::string&)>;
/// [mill], [mill.lifter], [operating], [sensors], [schedule].
MillCaseSpec parse_mill_tables(const TableFn& table, CaseSpec& c, const PathFn& resolve_path);

/// Cross-checks after every table is read: interaction pairs for every pair of
/// materials that can touch, mill material names.
void check_case_references(CaseSpec& c, const std::string& file);

} // namespace ms::io
