// `millsense schema`: the names of every file millsense writes (faces and
// their order, the columns of signals.csv, groups.csv and a sweep's
// summary.csv) as JSON, from common/file_schema.hpp: what the report reads,
// and what a script should read instead of repeating them.
#include <fmt/format.h>

#include "cli/command_registry.hpp"
#include "common/file_schema.hpp"

namespace ms::cli {
namespace {

const RegisterCommand kRegister{"schema", [](CLI::App& app) -> std::function<int()> {
                                    app.add_subcommand("schema",
                                                       "Print the faces and the column names of signals.csv, "
                                                       "groups.csv and summary.csv as JSON");
                                    return [] {
                                        fmt::print("{}\n", schema::schema_json().dump(2));
                                        return 0;
                                    };
                                }};

} // namespace
} // namespace ms::cli
