// Case-file parsing: every class of bad input gives a message naming file,
// line and key; the resolved case parses back to the same spec.
#include <gtest/gtest.h>

#include "mill/operating.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "common/csv_table.hpp"

#include "common/error.hpp"
#include "io/case_keys.hpp"
#include "io/case_schema.hpp"
#include "io/case_spec.hpp"
#include "io/file_util.hpp"

using namespace ms;
using namespace ms::io;
namespace fs = std::filesystem;

namespace {

const std::string kMaterials = R"(
[[materials]]
name = "steel"
density_kg_m3 = 7800
youngs_modulus_pa = 1e8

[[materials]]
name = "acrylic"
density_kg_m3 = 1190
youngs_modulus_pa = 1e8
poisson_ratio = 0.37

[[interactions]]
materials = ["steel", "steel"]
restitution = 0.9
mu_static = 0.4

[[interactions]]
materials = ["steel", "acrylic"]
restitution = 0.5
mu_static = 0.4
mu_dynamic = 0.3
)";

const std::string kParticleAndFloor = R"(
[[particles]]
position_m = [0, 0.1, 0]
radius_m = 0.01
material = "steel"

[[walls]]
name = "floor"
type = "plane"
material = "acrylic"
point_m = [0, 0, 0]
normal = [0, 1, 0]
)";

std::string valid_case() {
    return "[simulation]\nend_time_s = 0.1\n" + kMaterials + kParticleAndFloor;
}

/// The message of the ms::Error parse_case throws (fails the test if none).
std::string error_of(const std::string& text, const std::vector<Override>& ov = {}) {
    try {
        parse_case(text, "case.toml", ov);
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return {};
}

/// Line number (1-based) of the first line containing `needle`.
int line_of(const std::string& text, const std::string& needle) {
    const auto pos = text.find(needle);
    EXPECT_NE(pos, std::string::npos) << needle;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

void expect_located(const std::string& msg, const std::string& text, const std::string& needle,
                    const std::string& key) {
    EXPECT_NE(msg.find("case.toml:" + std::to_string(line_of(text, needle)) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find("key '" + key + "'"), std::string::npos) << msg;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return s.replace(pos, from.size(), to);
}

} // namespace

TEST(CaseParser, ValidCaseFillsDefaults) {
    const CaseSpec c = parse_case(valid_case(), "case.toml");
    EXPECT_EQ(c.simulation.end_time_s, 0.1);
    EXPECT_EQ(c.simulation.engine.rayleigh_fraction, 0.2);
    EXPECT_EQ(c.simulation.engine.normal, dem::NormalModel::HertzMindlin);
    EXPECT_EQ(c.simulation.engine.rolling, dem::RollingModel::None);
    ASSERT_EQ(c.materials.size(), 2u);
    EXPECT_EQ(c.materials[0].poisson_ratio, 0.3);
    EXPECT_EQ(c.interactions[0].values.mu_dynamic, 0.4); // defaults to mu_static
    EXPECT_EQ(c.interactions[0].values.mu_rolling, 0.0);
    ASSERT_EQ(c.walls.size(), 1u);
    EXPECT_EQ(c.walls[0].group, "floor");
    EXPECT_FALSE(c.mill);
}

TEST(CaseParser, UnknownKeySuggestsTheClosest) {
    const std::string text = replace(valid_case(), "end_time_s = 0.1", "end_tme_s = 0.1");
    const std::string msg = error_of(text);
    expect_located(msg, text, "end_tme_s", "simulation.end_tme_s");
    EXPECT_NE(msg.find("did you mean 'end_time_s'?"), std::string::npos) << msg;
}

TEST(CaseParser, UnknownKeyInArrayTableNamesTheElement) {
    const std::string text = replace(valid_case(), "radius_m = 0.01", "radius_mm = 0.01");
    const std::string msg = error_of(text);
    expect_located(msg, text, "radius_mm", "particles[0].radius_mm");
    EXPECT_NE(msg.find("did you mean 'radius_m'?"), std::string::npos) << msg;
}

TEST(CaseParser, UnknownTableAndMisplacedKey) {
    const std::string t1 = replace(valid_case(), "[simulation]", "[simulaton]");
    const std::string m1 = error_of(t1);
    EXPECT_NE(m1.find("did you mean 'simulation'?"), std::string::npos) << m1;
    const std::string t2 = valid_case() + "\n[output]\nend_time_s = 1\n";
    const std::string m2 = error_of(t2);
    EXPECT_NE(m2.find("belongs in [simulation]"), std::string::npos) << m2;
    EXPECT_NE(m2.find("output.end_time_s"), std::string::npos) << m2;
}

TEST(CaseParser, TableWhereArrayOfTablesExpected) {
    const std::string text = replace(valid_case(), "[[particles]]", "[particles]");
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find("expected [[particles]]"), std::string::npos) << msg;
}

TEST(CaseParser, WrongType) {
    const std::string text = replace(valid_case(), "radius_m = 0.01", "radius_m = \"big\"");
    const std::string msg = error_of(text);
    expect_located(msg, text, "radius_m = \"big\"", "particles[0].radius_m");
    EXPECT_NE(msg.find("expected a number, got a string"), std::string::npos) << msg;

    const std::string t2 = replace(valid_case(), "position_m = [0, 0.1, 0]", "position_m = [0, 0.1]");
    EXPECT_NE(error_of(t2).find("expected an array of 3 numbers"), std::string::npos);
}

TEST(CaseParser, MissingRequiredValueNamesTheTable) {
    const std::string text = replace(valid_case(), "radius_m = 0.01\n", "");
    const std::string msg = error_of(text);
    expect_located(msg, text, "[[particles]]", "particles[0].radius_m");
    EXPECT_NE(msg.find("missing required value"), std::string::npos) << msg;
    const std::string t2 = replace(valid_case(), "end_time_s = 0.1", "");
    EXPECT_NE(error_of(t2).find("key 'simulation.end_time_s': missing required value"), std::string::npos);
}

struct ImpossibleValue {
    std::string from, to, key, expect;
};

TEST(CaseParser, PhysicallyImpossibleValues) {
    const std::vector<ImpossibleValue> cases = {
        {"radius_m = 0.01", "radius_m = -0.01", "particles[0].radius_m", "must be > 0"},
        {"youngs_modulus_pa = 1e8\n\n[[materials]]", "youngs_modulus_pa = -1e8\n\n[[materials]]",
         "materials[0].youngs_modulus_pa", "must be > 0"},
        {"density_kg_m3 = 7800", "density_kg_m3 = 0", "materials[0].density_kg_m3", "must be > 0"},
        {"restitution = 0.9", "restitution = 0", "interactions[0].restitution", "must be in (0, 1]"},
        {"restitution = 0.9", "restitution = 1.2", "interactions[0].restitution", "must be in (0, 1]"},
        {"mu_static = 0.4\n\n", "mu_static = -0.1\n\n", "interactions[0].mu_static", "must be >= 0"},
        {"mu_dynamic = 0.3", "mu_dynamic = 0.5", "interactions[1].mu_dynamic", "must not exceed mu_static"},
        {"poisson_ratio = 0.37", "poisson_ratio = 0.5", "materials[1].poisson_ratio", "must be in (-1, 0.5)"},
        {"poisson_ratio = 0.37", "poisson_ratio = -1", "materials[1].poisson_ratio", "must be in (-1, 0.5)"},
        {"end_time_s = 0.1", "end_time_s = 0", "simulation.end_time_s", "must be > 0"},
        {"normal = [0, 1, 0]", "normal = [0, 0, 0]", "walls[0].normal", "non-zero direction"},
    };
    for (const auto& c : cases) {
        const std::string text = replace(valid_case(), c.from, c.to);
        const std::string msg = error_of(text);
        expect_located(msg, text, c.to, c.key);
        EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    }
}

TEST(CaseParser, UnknownNamesAreReportedWithTheValidOnes) {
    const std::string t1 =
        replace(valid_case(), "material = \"steel\"\n\n[[walls]]", "material = \"steal\"\n\n[[walls]]");
    const std::string m1 = error_of(t1);
    expect_located(m1, t1, "material = \"steal\"", "particles[0].material");
    EXPECT_NE(m1.find("did you mean 'steel'?"), std::string::npos) << m1;

    const std::string t2 =
        replace(valid_case(), "end_time_s = 0.1", "end_time_s = 0.1\nnormal_model = \"hooke\"");
    const std::string m2 = error_of(t2);
    expect_located(m2, t2, "normal_model", "simulation.normal_model");
    EXPECT_NE(m2.find("valid: hertz_mindlin, linear_hysteretic"), std::string::npos) << m2;

    const std::string t3 =
        replace(valid_case(), "end_time_s = 0.1", "end_time_s = 0.1\nrolling_model = \"epsd2\"");
    EXPECT_NE(error_of(t3).find("did you mean 'epsd'?"), std::string::npos);
}

TEST(CaseParser, MissingInteractionPair) {
    const std::string text =
        replace(valid_case(),
                "[[interactions]]\nmaterials = [\"steel\", \"acrylic\"]\nrestitution = 0.5\nmu_static = "
                "0.4\nmu_dynamic = 0.3\n",
                "");
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find("no [[interactions]] entry for materials [\"steel\", \"acrylic\"]"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("wall 'floor'"), std::string::npos) << msg;
}

TEST(CaseParser, DuplicatesAreRejected) {
    const std::string t1 = valid_case() +
                           "\n[[interactions]]\nmaterials = [\"acrylic\", \"steel\"]\nrestitution = "
                           "0.5\nmu_static = 0.1\n";
    EXPECT_NE(error_of(t1).find("is given twice"), std::string::npos);
    const std::string t2 =
        valid_case() +
        "\n[[walls]]\nname = \"floor\"\ntype = \"plane\"\nmaterial = \"acrylic\"\npoint_m = [0, "
        "0, 0]\nnormal = [1, 0, 0]\n";
    EXPECT_NE(error_of(t2).find("defined twice"), std::string::npos);
}

TEST(CaseParser, TomlSyntaxErrorHasFileAndLine) {
    const std::string text = valid_case() + "\n[output]\nvtk_interval_s = = 1\n";
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find("case.toml:" + std::to_string(line_of(text, "= = 1")) + ":"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
}

TEST(CaseParser, StlWallChecks) {
    const std::string wall = "\n[[walls]]\nname = \"drum\"\ntype = \"stl\"\nmaterial = \"acrylic\"\nfile = "
                             "\"no-such.stl\"\n";
    const std::string text = valid_case() + wall;
    const std::string msg = error_of(text);
    expect_located(msg, text, "no-such.stl", "walls[1].file");
    EXPECT_NE(msg.find("STL file not found"), std::string::npos) << msg;
    const std::string t2 = valid_case() + replace(wall, "file = \"no-such.stl\"", "normal = [0, 1, 0]");
    EXPECT_NE(error_of(t2).find("applies only to type = \"plane\""), std::string::npos);
}

TEST(CaseParser, BlockChecks) {
    const std::string block = "\n[[blocks]]\nmaterial = \"steel\"\nradius_m = 0.01\nmin_corner_m = [0, 0, "
                              "0]\nmax_corner_m = [0.1, 0.1, 0.1]\narrangement = \"random\"\n";
    EXPECT_NE(error_of(valid_case() + block).find("a random block needs count"), std::string::npos);
    const std::string lattice = replace(block, "arrangement = \"random\"", "spacing_m = 0.015");
    EXPECT_NE(error_of(valid_case() + lattice).find("or the lattice overlaps"), std::string::npos);
    const std::string small =
        replace(block, "max_corner_m = [0.1, 0.1, 0.1]", "max_corner_m = [0.1, 0.015, 0.1]");
    EXPECT_NE(error_of(valid_case() + small).find("box is too small"), std::string::npos);
    const CaseSpec c =
        parse_case(valid_case() + replace(block, "arrangement = \"random\"", "count = 5"), "case.toml");
    EXPECT_DOUBLE_EQ(c.blocks[0].spacing_m, 0.0202);
}

TEST(CaseParser, OverridesAreValidatedAndReportedAsCommandLine) {
    const CaseSpec c = parse_case(valid_case(), "case.toml", {{"simulation.end_time_s", "0.25"}});
    EXPECT_EQ(c.simulation.end_time_s, 0.25);
    const std::string msg = error_of(valid_case(), {{"simulation.end_time_s", "-1"}});
    EXPECT_NE(msg.find("command line: key 'simulation.end_time_s': must be > 0"), std::string::npos) << msg;
    const std::string m2 = error_of(valid_case(), {{"simulation.end_tim_s", "1"}});
    EXPECT_NE(m2.find("did you mean 'end_time_s'?"), std::string::npos) << m2;
    // an unknown key or table given with --set is the command line's, not the file's
    EXPECT_EQ(m2.rfind("command line: key 'simulation.end_tim_s'", 0), 0u) << m2;
    const std::string m3 = error_of(valid_case(), {{"simulaton.end_time_s", "1"}});
    EXPECT_EQ(m3.rfind("command line: key 'simulaton'", 0), 0u) << m3;
    // a bare word is taken as a string
    const CaseSpec c2 =
        parse_case(valid_case(), "case.toml", {{"simulation.normal_model", "linear_hysteretic"}});
    EXPECT_EQ(c2.simulation.engine.normal, dem::NormalModel::LinearHysteretic);
}

TEST(CaseParser, OverridesPickElementsOfArraysOfTables) {
    // by name, all of them, and an interaction by its pair in either order
    const CaseSpec a =
        parse_case(valid_case(), "case.toml", {{"materials.acrylic.youngs_modulus_pa", "3e9"}});
    EXPECT_EQ(a.materials[1].youngs_modulus_pa, 3e9);
    EXPECT_NE(a.materials[0].youngs_modulus_pa, 3e9);
    const CaseSpec b = parse_case(valid_case(), "case.toml", {{"materials.*.youngs_modulus_pa", "1e9"}});
    for (const auto& m : b.materials)
        EXPECT_EQ(m.youngs_modulus_pa, 1e9) << m.name;
    const CaseSpec c =
        parse_case(valid_case(), "case.toml", {{"interactions.acrylic:steel.restitution", "0.5"}});
    EXPECT_EQ(c.interactions[1].values.restitution, 0.5);
    EXPECT_NE(c.interactions[0].values.restitution, 0.5);
    // a bad value set this way is the command line's, named as the readers name it
    const std::string m1 = error_of(valid_case(), {{"materials.steel.youngs_modulus_pa", "-1"}});
    EXPECT_EQ(m1.rfind("command line: key 'materials[0].youngs_modulus_pa'", 0), 0u) << m1;
    const std::string m2 = error_of(valid_case(), {{"materials.copper.youngs_modulus_pa", "1e9"}});
    EXPECT_NE(m2.find("no element of [[materials]] is 'copper' (the case has: steel, acrylic)"),
              std::string::npos)
        << m2;
    const std::string m3 = error_of(valid_case(), {{"materials.youngs_modulus_pa", "1e9"}});
    EXPECT_NE(m3.find("name an element and a key"), std::string::npos) << m3;
    const std::string m4 = error_of(valid_case(), {{"materials.steel.youngs_modulu_pa", "1e9"}});
    EXPECT_NE(m4.find("did you mean 'youngs_modulus_pa'"), std::string::npos) << m4;
    // a mill case on Table 2's built-in materials has no [[materials]] to edit
    const std::string m5 = error_of("[mill]\n", {{"materials.*.youngs_modulus_pa", "1e9"}});
    EXPECT_NE(m5.find("the case has no [[materials]]"), std::string::npos) << m5;
}

TEST(CaseParser, ResolvedTomlRoundTrip) {
    const std::string block = "\n[[blocks]]\nmaterial = \"steel\"\nradius_min_m = 0.004\nradius_max_m = "
                              "0.0061\nmin_corner_m = [0, 0.05, 0]\nmax_corner_m = [0.1, 0.1, "
                              "0.1]\narrangement = \"random\"\ncount = 20\nseed = 9\n";
    const std::string rot = "[walls.rotation]\naxis_dir = [0, 0, 2]\nomega_rad_s = 0.1\nramp_end_s = 0.3\n";
    const CaseSpec a = parse_case(valid_case() + rot + block, "case.toml");
    const std::string ra = resolved_toml(a);
    const CaseSpec b = parse_case(ra, "case.toml");
    EXPECT_EQ(ra, resolved_toml(b));
    EXPECT_EQ(b.blocks[0].radius_max_m, 0.0061);
    EXPECT_EQ(b.walls[0].rotation.axis_dir.z, 1.0);
    EXPECT_EQ(b.walls[0].rotation.ramp_end_s, 0.3);
    EXPECT_EQ(b.simulation.engine.gravity.y, -9.81);
}

TEST(CaseParser, MillCaseDefaultsAndOverrides) {
    const CaseSpec c = parse_case("[mill]\n", "mill.toml", {speed_override(0.6), fill_override(0.35)});
    ASSERT_TRUE(c.mill);
    EXPECT_EQ(c.mill->operating.speed_frac, 0.6);
    EXPECT_EQ(c.mill->operating.fill_frac, 0.35);
    EXPECT_EQ(c.mill->geometry.n_lifters, 30);
    EXPECT_EQ(c.simulation.engine.rolling, dem::RollingModel::EPSD);
    ASSERT_EQ(c.materials.size(), 3u); // Table 2
    ASSERT_EQ(c.interactions.size(), 3u);
    EXPECT_EQ(c.interactions[0].values.restitution, 0.91);
    EXPECT_EQ(c.mill->operating.ball_density_kg_m3, c.materials[0].density_kg_m3);
    const CaseSpec back = parse_case(resolved_toml(c), "mill.toml");
    EXPECT_EQ(resolved_toml(back), resolved_toml(c));

    CaseSpec d = c;
    apply_override(d, {"operating.speed_frac", "0.9"});
    EXPECT_EQ(d.mill->operating.speed_frac, 0.9);
    EXPECT_EQ(d.source_path, "mill.toml");
}

TEST(CaseParser, MillCaseBadValues) {
    EXPECT_NE(error_of("[mill]\n[operating]\nfill_frac = 0.6\n").find("outside the load-mass table"),
              std::string::npos);
    // asked for: the end segment of Table 1 extended (83.24 + 4 x 4.625 kg at 50 % fill)
    const CaseSpec x =
        parse_case("[mill]\n[operating]\nfill_frac = 0.5\nallow_fill_extrapolation = true\n", "x.toml");
    EXPECT_TRUE(x.mill->operating.allow_fill_extrapolation);
    EXPECT_NE(resolved_toml(x).find("allow_fill_extrapolation = true"), std::string::npos);
    EXPECT_NEAR(mill::load_mass_kg(x.mill->operating), 83.24 + 2 * (83.24 - 78.61), 1e-9);
    // 0 liner segments: automatic, facets of at most 1.5 degrees
    EXPECT_EQ(parse_case("[mill]\nliner_segments = 0\n", "x.toml").mill->geometry.liner_segments, 0);
    EXPECT_NE(error_of("[mill]\nring_material = \"tecnyl\"\n").find("did you mean 'technyl'?"),
              std::string::npos);
    EXPECT_NE(error_of("[mill]\n[mill.lifter]\nfront_face_angle_deg = 95\n")
                  .find("mill.lifter.front_face_angle_deg"),
              std::string::npos);
    EXPECT_NE(
        error_of(valid_case() + "\n[operating]\nspeed_frac = 0.7\n").find("applies only to a mill case"),
        std::string::npos);
}

// Every shipped case file parses and round-trips through case.resolved.toml.
// The list is the folder's content, not a hand-kept list, and the cases the
// README, the tests and docs name must be there: a missing or renamed file
// fails here instead of being skipped.
TEST(CaseParser, ShippedCasesParse) {
    const fs::path dir = fs::path(MILLSENSE_SOURCE_DIR) / "cases";
    std::set<std::string> seen;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().extension() != ".toml") continue;
        const std::string text = ms::read_file(e.path());
        if (text.find("\n[sweep]") != std::string::npos || text.rfind("[sweep]", 0) == 0)
            continue; // a sweep file: parsed by SweepSpec.PresetsParse
        SCOPED_TRACE(e.path().string());
        const CaseSpec c = load_case(e.path().string());
        EXPECT_EQ(resolved_toml(parse_case(resolved_toml(c), e.path().string())), resolved_toml(c));
        seen.insert(e.path().filename().string());
    }
    for (const char* name : {"box-drop.toml", "rotating-drum-small.toml", "setupd100.toml", "quick.toml",
                             "quick-stiff.toml", "tiny.toml"})
        EXPECT_TRUE(seen.count(name)) << "cases/" << name << " is missing";
}

// Names become CSV columns and file names: a character that a CSV reader
// would split on, a spreadsheet would run or a path would follow is refused
// with the key's file:line.
TEST(CaseParser, NamesThatWouldBreakACsvAreRefused) {
    for (const std::string bad : {"fl,oor", "fl\"oor", "=HYPERLINK(x)", "+1", "-floor", "@x", "a/b", "a b"}) {
        SCOPED_TRACE(bad);
        std::string esc;
        for (char ch : bad)
            esc += ch == '"' ? std::string("\\\"") : std::string(1, ch);
        const std::string text = replace(valid_case(), "name = \"floor\"", "name = \"" + esc + "\"");
        const std::string msg = error_of(text);
        expect_located(msg, text, "name = \"" + esc, "walls[0].name");
        EXPECT_NE(msg.find("is not allowed"), std::string::npos) << msg;
        const std::string mat = replace(valid_case(), "name = \"steel\"", "name = \"" + esc + "\"");
        EXPECT_NE(error_of(mat).find("materials[0].name"), std::string::npos);
    }
    // a newline inside a TOML basic string
    EXPECT_NE(error_of(replace(valid_case(), "name = \"floor\"", "name = \"fl\\noor\"")).find("a newline"),
              std::string::npos);
    // what the shipped cases use stays allowed
    EXPECT_NO_THROW(
        parse_case(replace(valid_case(), "name = \"floor\"", "name = \"front_cover-2.a\""), "case.toml"));
}

// A speed above critical is allowed (a user may study centrifuging), but said.
TEST(CaseParser, SpeedAboveCriticalIsRefusedUnlessAllowedThenWarned) {
    const std::string t = "[mill]\n[operating]\nspeed_frac = 2.0\n";
    const std::string m = error_of(t);
    expect_located(m, t, "speed_frac", "operating.speed_frac");
    EXPECT_NE(m.find("operating.allow_supercritical = true"), std::string::npos) << m;
    const CaseSpec c = parse_case(t + "allow_supercritical = true\n", "x.toml");
    ASSERT_EQ(c.warnings.size(), 1u);
    EXPECT_NE(c.warnings[0].find("above the critical speed"), std::string::npos) << c.warnings[0];
    EXPECT_TRUE(parse_case("[mill]\n[operating]\nspeed_frac = 0.95\n", "x.toml").warnings.empty());
    // a fill outside the table likewise: refused, or with allow_fill_extrapolation warned
    const CaseSpec f =
        parse_case("[mill]\n[operating]\nfill_frac = 0.5\nallow_fill_extrapolation = true\n", "x.toml");
    ASSERT_EQ(f.warnings.size(), 1u);
    EXPECT_NE(f.warnings[0].find("extrapolated"), std::string::npos) << f.warnings[0];
}

// Mill-case keys that would have no effect are refused with what to do instead.
TEST(CaseParser, MillCaseRefusesKeysWithoutEffect) {
    const std::string t1 = "[simulation]\nend_time_s = 0.4\n[mill]\n";
    const std::string m1 = error_of(t1);
    expect_located(m1, t1, "end_time_s", "simulation.end_time_s");
    EXPECT_NE(m1.find("schedule.revolutions"), std::string::npos) << m1;
    EXPECT_NE(error_of("[mill]\n", {{"simulation.end_time_s", "0.4"}}).find("command line"),
              std::string::npos);
    // 0 (older resolved cases wrote it) means none
    EXPECT_NO_THROW(parse_case("[simulation]\nend_time_s = 0\n[mill]\n", "x.toml"));
    const std::string t2 = "[mill]\n[operating]\ninternal_volume_m3 = 0.05\n";
    const std::string m2 = error_of(t2);
    expect_located(m2, t2, "internal_volume_m3", "operating.internal_volume_m3");
    EXPECT_NE(m2.find("table_mass_kg"), std::string::npos) << m2;
    // the old default, as older resolved cases hold it, still parses
    EXPECT_NO_THROW(parse_case("[mill]\n[operating]\ninternal_volume_m3 = 0.0396\n", "x.toml"));
    // and a mill's resolved case names neither
    const std::string r = resolved_toml(parse_case("[mill]\n", "x.toml"));
    EXPECT_EQ(r.find("end_time_s"), std::string::npos);
    EXPECT_EQ(r.find("internal_volume_m3"), std::string::npos);
}

// The key tables of docs/case-format.md are generated from the declaration of
// the keys (`millsense case-keys --update docs/case-format.md`).
TEST(CaseKeys, TheDocumentsKeyTablesAreTheGeneratedOnes) {
    const std::string doc = read_file(std::string(MILLSENSE_SOURCE_DIR) + "/docs/case-format.md");
    EXPECT_TRUE(with_generated_key_tables(doc) == doc)
        << "docs/case-format.md: run `millsense case-keys --update docs/case-format.md`";
    for (const auto& t : case_tables())
        EXPECT_NE(doc.find("<!-- case-keys " + t.path + " -->"), std::string::npos) << t.path;
}

// Every declared key of a table is in the schema the parser checks, and
// every plain key is written to case.resolved.toml (a key that is declared
// but neither read nor written would be a silent no-op).
TEST(CaseKeys, EveryPlainKeyIsCheckedReadAndWritten) {
    const CaseSpec mill = parse_case("[mill]\n", "m.toml");
    const std::string resolved = resolved_toml(mill);
    for (const CaseKey* k : keys_of("simulation"))
        if (k->ref) {
            EXPECT_NE(resolved.find("\n" + k->name + " = "), std::string::npos) << k->name;
        }
    for (const char* t : {"output", "mill", "mill.lifter", "operating", "sensors", "schedule"})
        for (const CaseKey* k : keys_of(t))
            if (!k->removed) {
                EXPECT_NE(resolved.find("\n" + k->name + " = "), std::string::npos) << t << "." << k->name;
            }
    // the parser really reads each plain key: a changed value given on the command line reaches the
    // resolved case (a key checked by the schema but never read would leave the default there)
    for (const char* t : {"simulation", "output", "mill", "mill.lifter", "operating", "sensors", "schedule"})
        for (const CaseKey* k : keys_of(t)) {
            if (!k->ref || (k->type != KeyType::Number && k->type != KeyType::Integer)) continue;
            const std::string line = "\n" + k->name + " = ";
            const auto at = resolved.find(line, resolved.find(std::string("[") + t + "]"));
            ASSERT_NE(at, std::string::npos) << t << "." << k->name;
            const std::string old_value =
                resolved.substr(at + line.size(), resolved.find('\n', at + 1) - at - line.size());
            const double v = std::stod(old_value);
            const std::string value = k->type == KeyType::Integer
                                          ? std::to_string(static_cast<int>(v) + 1)
                                          : fmt::format("{}", v == 0 ? 0.001 : 0.96 * v);
            std::string text;
            try {
                text = resolved_toml(
                    parse_case("[mill]\n", "m.toml", {{std::string(t) + "." + k->name, value}}));
            } catch (const Error&) {
                continue; // a value its range or a rule refuses: the range test covers those
            }
            EXPECT_NE(text, resolved)
                << t << "." << k->name << " = " << value << " did not reach the resolved case";
        }
    // a plain key's range is checked by the declaration, with the message of its range
    try {
        parse_case("[mill]\n[schedule]\nrevolutions = 0\n", "m.toml");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("key 'schedule.revolutions': must be > 0, got 0"),
                  std::string::npos)
            << e.what();
    }
    try {
        parse_case("[mill]\n[operating]\nfill_frac = nan\n", "m.toml");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("fill_frac"), std::string::npos) << e.what();
    }
}
