#include "io/case_schema.hpp"

#include <algorithm>
#include <sstream>

#include "common/error.hpp"
#include "io/case_keys.hpp"
#include "io/toml_reader.hpp"

namespace ms::io {

// From the one declaration of the case keys (case_keys.cpp).
const std::vector<TableSchema>& case_schema() {
    static const std::vector<TableSchema> schema = [] {
        std::vector<TableSchema> out;
        for (const CaseTable& t : case_tables()) {
            TableSchema ts{t.path, t.array_of_tables, {}};
            for (const CaseKey* k : keys_of(t.path))
                ts.keys.push_back(k->name);
            out.push_back(std::move(ts));
        }
        return out;
    }();
    return schema;
}

namespace {

const TableSchema* find_schema(const std::string& path) {
    for (const auto& t : case_schema())
        if (t.path == path) return &t;
    return nullptr;
}

/// Direct sub-tables of a schema path ("walls" -> {"rotation"}).
std::vector<std::string> child_tables(const std::string& path) {
    std::vector<std::string> out;
    const std::string pre = path.empty() ? "" : path + ".";
    for (const auto& t : case_schema()) {
        if (t.path.rfind(pre, 0) != 0) continue;
        const std::string rest = t.path.substr(pre.size());
        if (!rest.empty() && rest.find('.') == std::string::npos) out.push_back(rest);
    }
    return out;
}

/// Tables that have `key` as a value key, to say where a misplaced key belongs.
std::string tables_with_key(const std::string& key) {
    std::string out;
    for (const auto& t : case_schema())
        if (std::find(t.keys.begin(), t.keys.end(), key) != t.keys.end())
            out +=
                (out.empty() ? "" : " or ") + (t.array_of_tables ? "[[" + t.path + "]]" : "[" + t.path + "]");
    return out;
}

const std::string kCommandLine = "command line";

[[noreturn]] void unknown(const std::string& file, long line, const std::string& shown_key,
                          const std::string& key, const std::vector<std::string>& candidates,
                          const std::string& table_desc) {
    std::string msg = "unknown " + table_desc;
    if (std::string s = closest_match(key, candidates); !s.empty())
        msg += "; did you mean '" + s + "'?";
    else if (std::string where = tables_with_key(key); !where.empty())
        msg += "; this key belongs in " + where;
    else {
        msg += "; valid here: ";
        for (std::size_t i = 0; i < candidates.size(); ++i)
            msg += (i ? ", " : "") + candidates[i];
    }
    throw input_error(file, line, shown_key, msg);
}

/// Where a key came from: "command line" when --set gave it (or a table it
/// created), else the case file; the line only for the file.
struct KeySource {
    const std::string& file;
    const std::vector<std::string>& overridden;
    bool from_command_line(const std::string& shown) const {
        for (const auto& o : overridden)
            if (o == shown || o.rfind(shown + ".", 0) == 0) return true;
        return false;
    }
};

void check_table(const toml::table& tbl, const std::string& schema_path, const std::string& shown_prefix,
                 const KeySource& src) {
    const TableSchema* sch = find_schema(schema_path);
    const std::vector<std::string> children = child_tables(schema_path);
    std::vector<std::string> candidates = sch ? sch->keys : std::vector<std::string>{};
    candidates.insert(candidates.end(), children.begin(), children.end());
    for (auto&& [k, node] : tbl) {
        const std::string key(k.str());
        const std::string shown = shown_prefix.empty() ? key : shown_prefix + "." + key;
        const bool cli = src.from_command_line(shown);
        const std::string& file = cli ? kCommandLine : src.file;
        const long line = cli ? 0 : static_cast<long>(k.source().begin.line);
        const std::string child_path = schema_path.empty() ? key : schema_path + "." + key;
        const TableSchema* child = find_schema(child_path);
        if (child) {
            if (child->array_of_tables) {
                const toml::array* arr = node.as_array();
                if (!arr || !arr->is_array_of_tables())
                    throw input_error(file, line, shown,
                                      "expected [[" + child_path + "]] (an array of tables), got " +
                                          toml_type_name(node));
                std::size_t idx = 0;
                for (const auto& e : *arr)
                    check_table(*e.as_table(), child_path, shown + "[" + std::to_string(idx++) + "]", src);
            } else {
                const toml::table* sub = node.as_table();
                if (!sub)
                    throw input_error(file, line, shown,
                                      "expected a table [" + child_path + "], got " + toml_type_name(node));
                check_table(*sub, child_path, shown, src);
            }
            continue;
        }
        if (sch && std::find(sch->keys.begin(), sch->keys.end(), key) != sch->keys.end()) {
            if (node.is_table()) throw input_error(file, line, shown, "expected a value, got a table");
            continue;
        }
        if (schema_path.empty()) unknown(file, line, shown, key, candidates, "table [" + key + "]");
        unknown(file, line, shown, key, candidates, "key in [" + schema_path + "]");
    }
}

} // namespace

void check_case_schema(const toml::table& root, const std::string& file,
                       const std::vector<std::string>& overridden) {
    check_table(root, "", "", KeySource{file, overridden});
}

namespace {

/// The `name` of a [[materials]]-like element, or "a:b" of an [[interactions]] one.
bool element_matches(const toml::table& e, const std::string& selector) {
    if (selector == "*") return true;
    if (const auto name = e["name"].value<std::string>()) return *name == selector;
    const toml::array* pair = e["materials"].as_array();
    const auto colon = selector.find(':');
    if (!pair || pair->size() != 2 || colon == std::string::npos) return false;
    const std::string a = selector.substr(0, colon), b = selector.substr(colon + 1);
    const auto m0 = (*pair)[0].value<std::string>(), m1 = (*pair)[1].value<std::string>();
    return m0 && m1 && ((*m0 == a && *m1 == b) || (*m0 == b && *m1 == a));
}

std::string element_label(const toml::table& e) {
    if (const auto name = e["name"].value<std::string>()) return *name;
    const toml::array* pair = e["materials"].as_array();
    if (pair && pair->size() == 2)
        return (*pair)[0].value_or(std::string("?")) + ":" + (*pair)[1].value_or(std::string("?"));
    return "?";
}

/// "materials[0].rotation" -> "materials.rotation": the schema's name of a key.
std::string schema_path_of(const std::string& shown) {
    std::string out;
    bool in_index = false;
    for (const char ch : shown) {
        if (ch == '[') in_index = true;
        if (!in_index) out += ch;
        if (ch == ']') in_index = false;
    }
    return out;
}

void set_value(toml::table& tbl, const std::string& key, const std::string& value) {
    try {
        toml::table snippet = toml::parse("v = " + value);
        tbl.insert_or_assign(key, *snippet.get("v"));
    } catch (const toml::parse_error&) {
        // Not a TOML value: take it as a bare string (--set simulation.normal_model=linear_hysteretic).
        tbl.insert_or_assign(key, value);
    }
}

// Walks `rest` from `tbl` (whose readers' name is `shown`), creating tables
// as needed, and sets the value in every element an array selector picks.
void apply_at(toml::table& tbl, const std::string& shown, std::string rest, const std::string& key,
              const std::string& value, std::vector<std::string>& set) {
    const auto dot = rest.find('.');
    const std::string part = rest.substr(0, dot);
    if (part.empty()) throw input_error("command line", 0, key, "empty key");
    const std::string here = shown.empty() ? part : shown + "." + part;
    if (dot == std::string::npos) {
        set_value(tbl, part, value);
        set.push_back(here);
        return;
    }
    rest = rest.substr(dot + 1);
    toml::node* n = tbl.get(part);
    if (!n) {
        const TableSchema* sch = find_schema(schema_path_of(here));
        if (sch && sch->array_of_tables)
            throw input_error("command line", 0, key,
                              "the case has no [[" + sch->path +
                                  "]] to set a value in (add them to the case file)");
        n = &tbl.insert_or_assign(part, toml::table{}).first->second;
    }
    if (toml::array* arr = n->as_array(); arr && arr->is_array_of_tables()) {
        const auto sel_end = rest.find('.');
        if (sel_end == std::string::npos)
            throw input_error("command line", 0, key,
                              "[[" + part + "]] is an array of tables: name an element and a key, e.g. " +
                                  part + ".NAME.KEY or " + part + ".*.KEY");
        const std::string selector = rest.substr(0, sel_end);
        std::string have;
        std::size_t idx = 0, hits = 0;
        for (auto& e : *arr) {
            toml::table& t = *e.as_table();
            have += (have.empty() ? "" : ", ") + element_label(t);
            if (element_matches(t, selector)) {
                apply_at(t, here + "[" + std::to_string(idx) + "]", rest.substr(sel_end + 1), key, value,
                         set);
                ++hits;
            }
            ++idx;
        }
        if (hits == 0)
            throw input_error("command line", 0, key,
                              "no element of [[" + part + "]] is '" + selector + "' (the case has: " + have +
                                  ")");
        return;
    }
    toml::table* sub = n->as_table();
    if (!sub) throw input_error("command line", 0, key, "'" + part + "' is not a table");
    apply_at(*sub, here, rest, key, value, set);
}

} // namespace

std::vector<std::string> apply_toml_override(toml::table& root, const std::string& key,
                                             const std::string& value) {
    std::vector<std::string> set;
    apply_at(root, "", key, key, value, set);
    return set;
}

} // namespace ms::io
