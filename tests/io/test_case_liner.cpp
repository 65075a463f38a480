// The general liner keys of a mill case: [mill.lifter]'s widths, face
// angles, plates and polyline, and [[mill.lifter_rows]] (high-low liners).
// Each impossible liner is refused naming its key; a case reads back from
// its case.resolved.toml.
#include <gtest/gtest.h>

#include <string>

#include "common/error.hpp"
#include "io/case_spec.hpp"

using namespace ms;
using namespace ms::io;

namespace {

const std::string kBallMill = R"([mill]
diameter_m = 5.5
length_m = 0.5
n_lifters = 38
liner_segments = 0
first_lifter_back_face_deg = 90.0
[mill.lifter]
height_m = 0.065
top_width_m = 0.1
front_face_angle_deg = 30.0
back_face_angle_deg = 15.0
plate_thickness_m = 0.06
[operating]
ball_diameter_m = 0.06
)";

const std::string kSagMill = R"([mill]
diameter_m = 10.4
length_m = 0.5
n_lifters = 64
liner_segments = 0
[mill.lifter]
top_width_m = 0.15
front_face_angle_deg = 25.0
back_face_angle_deg = 10.0
plate_thickness_m = 0.075
[[mill.lifter_rows]]
height_m = 0.2
[[mill.lifter_rows]]
height_m = 0.15
[operating]
ball_diameter_m = 0.125
)";

std::string error_of(const std::string& text) {
    try {
        parse_case(text, "case.toml");
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return {};
}

void expect_round_trip(const CaseSpec& c) {
    const std::string resolved = resolved_toml(c);
    EXPECT_EQ(resolved_toml(parse_case(resolved, c.source_path)), resolved) << resolved;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

} // namespace

TEST(CaseLiner, BallMillKeysReadAndRoundTrip) {
    const CaseSpec c = parse_case(kBallMill, "ball.toml");
    const mill::MillGeometrySpec& g = c.mill->geometry;
    EXPECT_EQ(g.lifter.top_width_m, 0.1);
    EXPECT_EQ(g.lifter.base_width_m, 0); // the top width gives it
    EXPECT_EQ(g.lifter.back_face_angle_deg, 15);
    EXPECT_EQ(g.plate_thickness_m, 0.06);
    EXPECT_TRUE(g.lifter_rows.empty());
    expect_round_trip(c);
}

// Rows start from [mill.lifter] and replace the keys they give.
TEST(CaseLiner, LifterRowsInheritAndRoundTrip) {
    const CaseSpec c = parse_case(kSagMill, "sag.toml");
    const auto& rows = c.mill->geometry.lifter_rows;
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].height_m, 0.2);
    EXPECT_EQ(rows[1].height_m, 0.15);
    for (const auto& r : rows) {
        EXPECT_EQ(r.top_width_m, 0.15);
        EXPECT_EQ(r.base_width_m, 0);
        EXPECT_EQ(r.front_face_angle_deg, 25);
        EXPECT_EQ(r.back_face_angle_deg, 10);
    }
    expect_round_trip(c);
    // a row's base width replaces the inherited top width
    const CaseSpec b = parse_case(kSagMill + "[[mill.lifter_rows]]\nbase_width_m = 0.3\n", "sag.toml");
    EXPECT_EQ(b.mill->geometry.lifter_rows[2].top_width_m, 0);
    EXPECT_EQ(b.mill->geometry.lifter_rows[2].base_width_m, 0.3);
}

TEST(CaseLiner, PolylineProfilesReadAndRoundTrip) {
    const std::string text = replaced(kBallMill,
                                      "height_m = 0.065\ntop_width_m = 0.1\nfront_face_angle_deg = 30.0\n"
                                      "back_face_angle_deg = 15.0\n",
                                      "profile_polyline_m = [[0.0, 0.0], [0.06, 0.01], [0.065, 0.02], "
                                      "[0.065, 0.08], [0.05, 0.1], [0.0, 0.14]]\nprofile_ff_segments = 2\n");
    const CaseSpec c = parse_case(text, "poly.toml");
    const auto& p = c.mill->geometry.lifter.profile_polyline_m;
    ASSERT_EQ(p.size(), 6u);
    EXPECT_EQ(p[4][0], 0.05);
    EXPECT_EQ(p[4][1], 0.1);
    EXPECT_EQ(c.mill->geometry.lifter.profile_ff_segments, 2);
    const std::string resolved = resolved_toml(c);
    EXPECT_EQ(resolved.find("\nheight_m"), std::string::npos)
        << resolved; // the trapezoid's keys are left out
    expect_round_trip(c);
    // a row can be a trapezoid again under a polyline [mill.lifter]
    const CaseSpec mixed =
        parse_case(text + "[[mill.lifter_rows]]\n[[mill.lifter_rows]]\nprofile_polyline_m = []\n"
                          "height_m = 0.05\nbase_width_m = 0.15\n",
                   "poly.toml");
    EXPECT_EQ(mixed.mill->geometry.lifter_rows[0].profile_polyline_m.size(), 6u);
    EXPECT_TRUE(mixed.mill->geometry.lifter_rows[1].profile_polyline_m.empty());
    expect_round_trip(mixed);
}

TEST(CaseLiner, ImpossibleLinersNameTheirKey) {
    const auto expect = [](const std::string& text, const std::string& key, const std::string& words) {
        const std::string msg = error_of(text);
        EXPECT_NE(msg.find("key '" + key + "'"), std::string::npos) << msg;
        EXPECT_NE(msg.find(words), std::string::npos) << msg;
    };
    expect(replaced(kBallMill, "top_width_m = 0.1", "top_width_m = 0.1\nbase_width_m = 0.2"),
           "mill.lifter.top_width_m", "give one of base_width_m");
    expect(replaced(kBallMill, "top_width_m = 0.1", "base_width_m = 0.05"), "mill.lifter.base_width_m",
           "no top face");
    expect(replaced(kBallMill, "top_width_m = 0.1", "base_width_m = 0.0"), "mill.lifter.base_width_m",
           "needs a width");
    expect(replaced(kBallMill, "back_face_angle_deg = 15.0", "back_face_angle_deg = 80.0"),
           "mill.lifter.back_face_angle_deg", "must be in [0, 80)");
    expect(replaced(kBallMill, "n_lifters = 38", "n_lifters = 120"), "mill.n_lifters", "do not fit");
    expect(replaced(kBallMill, "plate_thickness_m = 0.06", "plate_thickness_m = 2.8"),
           "mill.lifter.plate_thickness_m", "shell radius");
    expect(kSagMill + "[[mill.lifter_rows]]\nbase_width_m = 0.01\n", "mill.lifter_rows[2].base_width_m",
           "no top face");
    expect(kSagMill + "[[mill.lifter_rows]]\nplate_thickness_m = 0.01\n",
           "mill.lifter_rows[2].plate_thickness_m", "belongs in [mill.lifter]");
    expect(replaced(kSagMill, "height_m = 0.15", "height_m = 0.15\ntop_width_m = 0.45"), "mill.n_lifters",
           "mill.lifter_rows[1]");
    const std::string poly =
        replaced(kBallMill, "height_m = 0.065\n",
                 "profile_polyline_m = [[0.0, 0.0], [0.06, 0.0], [-0.01, 0.05], [0.0, 0.08]]\n");
    expect(poly, "mill.lifter.top_width_m", "does not apply with profile_polyline_m");
    const std::string bare_poly = "[mill]\n[mill.lifter]\nprofile_polyline_m = ";
    expect(bare_poly + "[[0.0, 0.0], [0.01, 0.0], [-0.01, 0.02], [0.0, 0.03]]\n",
           "mill.lifter.profile_polyline_m", "leaves the drum");
    expect(bare_poly + "[[0.0, 0.0], [0.01]]\n", "mill.lifter.profile_polyline_m", "entry 1 is not one");
    expect(bare_poly +
               "[[0.0, 0.0], [0.01, 0.0], [0.01, 0.02], [0.0, 0.03]]\n[[mill.lifter_rows]]\nheight_m = 0.1\n",
           "mill.lifter_rows[0].height_m", "this row's profile is [mill.lifter]'s profile_polyline_m");
    expect("[mill]\n[mill.lifter]\nprofile_bf_segments = 2\n", "mill.lifter.profile_bf_segments",
           "applies only with profile_polyline_m");
}
