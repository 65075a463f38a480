#include "io/toml_reader.hpp"

#include <algorithm>
#include <cmath>

namespace ms::io {

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_d = std::string::npos;
    for (const auto& c : candidates) {
        const std::size_t d = edit_distance(word, c);
        if (d < best_d) best_d = d, best = c;
    }
    // A typo changes a few characters; a third of the word (at least 2) still
    // catches "radius_mm" -> "radius_m" and "normal_modle" -> "normal_model"
    // without proposing unrelated keys.
    const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
    return best_d <= limit ? best : std::string{};
}

const char* toml_type_name(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::table:
        return "a table";
    case toml::node_type::array:
        return "an array";
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a float";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::date:
        return "a date";
    case toml::node_type::time:
        return "a time";
    case toml::node_type::date_time:
        return "a date-time";
    default:
        return "nothing";
    }
}

std::string TomlReader::full_key(std::string_view key) const {
    if (prefix_.empty()) return std::string(key);
    return prefix_ + "." + std::string(key);
}

long TomlReader::line(std::string_view key) const {
    if (const toml::node* n = table_.get(key)) return static_cast<long>(n->source().begin.line);
    return table_line();
}

TomlReader TomlReader::sub(std::string_view key) const {
    static const toml::table empty;
    const toml::table* t = table_.get_as<toml::table>(key);
    return TomlReader(t ? *t : empty, file_, full_key(key), overridden_);
}

std::vector<TomlReader> TomlReader::array_of_tables(std::string_view key) const {
    std::vector<TomlReader> out;
    if (const toml::array* a = table_.get_as<toml::array>(key)) {
        std::size_t i = 0;
        for (const auto& e : *a) {
            const std::string prefix = fmt::format("{}[{}]", full_key(key), i++);
            if (const toml::table* t = e.as_table()) out.emplace_back(*t, file_, prefix, overridden_);
        }
    }
    return out;
}

std::string TomlReader::where(std::string_view key) const {
    if (overridden_ &&
        std::find(overridden_->begin(), overridden_->end(), full_key(key)) != overridden_->end())
        return "command line";
    return file_;
}

void TomlReader::fail(std::string_view key, const std::string& msg) const {
    const std::string w = where(key);
    throw input_error(w, w == file_ ? line(key) : 0, full_key(key), msg);
}

const toml::node& TomlReader::required(std::string_view key, const char* what) const {
    const toml::node* n = table_.get(key);
    if (!n) {
        const std::string table_name = prefix_.empty() ? "the top level" : "[" + prefix_ + "]";
        fail(key, std::string("missing required value (") + what + ") in " + table_name);
    }
    return *n;
}

double TomlReader::as_number(const toml::node& n, std::string_view key) const {
    double v = 0;
    if (auto i = n.as_integer())
        v = static_cast<double>(i->get());
    else if (auto f = n.as_floating_point())
        v = f->get();
    else
        fail(key, std::string("expected a number, got ") + toml_type_name(n));
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
}

double TomlReader::number(std::string_view key, double fallback) const {
    const toml::node* n = table_.get(key);
    return n ? as_number(*n, key) : fallback;
}

double TomlReader::number(std::string_view key) const {
    return as_number(required(key, "a number"), key);
}

std::optional<double> TomlReader::number_opt(std::string_view key) const {
    const toml::node* n = table_.get(key);
    if (!n) return std::nullopt;
    return as_number(*n, key);
}

std::optional<int> TomlReader::integer_opt(std::string_view key) const {
    const toml::node* n = table_.get(key);
    if (!n) return std::nullopt;
    auto i = n->as_integer();
    if (!i) fail(key, std::string("expected an integer, got ") + toml_type_name(*n));
    const std::int64_t v = i->get();
    if (v < -2147483647 || v > 2147483647) fail(key, "integer out of range");
    return static_cast<int>(v);
}

int TomlReader::integer(std::string_view key, int fallback) const {
    return integer_opt(key).value_or(fallback);
}

bool TomlReader::boolean(std::string_view key, bool fallback) const {
    const toml::node* n = table_.get(key);
    if (!n) return fallback;
    auto b = n->as_boolean();
    if (!b) fail(key, std::string("expected true or false, got ") + toml_type_name(*n));
    return b->get();
}

std::string TomlReader::string(std::string_view key, const std::string& fallback) const {
    const toml::node* n = table_.get(key);
    if (!n) return fallback;
    auto s = n->as_string();
    if (!s) fail(key, std::string("expected a string, got ") + toml_type_name(*n));
    return s->get();
}

std::string TomlReader::string(std::string_view key) const {
    const toml::node& n = required(key, "a string");
    auto s = n.as_string();
    if (!s) fail(key, std::string("expected a string, got ") + toml_type_name(n));
    return s->get();
}

Vec3 TomlReader::as_vec3(const toml::node& n, std::string_view key) const {
    auto a = n.as_array();
    if (!a || a->size() != 3)
        fail(key, std::string("expected an array of 3 numbers [x, y, z], got ") +
                      (a ? std::to_string(a->size()) + " elements" : toml_type_name(n)));
    double xyz[3];
    for (std::size_t k = 0; k < 3; ++k) {
        const toml::node& e = *a->get(k);
        if (!e.is_number())
            fail(key, std::string("element ") + std::to_string(k) + " is " + toml_type_name(e) +
                          ", expected a number");
        xyz[k] = as_number(e, key);
    }
    return {xyz[0], xyz[1], xyz[2]};
}

Vec3 TomlReader::vec3(std::string_view key, const Vec3& fallback) const {
    const toml::node* n = table_.get(key);
    return n ? as_vec3(*n, key) : fallback;
}

Vec3 TomlReader::vec3(std::string_view key) const {
    return as_vec3(required(key, "[x, y, z]"), key);
}

std::vector<double> TomlReader::numbers(std::string_view key, const std::vector<double>& fallback) const {
    const toml::node* n = table_.get(key);
    if (!n) return fallback;
    auto a = n->as_array();
    if (!a) fail(key, std::string("expected an array of numbers, got ") + toml_type_name(*n));
    std::vector<double> out;
    for (const auto& e : *a) {
        if (!e.is_number())
            fail(key, std::string("expected an array of numbers, found ") + toml_type_name(e));
        out.push_back(as_number(e, key));
    }
    return out;
}

std::vector<std::array<double, 2>>
TomlReader::pairs(std::string_view key, const std::vector<std::array<double, 2>>& fallback) const {
    const toml::node* n = table_.get(key);
    if (!n) return fallback;
    const auto* a = n->as_array();
    if (!a) fail(key, std::string("expected an array of [a, b] pairs, got ") + toml_type_name(*n));
    std::vector<std::array<double, 2>> out;
    for (const auto& e : *a) {
        const auto* pair = e.as_array();
        if (!pair || pair->size() != 2 || !(*pair)[0].is_number() || !(*pair)[1].is_number())
            fail(key, fmt::format("expected an array of [a, b] pairs of numbers; entry {} is not one",
                                  out.size()));
        out.push_back({as_number((*pair)[0], key), as_number((*pair)[1], key)});
    }
    return out;
}

std::vector<std::string> TomlReader::strings(std::string_view key,
                                             const std::vector<std::string>& fallback) const {
    const toml::node* n = table_.get(key);
    if (!n) return fallback;
    auto a = n->as_array();
    if (!a) fail(key, std::string("expected an array of strings, got ") + toml_type_name(*n));
    std::vector<std::string> out;
    for (const auto& e : *a) {
        auto s = e.as_string();
        if (!s) fail(key, std::string("expected an array of strings, found ") + toml_type_name(e));
        out.push_back(s->get());
    }
    return out;
}

std::vector<std::string> TomlReader::strings(std::string_view key) const {
    required(key, "an array of strings");
    return strings(key, {});
}

} // namespace ms::io
