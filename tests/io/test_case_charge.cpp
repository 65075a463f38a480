// [[operating.charge]] in a case file: it parses, resolves back to itself,
// and every bad entry is reported with file, line and key.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "io/case_spec.hpp"

using namespace ms;
using namespace ms::io;

namespace {

const std::string kMaterials = R"(
[[materials]]
name = "steel"
density_kg_m3 = 7800
youngs_modulus_pa = 1e8
[[materials]]
name = "rock"
density_kg_m3 = 2700
youngs_modulus_pa = 1e8
poisson_ratio = 0.25
[[materials]]
name = "technyl"
density_kg_m3 = 1140
youngs_modulus_pa = 1e8
[[materials]]
name = "acrylic"
density_kg_m3 = 1190
youngs_modulus_pa = 1e8
)";

std::string interactions(const std::vector<std::pair<std::string, std::string>>& pairs) {
    std::string s;
    for (const auto& [a, b] : pairs)
        s += "[[interactions]]\nmaterials = [\"" + a + "\", \"" + b +
             "\"]\nrestitution = 0.5\nmu_static = 0.5\n";
    return s;
}

const std::string kInteractions = interactions({{"steel", "steel"},
                                                {"steel", "rock"},
                                                {"rock", "rock"},
                                                {"steel", "technyl"},
                                                {"rock", "technyl"},
                                                {"steel", "acrylic"},
                                                {"rock", "acrylic"}});

const std::string kCharge = R"(
[mill]
[operating]
fill_frac = 0.25
bulk_porosity = 0.38

[[operating.charge]]
material = "steel"
diameters_m = [0.02]
volume_fraction_of_mill = 0.1

[[operating.charge]]
material = "rock"
sizes_m = [0.005, 0.01, 0.015]
passing_fractions = [0, 0.4, 1]
)";

std::string sag_case() {
    return kMaterials + kInteractions + kCharge;
}

std::string error_of(const std::string& text) {
    try {
        parse_case(text, "case.toml");
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return {};
}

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

TEST(CaseCharge, ParsesAndResolvesBackToItself) {
    const CaseSpec c = parse_case(sag_case(), "case.toml");
    ASSERT_TRUE(c.mill);
    const auto& ch = c.mill->operating.charge;
    ASSERT_EQ(ch.size(), 2u);
    EXPECT_EQ(ch[0].material, "steel");
    EXPECT_EQ(ch[0].density_kg_m3, 7800);
    EXPECT_EQ(ch[1].density_kg_m3, 2700);
    EXPECT_EQ(ch[1].passing_fractions.size(), 3u);
    EXPECT_EQ(c.mill->operating.bulk_porosity, 0.38);
    const std::string resolved = resolved_toml(c);
    EXPECT_NE(resolved.find("[[operating.charge]]\nmaterial = \"rock\"\nsizes_m = [0.005, 0.01, 0.015]\n"),
              std::string::npos)
        << resolved;
    // the Table 1 route's keys are not written: they do not apply
    for (const char* key : {"\nball_material", "\ntable_fill", "\nball_diameter_m", "\nball_density_kg_m3"})
        EXPECT_EQ(resolved.find(key), std::string::npos) << key;
    EXPECT_EQ(resolved_toml(parse_case(resolved, "case.toml")), resolved);
}

TEST(CaseCharge, BadEntriesAreLocated) {
    const std::string base = sag_case();
    std::string t = replace(base, "passing_fractions = [0, 0.4, 1]", "passing_fractions = [0, 0.4, 0.9]");
    expect_located(error_of(t), t, "passing_fractions = [0, 0.4, 0.9]",
                   "operating.charge[1].passing_fractions");
    t = replace(base, "material = \"rock\"", "material = \"rok\"");
    EXPECT_NE(error_of(t).find("did you mean 'rock'?"), std::string::npos) << error_of(t);
    expect_located(error_of(t), t, "material = \"rok\"", "operating.charge[1].material");
    t = replace(base, "diameters_m = [0.02]", "diameters_m = [0.02, 0.03]\nnumber_fractions = [0.5, 0.4]");
    expect_located(error_of(t), t, "number_fractions", "operating.charge[0].number_fractions");
    t = replace(base, "diameters_m = [0.02]", "diameters_m = [0.02]\nsizes_m = [0.01, 0.02]");
    expect_located(error_of(t), t, "sizes_m = [0.01, 0.02]", "operating.charge[0].sizes_m");
    t = replace(base, "volume_fraction_of_mill = 0.1", "volume_fraction_of_mill = 0.3");
    expect_located(error_of(t), t, "fill_frac = 0.25", "operating.fill_frac");
    t = replace(base, "volume_fraction_of_mill = 0.1", "mass_fraction = 0.5\nvolume_fraction_of_mill = 0.1");
    expect_located(error_of(t), t, "mass_fraction = 0.5", "operating.charge[0].mass_fraction");
    t = replace(base, "volume_fraction_of_mill = 0.1\n", "");
    EXPECT_NE(error_of(t).find("only one component may take the rest"), std::string::npos) << error_of(t);
    t = replace(base, "volume_fraction_of_mill = 0.1", "volume_fraction_of_mill = 1.5");
    expect_located(error_of(t), t, "volume_fraction_of_mill = 1.5",
                   "operating.charge[0].volume_fraction_of_mill");
    t = replace(base, "[[operating.charge]]\nmaterial = \"steel\"", "[[operating.charge]]\ndiameter_m = 0.1");
    EXPECT_NE(error_of(t).find("did you mean 'diameters_m'?"), std::string::npos) << error_of(t);
}

TEST(CaseCharge, TheTableRouteKeysAndTheChargeKeysExcludeEachOther) {
    std::string t = replace(sag_case(), "fill_frac = 0.25", "fill_frac = 0.25\nball_diameter_m = 0.02");
    expect_located(error_of(t), t, "ball_diameter_m", "operating.ball_diameter_m");
    t = replace(sag_case(), "[mill]", "[mill]\nball_material = \"steel\"");
    expect_located(error_of(t), t, "ball_material", "mill.ball_material");
    const std::string table_route = "[mill]\n[operating]\nbulk_porosity = 0.35\n";
    expect_located(error_of(table_route), table_route, "bulk_porosity", "operating.bulk_porosity");
    // every material of the charge needs its pairs, with the other particles and the walls
    t = replace(sag_case(), "materials = [\"rock\", \"technyl\"]", "materials = [\"technyl\", \"technyl\"]");
    EXPECT_NE(error_of(t).find("[\"rock\", \"technyl\"]"), std::string::npos) << error_of(t);
    // no Table 1 limits: a fill outside the table is the charge's own
    EXPECT_NO_THROW(parse_case(replace(sag_case(), "fill_frac = 0.25", "fill_frac = 0.5"), "case.toml"));
}
