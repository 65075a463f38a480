// `millsense case-keys`: the key tables of the case format, from the one
// declaration of the keys (io/case_keys.cpp). Without options, every table as
// Markdown; --update FILE rewrites the generated tables of a document (the
// marked sections of docs/case-format.md); --check FILE fails when they differ.
#include <fmt/format.h>

#include "cli/command_registry.hpp"
#include "common/error.hpp"
#include "io/case_keys.hpp"
#include "io/file_util.hpp"

namespace ms::cli {
namespace {

struct CaseKeysArgs {
    std::string update, check;
};

int run(const CaseKeysArgs& a) {
    if (!a.update.empty() || !a.check.empty()) {
        const std::string& path = a.update.empty() ? a.check : a.update;
        const std::string doc = io::read_file(path);
        const std::string generated = io::with_generated_key_tables(doc);
        if (!a.check.empty()) {
            if (generated == doc) return 0;
            fmt::print(stderr,
                       "{}: the key tables differ from the declaration of the keys; run millsense "
                       "case-keys --update {}\n",
                       path, path);
            return 1;
        }
        if (generated != doc) io::write_file_atomic(path, generated);
        fmt::print("{}: {}\n", path, generated == doc ? "up to date" : "key tables rewritten");
        return 0;
    }
    for (const auto& t : io::case_tables())
        fmt::print("## {}{}{}\n\n{}\n\n{}\n", t.array_of_tables ? "[[" : "[", t.path,
                   t.array_of_tables ? "]]" : "]", t.doc, io::case_keys_markdown(t.path));
    return 0;
}

const RegisterCommand kRegister{
    "case-keys", [](CLI::App& app) -> std::function<int()> {
        auto args = std::make_shared<CaseKeysArgs>();
        CLI::App* sub =
            app.add_subcommand("case-keys", "Print the case-file keys (name, type, unit, default, "
                                            "allowed values, meaning) as Markdown tables");
        sub->add_option("--update", args->update, "Rewrite the generated key tables of this document");
        sub->add_option("--check", args->check,
                        "Exit 1 when this document's key tables are not the "
                        "generated ones");
        return [args] { return run(*args); };
    }};

} // namespace
} // namespace ms::cli
