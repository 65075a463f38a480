#include <cmath>

#include <gtest/gtest.h>

#include "analysis/load_shape.hpp"

using namespace ms::analysis;

namespace {
constexpr double kPiL = 3.14159265358979323846;
constexpr double kR = 0.4725, kH = 0.034, kOmega = 3.4;

bool in_arc(double deg, double from, double to) { // CCW arc from -> to
    const double d = std::fmod(deg - from + 720.0, 360.0);
    return d <= std::fmod(to - from + 720.0, 360.0);
}

// Bed co-rotating on the arc [toe, shoulder] (CCW), a dilute cataract stream
// hitting the free shell from `impact` to 200 deg, nothing elsewhere.
// taper_deg > 0: the bed thins out linearly over the last taper_deg before the shoulder.
// gap_deg: the bed is empty on [gap_deg, gap_deg + 2.5] (one whole 2 deg bin), patch_deg: a dense
// co-rotating patch of balls on [patch_deg, patch_deg + 6] off the bed (still held by a lifter).
// ramp_deg > 0: the stream's occupancy grows linearly over its first ramp_deg.
CsvTable front_view(double toe, double shoulder, double impact, bool stream, double bed_occ = 0.55,
                    double taper_deg = 0, double gap_deg = -1, double patch_deg = -1, double ramp_deg = 0) {
    CsvTable t;
    t.source = "front_view.csv";
    t.columns = {"x_m", "y_m", "occupancy", "vx_m_s", "vy_m_s"};
    t.data.resize(5);
    const double cell = 0.01;
    for (double x = -kR + cell / 2; x < kR; x += cell)
        for (double y = -kR + cell / 2; y < kR; y += cell) {
            const double r = std::hypot(x, y);
            if (r > kR) continue;
            double deg = std::atan2(y, x) * 180 / kPiL;
            if (deg < 0) deg += 360;
            double occ = 0, vx = 0, vy = 0;
            const bool in_gap = gap_deg >= 0 && in_arc(deg, gap_deg, gap_deg + 2.5);
            const bool in_patch = patch_deg >= 0 && r > 0.4 && in_arc(deg, patch_deg, patch_deg + 6);
            if (in_gap) {
            } else if ((r > 0.2 && in_arc(deg, toe, shoulder)) || in_patch) {
                occ = bed_occ, vx = -kOmega * y, vy = kOmega * x; // rigid rotation with the drum
                if (taper_deg > 0) occ *= std::min(1.0, std::fmod(shoulder - deg + 720.0, 360.0) / taper_deg);
            } else if (stream && r > 0.3 && in_arc(deg, impact, 200)) {
                occ = 0.05, vx = 2.0 * x / r, vy = 2.0 * y / r; // landing on the shell: 2 m/s outward
                if (ramp_deg > 0) occ *= std::min(1.0, std::fmod(deg - impact + 720.0, 360.0) / ramp_deg);
            }
            t.data[0].push_back(x), t.data[1].push_back(y), t.data[2].push_back(occ), t.data[3].push_back(vx),
                t.data[4].push_back(vy);
            t.row_line.push_back(static_cast<long>(t.row_line.size()) + 2);
        }
    return t;
}
} // namespace

// Angles known by construction; the detector works on ~2 deg bins whose
// edges need not coincide with the construction angles: 3 deg tolerance.
TEST(LoadShape, FindsToeShoulderAndImpact) {
    const LoadShape ls = load_shape_from_front_view(front_view(220, 40, 150, true), kR, kH, kOmega);
    ASSERT_TRUE(ls.computed);
    EXPECT_NEAR(ls.toe_deg, 220, 3);
    EXPECT_NEAR(ls.shoulder_deg, 40, 3);
    EXPECT_NEAR(ls.impact_deg, 150, 3);
    EXPECT_FALSE(ls.impact_is_toe);
}

// A bed thinning over 8 deg: the threshold (half the dense occupancy) is
// crossed 4 deg before the construction shoulder. The edge is interpolated
// between bin centres, so a 0.25 deg shift of the load moves the shoulder by
// about as much instead of in whole 2 deg bins.
TEST(LoadShape, AnglesMoveContinuouslyWithTheLoad) {
    double prev = -1;
    int distinct = 0;
    for (double sh = 40.0; sh <= 42.01; sh += 0.25) {
        const LoadShape ls =
            load_shape_from_front_view(front_view(220, sh, 150, true, 0.55, 8.0), kR, kH, kOmega);
        ASSERT_TRUE(ls.computed);
        EXPECT_NEAR(ls.shoulder_deg, sh - 4.0, 1.0) << sh;
        if (prev >= 0) {
            EXPECT_GE(ls.shoulder_deg, prev - 0.3) << sh; // monotone up to the cell noise
            distinct += std::abs(ls.shoulder_deg - prev) > 1e-6;
        }
        prev = ls.shoulder_deg;
    }
    EXPECT_GE(distinct, 6); // of 8 steps: not stuck on bin edges
}

// A stream whose flux grows over its first 10 deg crosses a tenth of its
// peak 1 deg in. The crossing is interpolated between 2 deg bin centres, so
// the impact point follows a 0.25 deg shift of the stream instead of moving
// in whole bins; the straight line between the centres runs up to 0.5 deg
// late where the ramp starts inside a bin, hence 0.75 deg.
TEST(LoadShape, ImpactPointMovesContinuouslyWithTheStream) {
    double prev = -1;
    int distinct = 0;
    for (double im = 150.0; im <= 152.01; im += 0.25) {
        const LoadShape ls =
            load_shape_from_front_view(front_view(220, 40, im, true, 0.55, 0, -1, -1, 10.0), kR, kH, kOmega);
        ASSERT_TRUE(ls.computed);
        ASSERT_FALSE(ls.impact_is_toe);
        EXPECT_NEAR(ls.impact_deg, im + 1.0, 0.75) << im;
        if (prev >= 0) {
            EXPECT_GE(ls.impact_deg, prev - 0.3) << im;
            distinct += std::abs(ls.impact_deg - prev) > 1e-6;
        }
        prev = ls.impact_deg;
    }
    EXPECT_GE(distinct, 6);
}

// A one-bin dip of the bed's occupancy 30 deg past the toe (seen near the toe
// at 95 % speed in the SetupD100 study) does not cut the bed: the toe stays
// at 200 deg instead of jumping to the gap at 232.
TEST(LoadShape, AOneBinGapDoesNotCutTheBed) {
    const LoadShape ls =
        load_shape_from_front_view(front_view(200, 40, 150, true, 0.55, 0, 229.5), kR, kH, kOmega);
    ASSERT_TRUE(ls.computed);
    EXPECT_NEAR(ls.toe_deg, 200, 3);
    EXPECT_NEAR(ls.shoulder_deg, 40, 3);
    EXPECT_NEAR(ls.impact_deg, 150, 3);
}

// Balls still held by a lifter a few degrees past the shoulder (a dense,
// co-rotating patch off the bed) are not the end of the free shell: the
// impact is found beyond them (at 95 % speed, 25 % fill of SetupD100 such a
// patch made the impact fall back to the toe).
TEST(LoadShape, AHeldPatchPastTheShoulderDoesNotHideTheImpact) {
    const LoadShape ls =
        load_shape_from_front_view(front_view(220, 40, 150, true, 0.55, 0, -1, 48), kR, kH, kOmega);
    ASSERT_TRUE(ls.computed);
    EXPECT_NEAR(ls.shoulder_deg, 40, 3); // the patch is 8 deg away: not bridged into the bed
    EXPECT_NEAR(ls.impact_deg, 150, 3);
    EXPECT_FALSE(ls.impact_is_toe);
}

// The same view mirrored (y -> -y) turns clockwise: every angle mirrors
// (theta -> 360 - theta), with the gap bridged and the held patch stepped over.
TEST(LoadShape, ClockwiseRotationMirrorsTheAngles) {
    CsvTable t = front_view(200, 40, 150, true, 0.55, 0, 229.5, 48, 10.0);
    for (auto* col : {&t.data[1], &t.data[4]})
        for (double& v : *col)
            v = -v;
    const LoadShape ls = load_shape_from_front_view(t, kR, kH, -kOmega);
    ASSERT_TRUE(ls.computed);
    EXPECT_NEAR(ls.toe_deg, 360 - 200, 3);
    EXPECT_NEAR(ls.shoulder_deg, 360 - 40, 3);
    EXPECT_NEAR(ls.impact_deg, 360 - 151, 1); // interpolated against the rotation too
    EXPECT_FALSE(ls.impact_is_toe);
}

TEST(LoadShape, NoCataractMeansImpactAtToe) {
    const LoadShape ls = load_shape_from_front_view(front_view(230, 30, 0, false), kR, kH, kOmega);
    ASSERT_TRUE(ls.computed);
    EXPECT_TRUE(ls.impact_is_toe);
    EXPECT_DOUBLE_EQ(ls.impact_deg, ls.toe_deg);
    EXPECT_FALSE(ls.warnings.empty());
}

TEST(LoadShape, DegenerateViewsAreReportedNotGuessed) {
    const LoadShape empty = load_shape_from_front_view(front_view(230, 30, 0, false, 0.0), kR, kH, kOmega);
    EXPECT_FALSE(empty.computed);
    EXPECT_FALSE(empty.warnings.empty());
    const LoadShape full = load_shape_from_front_view(front_view(0, 359.9, 0, false), kR, kH, kOmega);
    EXPECT_FALSE(full.computed);
    EXPECT_FALSE(full.warnings.empty());
}

namespace {
// A dense bed on [190, 40] deg whose tangential velocity turns from against
// the rotation to with it smoothly about theta_s: v_t = 1 m/s tanh((deg -
// theta_s) / 2 deg). Below theta_s the balls are dense on the shell but
// rolling back down (the cascade's foot at high speed); the toe, where the
// lifters take the load up, is where v_t crosses zero.
CsvTable bed_turning_at(double theta_s) {
    CsvTable t;
    t.source = "front_view.csv";
    t.columns = {"x_m", "y_m", "occupancy", "vx_m_s", "vy_m_s"};
    t.data.resize(5);
    const double cell = 0.01;
    for (double x = -kR + cell / 2; x < kR; x += cell)
        for (double y = -kR + cell / 2; y < kR; y += cell) {
            const double r = std::hypot(x, y);
            if (r > kR) continue;
            double deg = std::atan2(y, x) * 180 / kPiL;
            if (deg < 0) deg += 360;
            double occ = 0, vx = 0, vy = 0;
            if (r > 0.2 && in_arc(deg, 190, 40)) {
                const double d = std::fmod(deg - 190 + 720, 360.0) - (theta_s - 190); // along the bed
                const double vt = std::tanh(d / 2.0);
                occ = 0.55, vx = -vt * y / r, vy = vt * x / r;
            }
            t.data[0].push_back(x), t.data[1].push_back(y), t.data[2].push_back(occ), t.data[3].push_back(vx),
                t.data[4].push_back(vy);
            t.row_line.push_back(static_cast<long>(t.row_line.size()) + 2);
        }
    return t;
}
} // namespace

// Issue 18 item 3: the toe sat at 208.03 / 208.03 / 208.05 deg at 95 % speed
// for three fills, a bin boundary: where the free bin fails on velocity (dense
// balls rolling back), the edge was put on the boundary, so the toe moved in
// whole 2 deg bins. It is now where the mean tangential velocity crosses
// zero, linearly between the bin centres, like the occupancy edges: the toe
// follows theta_s to a fraction of a bin (0.3 deg: the linear interpolation of
// a tanh over 2 deg bins), and half-degree steps of theta_s move it by half
// a degree.
TEST(LoadShape, TheToeFollowsTheVelocityCrossingNotTheBinBoundary) {
    double prev = -1;
    for (double ts = 206.0; ts <= 210.01; ts += 0.5) {
        const LoadShape ls = load_shape_from_front_view(bed_turning_at(ts), kR, kH, kOmega);
        ASSERT_TRUE(ls.computed);
        EXPECT_NEAR(ls.toe_deg, ts, 0.3) << ts;
        if (prev >= 0) {
            EXPECT_NEAR(ls.toe_deg - prev, 0.5, 0.25) << ts;
        }
        prev = ls.toe_deg;
        EXPECT_NEAR(ls.shoulder_deg, 40, 2.5) << ts; // occupancy edge at the construction angle
    }
}
