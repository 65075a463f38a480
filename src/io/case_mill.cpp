// The mill tables of a case file and the checks that span tables.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "common/error.hpp"
#include "common/vec3.hpp"
#include "io/case_internal.hpp"
#include "io/case_keys.hpp"
#include "mill/charge.hpp"
#include "mill/mill_mesh.hpp"

namespace ms::io {

void add_table2_materials(CaseSpec& c) {
    // Densities of steel, PA6 (technyl) and PMMA (acrylic). The paper gives no
    // moduli; 1e8 Pa is the reduced stiffness DEM mill studies use (see
    // docs/case-format.md); Poisson ratios are handbook values.
    c.materials = {{"steel", 7850, 1e8, 0.30}, {"technyl", 1140, 1e8, 0.39}, {"acrylic", 1190, 1e8, 0.37}};
    auto pair = [](const char* a, const char* b, double e, double ms, double mk) {
        InteractionSpec in;
        in.material_a = a;
        in.material_b = b;
        in.values = dem::Interaction{e, ms, mk, 0.01, true};
        return in;
    };
    c.interactions = {pair("steel", "steel", 0.91, 0.43, 0.36), pair("steel", "acrylic", 0.44, 0.42, 0.38),
                      pair("steel", "technyl", 0.69, 0.23, 0.22)};
}

namespace {

const dem::Material* find_material(const CaseSpec& c, const std::string& name) {
    for (const auto& m : c.materials)
        if (m.name == name) return &m;
    return nullptr;
}

std::string mill_material(const CaseSpec& c, const TomlReader& r, const char* key,
                          const std::string& fallback) {
    const std::string name = r.string(key, fallback);
    if (!find_material(c, name)) {
        std::vector<std::string> names;
        for (const auto& m : c.materials)
            names.push_back(m.name);
        std::string msg = "unknown material '" + name + "'";
        if (auto s = closest_match(name, names); !s.empty())
            msg += "; did you mean '" + s + "'?";
        else
            msg += " (define it in [[materials]])";
        r.fail(key, msg);
    }
    return name;
}

/// The rules of one lifter table beyond its plain keys: one of the two
/// widths (a width the table gives replaces the other, inherited or default),
/// and a polyline profile excluding the trapezoid's keys. A row starts from
/// [mill.lifter]'s profile, polyline included.
void read_lifter_rules(const TomlReader& r, mill::LifterProfile& p, bool is_row) {
    if (r.has("top_width_m") && !r.has("base_width_m") && p.top_width_m > 0) p.base_width_m = 0;
    if (r.has("base_width_m") && !r.has("top_width_m") && p.base_width_m > 0) p.top_width_m = 0;
    if (p.base_width_m > 0 && p.top_width_m > 0)
        r.fail(r.has("top_width_m") ? "top_width_m" : "base_width_m",
               fmt::format("give one of base_width_m ({} m) and top_width_m ({} m), the other 0 or left out: "
                           "each fixes the other",
                           p.base_width_m, p.top_width_m));
    p.profile_polyline_m = r.pairs("profile_polyline_m", p.profile_polyline_m);
    if (!p.profile_polyline_m.empty()) {
        for (const char* key :
             {"height_m", "base_width_m", "top_width_m", "front_face_angle_deg", "back_face_angle_deg"})
            if (r.has(key))
                r.fail(key, is_row && !r.has("profile_polyline_m")
                                ? "does not apply: this row's profile is [mill.lifter]'s profile_polyline_m "
                                  "(give the row profile_polyline_m = [] for a trapezoid)"
                                : "does not apply with profile_polyline_m, which gives the whole profile");
    } else { // a trapezoid: one segment per face (a row may have inherited a polyline's counts)
        for (const char* key : {"profile_bf_segments", "profile_ff_segments"})
            if (r.has(key) && r.integer(key, 1) != 1)
                r.fail(key, "applies only with profile_polyline_m (the trapezoid has one segment per face)");
        p.profile_bf_segments = p.profile_ff_segments = 1;
    }
}

/// The Table 1 route: one ball size, the load mass from the fill by the table.
void parse_table_load(const TomlReader& r, const CaseSpec& c, MillCaseSpec& m) {
    mill::OperatingSpec& o = m.operating;
    // written to every resolved case at their defaults, which do nothing here
    const mill::OperatingSpec defaults;
    if (o.bulk_porosity != defaults.bulk_porosity)
        r.fail("bulk_porosity", "applies only with [[operating.charge]] (a polydisperse charge)");
    if (o.charge_mass_kg != defaults.charge_mass_kg)
        r.fail("charge_mass_kg", "applies only with [[operating.charge]] (a polydisperse charge)");
    if (o.table_fill.size() < 2) r.fail("table_fill", "needs at least 2 fill levels");
    if (o.table_fill.size() != o.table_mass_kg.size())
        r.fail("table_mass_kg", fmt::format("has {} values but table_fill has {}", o.table_mass_kg.size(),
                                            o.table_fill.size()));
    for (std::size_t i = 0; i < o.table_fill.size(); ++i) {
        if (i > 0 && !(o.table_fill[i] > o.table_fill[i - 1])) r.fail("table_fill", "must be increasing");
        if (!(o.table_mass_kg[i] > 0)) r.fail("table_mass_kg", "masses must be > 0");
    }
    if (!o.allow_fill_extrapolation &&
        (o.fill_frac < o.table_fill.front() - 1e-12 || o.fill_frac > o.table_fill.back() + 1e-12))
        r.fail("fill_frac", fmt::format("{} is outside the load-mass table [{}, {}]; extend "
                                        "operating.table_fill and operating.table_mass_kg, or set "
                                        "operating.allow_fill_extrapolation = true",
                                        o.fill_frac, o.table_fill.front(), o.table_fill.back()));
    const double material_density = find_material(c, m.ball_material)->density_kg_m3;
    o.ball_density_kg_m3 = r.number("ball_density_kg_m3", material_density);
    if (o.ball_density_kg_m3 != material_density)
        r.fail("ball_density_kg_m3", fmt::format("{} differs from the density of ball material '{}' ({}); "
                                                 "set it in [[materials]] only",
                                                 o.ball_density_kg_m3, m.ball_material, material_density));
}

/// [[operating.charge]]: the entries, each checked where it stands, then how
/// they share the load (mill/charge.hpp holds the rules).
void parse_charge(const TomlReader& r, const CaseSpec& c, mill::OperatingSpec& o) {
    for (const char* key : {"table_fill", "table_mass_kg", "table_diameter_m", "table_length_m",
                            "ball_diameter_m", "ball_density_kg_m3"})
        if (r.has(key))
            r.fail(key, "applies only to the Table 1 route (one ball size); with [[operating.charge]] the "
                        "entries give the sizes and fill_frac or charge_mass_kg the load");
    const std::vector<TomlReader> entries = r.array_of_tables("charge");
    if (entries.empty()) r.fail("charge", "needs at least one [[operating.charge]] entry");
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const TomlReader& cr = entries[i];
        mill::ChargeComponentSpec comp;
        read_plain_keys(cr, "operating.charge", &comp);
        comp.material = mill_material(c, cr, "material", comp.material);
        comp.density_kg_m3 = find_material(c, comp.material)->density_kg_m3;
        if (auto p = mill::charge_component_problem(comp, i)) cr.fail(p->key, p->message);
        o.charge.push_back(std::move(comp));
    }
    if (auto p = mill::charge_shares_problem(o)) {
        if (p->component)
            entries[*p->component].fail(p->key, p->message);
        else
            r.fail(p->key, p->message);
    }
}

} // namespace

MillCaseSpec parse_mill_tables(const TableFn& table, CaseSpec& c, const PathFn& resolve_path) {
    MillCaseSpec m;
    const bool has_charge = table("operating").has("charge");
    {
        const TomlReader r = table("mill");
        mill::MillGeometrySpec& g = m.geometry;
        read_plain_keys(r, "mill", &m);
        g.user_stl = r.strings("user_stl", {});
        for (auto& p : g.user_stl) {
            p = resolve_path(p);
            std::error_code ec; // a path the OS rejects (too long, ...) is "not found" too, not an exception
            if (!std::filesystem::is_regular_file(p, ec)) r.fail("user_stl", "STL file not found: " + p);
        }
        // a charge names a material per entry; the one ball material is the Table 1 route's
        if (!has_charge)
            m.ball_material = mill_material(c, r, "ball_material", m.ball_material);
        else if (r.has("ball_material"))
            r.fail("ball_material",
                   "does not apply with [[operating.charge]]: each entry names its material");
        m.ring_material = mill_material(c, r, "ring_material", m.ring_material);
        m.cover_material = mill_material(c, r, "cover_material", m.cover_material);

        const TomlReader lr = r.sub("lifter");
        read_plain_keys(lr, "mill.lifter", &m);
        read_lifter_rules(lr, g.lifter, false);
        if (g.lifter.profile_polyline_m.empty() && g.lifter.height_m >= 0.5 * g.diameter_m)
            lr.fail("height_m", "must be smaller than the mill radius");
        const std::vector<TomlReader> rows = r.array_of_tables("lifter_rows");
        for (const TomlReader& rr : rows) {
            mill::LifterProfile row = g.lifter; // a row's keys replace [mill.lifter]'s
            read_plain_keys(rr, "mill.lifter_rows", &row);
            read_lifter_rules(rr, row, true);
            g.lifter_rows.push_back(row);
        }
        try {
            (void)mill::build_profile(g); // every lifter, and the ring of them
        } catch (const mill::LinerError& e) {
            const mill::LinerProblem& p = e.problem();
            const std::string t = p.table();
            (t == "mill"          ? r
             : t == "mill.lifter" ? lr
                                  : rows.at(static_cast<std::size_t>(p.row)))
                .fail(p.key, p.message);
        }
    }
    {
        const TomlReader r = table("operating");
        mill::OperatingSpec& o = m.operating;
        read_plain_keys(r, "operating", &m);
        // 0.0396, the old default, is what case.resolved.toml of earlier runs
        // holds: those still parse (analyze, report, --resume)
        if (r.has("internal_volume_m3") && r.number("internal_volume_m3") != 0.0396)
            r.fail("internal_volume_m3",
                   "is no longer a key (it had no effect): the load mass comes from table_fill / "
                   "table_mass_kg (the paper's Table 1, which refers to its 0.0396 m3); the drum's own "
                   "internal volume is written to summary.json as internal_volume_m3");
        if (o.speed_frac > 1 && !o.allow_supercritical)
            r.fail("speed_frac",
                   fmt::format("{} is above the critical speed: the charge centrifuges against the "
                               "shell, and the load shape and the pulses of the analysis assume a "
                               "tumbling charge; set operating.allow_supercritical = true to run it "
                               "anyway",
                               o.speed_frac));
        if (has_charge)
            parse_charge(r, c, o);
        else
            parse_table_load(r, c, m);
    }
    {
        read_plain_keys(table("sensors"), "sensors", &m);
        const TomlReader sr = table("schedule");
        read_plain_keys(sr, "schedule", &m);
        const mill::ScheduleSpec& sc = m.schedule;
        if (sc.window_rel_stderr > 0 && sc.min_revolutions > sc.max_revolutions)
            sr.fail(sr.has("max_revolutions") ? "max_revolutions" : "min_revolutions",
                    fmt::format("min_revolutions = {} exceeds max_revolutions = {}: the sized window "
                                "(window_rel_stderr = {}) needs min <= max",
                                sc.min_revolutions, sc.max_revolutions, sc.window_rel_stderr));
        if (sc.window_rel_stderr > 0 && sc.min_revolutions < 2)
            sr.fail("min_revolutions", "a batch-means standard error needs at least 2 revolutions");
    }
    read_plain_keys(table("wear"), "wear", &m);
    return m;
}

void check_case_references(CaseSpec& c, const std::string& file) {
    // Particles touch particles of every particle material and every wall.
    std::set<std::string> particle_mats, wall_mats;
    std::map<std::string, std::string> wall_of_material;
    for (const auto& p : c.particles)
        particle_mats.insert(p.material);
    for (const auto& b : c.blocks)
        particle_mats.insert(b.material);
    for (const auto& w : c.walls) {
        wall_mats.insert(w.material);
        wall_of_material.emplace(w.material, "wall '" + w.name + "'");
    }
    if (c.mill) {
        if (c.mill->operating.charge.empty()) particle_mats.insert(c.mill->ball_material);
        for (const auto& comp : c.mill->operating.charge)
            particle_mats.insert(comp.material);
        wall_mats.insert(c.mill->ring_material);
        wall_mats.insert(c.mill->cover_material);
        wall_of_material.emplace(c.mill->ring_material, "the mill ring");
        wall_of_material.emplace(c.mill->cover_material, "the mill covers");
    }
    auto has_pair = [&](const std::string& a, const std::string& b) {
        return std::any_of(c.interactions.begin(), c.interactions.end(), [&](const InteractionSpec& in) {
            return (in.material_a == a && in.material_b == b) || (in.material_a == b && in.material_b == a);
        });
    };
    auto missing = [&](const std::string& a, const std::string& b, const std::string& why) {
        throw input_error(
            file, 0, "interactions",
            fmt::format("no [[interactions]] entry for materials [\"{}\", \"{}\"] ({}); add one with "
                        "restitution, mu_static, mu_dynamic",
                        a, b, why));
    };
    for (auto a = particle_mats.begin(); a != particle_mats.end(); ++a) {
        for (auto b = a; b != particle_mats.end(); ++b)
            if (!has_pair(*a, *b)) missing(*a, *b, "particles of both materials can touch");
        for (const auto& w : wall_mats)
            if (!has_pair(*a, w)) missing(*a, w, "'" + *a + "' particles can touch " + wall_of_material[w]);
    }
    bool any_rolling = false;
    for (const auto& in : c.interactions)
        any_rolling |= in.values.mu_rolling > 0;
    if (any_rolling && c.simulation.engine.rolling == dem::RollingModel::None)
        c.warnings.push_back(
            "mu_rolling is set in [[interactions]] but simulation.engine.rolling = \"none\": "
            "rolling resistance is off");
    if (particle_mats.empty() && !c.mill) c.warnings.push_back("the case has no particles");
    if (c.mill && c.mill->operating.speed_frac > 1)
        c.warnings.push_back(fmt::format(
            "operating.speed_frac = {} is above the critical speed (allowed by "
            "operating.allow_supercritical): the charge centrifuges against the shell, and the load "
            "shape and the pulses of the analysis assume a tumbling charge",
            c.mill->operating.speed_frac));
    if (c.mill && c.mill->operating.charge.empty()) {
        const auto& o = c.mill->operating;
        if (o.fill_frac < o.table_fill.front() - 1e-12 || o.fill_frac > o.table_fill.back() + 1e-12)
            c.warnings.push_back(
                fmt::format("operating.fill_frac = {} is outside the load-mass table [{}, {}] (allowed by "
                            "operating.allow_fill_extrapolation): its load mass is extrapolated linearly",
                            o.fill_frac, o.table_fill.front(), o.table_fill.back()));
    }
}

} // namespace ms::io
