// TOML case file -> CaseSpec. Order: syntax, schema (unknown keys), values
// and ranges table by table, then cross-references (material names, groups,
// interaction pairs). Every error names file, line and key.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "common/error.hpp"
#include "dem/model_list.hpp"
#include "io/case_internal.hpp"
#include "io/case_keys.hpp"
#include "io/case_schema.hpp"
#include "io/case_spec.hpp"
#include "io/toml_reader.hpp"

namespace fs = std::filesystem;

namespace ms::io {

// The names come from the engine's model lists (dem/model_list.hpp), in the enums' order.
const char* normal_model_name(dem::NormalModel m) {
    static const std::vector<std::string> names = dem::NormalModels::names();
    return names.at(static_cast<std::size_t>(m)).c_str();
}

const char* rolling_model_name(dem::RollingModel m) {
    static const std::vector<std::string> names = dem::RollingModels::names();
    return names.at(static_cast<std::size_t>(m)).c_str();
}

namespace {

const toml::table kEmptyTable;

void positive(const TomlReader& r, std::string_view key, double v) {
    if (!(v > 0)) r.fail(key, fmt::format("must be > 0, got {}", v));
}
void non_negative(const TomlReader& r, std::string_view key, double v) {
    if (v < 0) r.fail(key, fmt::format("must be >= 0, got {}", v));
}
/// A name that becomes CSV columns (groups.csv, particles_*.csv) and file
/// names (geometry/<group>.stl): letters, digits, '_', '-' and '.', starting
/// with a letter or digit, so that no reader splits it (',' or a newline), no
/// spreadsheet runs it as a formula ('=', '+', '-', '@' first) and no path
/// escapes its folder ('/').
void check_name(const TomlReader& r, std::string_view key, const std::string& name) {
    if (name.empty()) r.fail(key, "must not be empty");
    if (name.size() > 64)
        r.fail(key, fmt::format("'{}...' is longer than 64 characters", name.substr(0, 64)));
    for (std::size_t i = 0; i < name.size(); ++i) {
        const unsigned char ch = static_cast<unsigned char>(name[i]);
        const bool alnum = std::isalnum(ch) != 0 && ch < 128;
        if (alnum || (i > 0 && (ch == '_' || ch == '-' || ch == '.'))) continue;
        const std::string shown = ch == '\n'         ? "a newline"
                                  : std::isprint(ch) ? fmt::format("'{}'", name[i])
                                                     : fmt::format("byte 0x{:02x}", ch);
        r.fail(key, fmt::format("'{}': {} at position {} is not allowed; a name holds letters, digits, '_', "
                                "'-' and '.' and starts with a letter or digit (it becomes a CSV column "
                                "and a file name)",
                                name, shown, i + 1));
    }
}

Vec3 unit(const TomlReader& r, std::string_view key, const Vec3& v) {
    const double n = norm(v);
    if (!(n > 0)) r.fail(key, "must be a non-zero direction");
    // A vector already unit to rounding is kept as it is: normalizing
    // (1, 0, -1)/sqrt(2) again moves it by an ulp, so case.resolved.toml would
    // not parse back to itself and --resume would refuse the checkpoint.
    if (std::abs(n - 1) <= 4 * std::numeric_limits<double>::epsilon()) return v;
    return v / n;
}

/// One of `names` (the text of the key), with "did you mean" and the valid list.
int choice(const TomlReader& r, std::string_view key, const std::string& value,
           const std::vector<std::string>& names) {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == value) return static_cast<int>(i);
    std::string msg = "unknown value '" + value + "'";
    if (auto s = closest_match(value, names); !s.empty()) msg += "; did you mean '" + s + "'?";
    msg += " (valid: ";
    for (std::size_t i = 0; i < names.size(); ++i)
        msg += (i ? ", " : "") + names[i];
    r.fail(key, msg + ")");
}

struct Parser {
    const toml::table& root;
    std::string file;
    std::string dir; // absolute directory of the case file
    std::vector<std::string> overridden;
    CaseSpec spec;

    TomlReader table(const std::string& name) const {
        const toml::table* t = root.get_as<toml::table>(name);
        return TomlReader(t ? *t : kEmptyTable, file, name, &overridden);
    }
    std::vector<TomlReader> array(const std::string& name) const {
        std::vector<TomlReader> out;
        if (const toml::array* a = root.get_as<toml::array>(name)) {
            std::size_t i = 0;
            for (const auto& e : *a)
                out.emplace_back(*e.as_table(), file, name + "[" + std::to_string(i++) + "]", &overridden);
        }
        return out;
    }
    std::string resolve_path(const std::string& p) const {
        fs::path path(p);
        if (path.is_relative()) path = fs::path(dir) / path;
        return path.lexically_normal().string();
    }

    void simulation();
    void materials();
    void interactions();
    void particles();
    void blocks();
    void walls();
    void output();
    void mill();
    void cross_checks();
};

void Parser::simulation() {
    const TomlReader r = table("simulation");
    SimulationSpec& s = spec.simulation;
    read_plain_keys(r, "simulation", &s);
    const bool is_mill = root.contains("mill");
    if (is_mill) {
        // A mill run ends after schedule.revolutions analysis revolutions; an
        // end time that it would not honour is refused (0, as older resolved
        // cases wrote, means none).
        s.end_time_s = r.number("end_time_s", 0);
        if (s.end_time_s != 0)
            r.fail("end_time_s",
                   "does not apply to a mill case: its run ends after the schedule (settle_s, ramp_s, the "
                   "steady state, then schedule.revolutions revolutions of analysis window); for a short "
                   "trial give fewer [schedule] revolutions, e.g. --set schedule.revolutions=1");
    } else {
        s.end_time_s = r.number("end_time_s");
        positive(r, "end_time_s", s.end_time_s);
    }
    s.engine.normal = static_cast<dem::NormalModel>(
        choice(r, "normal_model", r.string("normal_model", "hertz_mindlin"), dem::NormalModels::names()));
    s.engine.rolling = static_cast<dem::RollingModel>(
        choice(r, "rolling_model", r.string("rolling_model", is_mill ? "epsd" : "none"),
               dem::RollingModels::names()));
    s.engine.uniform_hertz_damping_formula =
        choice(r, "hertz_damping", r.string("hertz_damping", "calibrated"), {"calibrated", "formula"}) == 1;
    s.engine.torque_axis_dir = unit(r, "torque_axis_dir", s.engine.torque_axis_dir);
}

void Parser::materials() {
    std::set<std::string> seen;
    for (const TomlReader& r : array("materials")) {
        dem::Material m;
        read_plain_keys(r, "materials", &m);
        check_name(r, "name", m.name);
        if (!seen.insert(m.name).second) r.fail("name", "material '" + m.name + "' is defined twice");
        spec.materials.push_back(m);
    }
}

std::vector<std::string> material_names(const CaseSpec& c) {
    std::vector<std::string> out;
    for (const auto& m : c.materials)
        out.push_back(m.name);
    return out;
}

/// The name of a defined material (did-you-mean otherwise).
std::string material_ref(const CaseSpec& c, const TomlReader& r, std::string_view key,
                         const std::string& name) {
    const auto names = material_names(c);
    if (std::find(names.begin(), names.end(), name) != names.end()) return name;
    std::string msg = "unknown material '" + name + "'";
    if (auto s = closest_match(name, names); !s.empty())
        msg += "; did you mean '" + s + "'?";
    else if (names.empty())
        msg += "; no [[materials]] are defined";
    else {
        msg += " (defined: ";
        for (std::size_t i = 0; i < names.size(); ++i)
            msg += (i ? ", " : "") + names[i];
        msg += ")";
    }
    r.fail(key, msg);
}

void Parser::interactions() {
    for (const TomlReader& r : array("interactions")) {
        InteractionSpec in;
        const auto pair = r.strings("materials");
        if (pair.size() != 2)
            r.fail("materials", "expected two material names, e.g. [\"steel\", \"technyl\"]");
        in.material_a = material_ref(spec, r, "materials", pair[0]);
        in.material_b = material_ref(spec, r, "materials", pair[1]);
        for (const auto& other : spec.interactions)
            if ((other.material_a == in.material_a && other.material_b == in.material_b) ||
                (other.material_a == in.material_b && other.material_b == in.material_a))
                r.fail("materials", "pair '" + in.material_a + "'-'" + in.material_b + "' is given twice");
        read_plain_keys(r, "interactions", &in);
        dem::Interaction& v = in.values;
        v.mu_dynamic = r.number("mu_dynamic", v.mu_static);
        non_negative(r, "mu_dynamic", v.mu_dynamic);
        if (v.mu_dynamic > v.mu_static)
            r.fail("mu_dynamic",
                   fmt::format("must not exceed mu_static ({} > {})", v.mu_dynamic, v.mu_static));
        v.set = true;
        spec.interactions.push_back(in);
    }
}

void Parser::particles() {
    for (const TomlReader& r : array("particles")) {
        ParticleSpec p;
        read_plain_keys(r, "particles", &p);
        p.material = material_ref(spec, r, "material", p.material);
        spec.particles.push_back(p);
    }
}

void Parser::blocks() {
    for (const TomlReader& r : array("blocks")) {
        BlockSpec b;
        read_plain_keys(r, "blocks", &b);
        b.material = material_ref(spec, r, "material", b.material);
        if (r.has("radius_m")) {
            if (r.has("radius_min_m") || r.has("radius_max_m"))
                r.fail("radius_m", "give either radius_m or radius_min_m/radius_max_m, not both");
            b.radius_min_m = b.radius_max_m = r.number("radius_m");
            positive(r, "radius_m", b.radius_min_m);
        } else {
            if (!r.has("radius_min_m") && !r.has("radius_max_m"))
                r.fail("radius_m", "missing required value: radius_m, or radius_min_m and radius_max_m");
            b.radius_min_m = r.number("radius_min_m");
            positive(r, "radius_min_m", b.radius_min_m);
            b.radius_max_m = r.number("radius_max_m");
            if (b.radius_max_m < b.radius_min_m)
                r.fail("radius_max_m",
                       fmt::format("must be >= radius_min_m ({} < {})", b.radius_max_m, b.radius_min_m));
        }
        for (int k = 0; k < 3; ++k)
            if (b.max_corner_m[k] - b.min_corner_m[k] < 2 * b.radius_max_m)
                r.fail("max_corner_m",
                       fmt::format("box is too small for one particle of radius {} m along axis {}",
                                   b.radius_max_m, "xyz"[k]));
        b.arrangement = static_cast<Arrangement>(
            choice(r, "arrangement", r.string("arrangement", "lattice"), {"lattice", "random"}));
        if (b.arrangement == Arrangement::Random) {
            if (r.has("spacing_m")) r.fail("spacing_m", "applies only to arrangement = \"lattice\"");
            b.count = r.integer("count", 0);
            if (!r.has("count")) r.fail("count", "missing required value: a random block needs count");
            positive(r, "count", b.count);
        } else {
            b.count = r.integer("count", 0);
            non_negative(r, "count", b.count);
            b.spacing_m = r.number("spacing_m", 2.02 * b.radius_max_m);
            if (b.spacing_m < 2 * b.radius_max_m)
                r.fail("spacing_m",
                       fmt::format("must be >= 2 radius_max_m = {} m or the lattice overlaps, got {}",
                                   2 * b.radius_max_m, b.spacing_m));
        }
        spec.blocks.push_back(b);
    }
}

void Parser::walls() {
    std::set<std::string> names, groups;
    for (const TomlReader& r : array("walls")) {
        WallSpec w;
        read_plain_keys(r, "walls", &w);
        check_name(r, "name", w.name);
        if (!names.insert(w.name).second) r.fail("name", "wall '" + w.name + "' is defined twice");
        w.type = static_cast<WallType>(choice(r, "type", r.string("type"), {"plane", "stl"}));
        w.material = material_ref(spec, r, "material", w.material);
        const std::vector<std::string> plane_keys{"point_m", "normal"}, stl_keys{"file", "scale", "group"};
        for (const auto& k : w.type == WallType::Plane ? stl_keys : plane_keys)
            if (r.has(k))
                r.fail(k, std::string("applies only to type = \"") +
                              (w.type == WallType::Plane ? "stl" : "plane") + "\"");
        if (w.type == WallType::Plane) {
            w.point_m = r.vec3("point_m");
            w.normal = unit(r, "normal", r.vec3("normal"));
            w.group = w.name;
        } else {
            w.file = resolve_path(r.string("file"));
            std::error_code ec; // a path the OS rejects (too long, ...) is "not found" too, not an exception
            if (!fs::is_regular_file(w.file, ec)) r.fail("file", "STL file not found: " + w.file);
            w.scale = r.number("scale", 1.0);
            positive(r, "scale", w.scale);
            w.group = r.string("group", w.name);
            check_name(r, "group", w.group);
        }
        if (!groups.insert(w.group).second)
            r.fail(w.type == WallType::Stl && r.has("group") ? "group" : "name",
                   "wall group '" + w.group + "' is used by two walls; each wall has its own group");
        if (const toml::table* rot = r.table().get_as<toml::table>("rotation")) {
            const TomlReader rr(*rot, file, r.prefix() + ".rotation", &overridden);
            dem::Kinematics& k = w.rotation;
            read_plain_keys(rr, "walls.rotation", &k);
            k.axis_dir = unit(rr, "axis_dir", k.axis_dir);
            k.ramp_end_s = rr.number("ramp_end_s", k.ramp_start_s);
            if (k.ramp_end_s < k.ramp_start_s)
                rr.fail("ramp_end_s",
                        fmt::format("must be >= ramp_start_s ({} < {})", k.ramp_end_s, k.ramp_start_s));
        }
        spec.walls.push_back(w);
    }
}

void Parser::output() {
    read_plain_keys(table("output"), "output", &spec.output);
}

} // namespace

CaseSpec parse_case(const std::string& toml_text, const std::string& path,
                    const std::vector<Override>& overrides) {
    toml::table root;
    try {
        root = toml::parse(toml_text, path);
    } catch (const toml::parse_error& e) {
        throw input_error(path, static_cast<long>(e.source().begin.line), "",
                          "TOML syntax error: " + std::string(e.description()));
    }
    Parser p{root, path, fs::absolute(fs::path(path)).parent_path().lexically_normal().string(), {}, {}};
    for (const auto& [key, value] : overrides) {
        p.overridden.push_back(key);
        for (std::string& k : apply_toml_override(root, key, value))
            if (k != key) p.overridden.push_back(std::move(k));
    }
    check_case_schema(root, path, p.overridden);
    p.spec.source_path = path;
    p.spec.source_dir = p.dir;
    p.simulation();
    if (root.contains("mill") && !root.contains("materials") && !root.contains("interactions"))
        add_table2_materials(p.spec);
    else
        p.materials();
    p.interactions();
    p.particles();
    p.blocks();
    p.walls();
    p.output();
    const std::vector<std::string> mill_tables{"operating", "sensors", "schedule"};
    if (root.contains("mill")) {
        p.spec.mill = parse_mill_tables([&](const std::string& name) { return p.table(name); }, p.spec,
                                        [&](const std::string& rel) { return p.resolve_path(rel); });
    } else {
        for (const auto& t : mill_tables)
            if (root.contains(t)) {
                for (const auto& key : p.overridden)
                    if (key.rfind(t + ".", 0) == 0)
                        throw input_error("command line", 0, key,
                                          "applies only to a mill case; " + path + " has no [mill] table");
                const TomlReader top(root, path, "", &p.overridden);
                top.fail(t, "[" + t + "] applies only to a mill case; add a [mill] table");
            }
    }
    check_case_references(p.spec, path);
    return p.spec;
}

CaseSpec load_case(const std::string& path, const std::vector<Override>& overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        const int err = errno; // what the failed open left
        std::error_code ec;
        const std::string why = fs::is_directory(path, ec) ? "it is a folder" : std::strerror(err);
        throw Error(fmt::format("{}: cannot open case file: {}", path, why));
    }
    std::ostringstream text;
    text << in.rdbuf();
    return parse_case(text.str(), path, overrides);
}

void apply_override(CaseSpec& c, const Override& o) {
    const std::string text = resolved_toml(c);
    std::vector<std::string> warnings = c.warnings;
    const std::string source = c.source_path;
    c = parse_case(text, c.source_dir + "/case.resolved.toml", {o});
    c.source_path = source;
}

Override speed_override(double speed_frac) {
    return {"operating.speed_frac", fmt::format("{}", speed_frac)};
}
Override fill_override(double fill_frac) {
    return {"operating.fill_frac", fmt::format("{}", fill_frac)};
}

} // namespace ms::io
