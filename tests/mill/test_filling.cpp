// Initial filling: no overlaps, clear of every wall, deterministic.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "dem/triangle_contact.hpp"
#include "mill/filling.hpp"
#include "mill/mill_mesh.hpp"
#include "mill/operating.hpp"

using namespace ms;
using namespace ms::mill;

namespace {

// Least distance between any two centres, via a cell grid of edge 2r.
double min_pair_distance(const std::vector<Vec3>& p, double cell) {
    std::unordered_map<long long, std::vector<std::size_t>> grid;
    const auto key = [&](long long i, long long j, long long k) { return (i * 4096 + j) * 4096 + k; };
    const auto idx = [&](double v) { return static_cast<long long>(std::floor(v / cell)) + 1000; };
    for (std::size_t a = 0; a < p.size(); ++a)
        grid[key(idx(p[a].x), idx(p[a].y), idx(p[a].z))].push_back(a);
    double best = 1e9;
    for (std::size_t a = 0; a < p.size(); ++a) {
        const long long i = idx(p[a].x), j = idx(p[a].y), k = idx(p[a].z);
        for (long long di = -1; di <= 1; ++di)
            for (long long dj = -1; dj <= 1; ++dj)
                for (long long dk = -1; dk <= 1; ++dk) {
                    const auto it = grid.find(key(i + di, j + dj, k + dk));
                    if (it == grid.end()) continue;
                    for (std::size_t b : it->second)
                        if (b > a) best = std::min(best, norm(p[a] - p[b]));
                }
    }
    return best;
}

// Least distance from any centre to any triangle of ring and covers. Exact
// (engine's closest-point routine) wherever it can be below r: ring triangles
// lie at >= R - h from the axis and the covers in the planes z = 0, L, which
// bound the distance from below elsewhere.
double min_wall_distance(const MillMesh& mesh, const std::vector<Vec3>& p, double inner_m, double r) {
    double best = 1e9;
    for (const Vec3& c : p) {
        best = std::min({best, c.z, mesh.length_m - c.z});
        if (std::hypot(c.x, c.y) + r < inner_m) continue;
        for (const auto& t : mesh.ring.triangles) {
            const auto cp = dem::closest_point_on_triangle(
                c, mesh.ring.vertices[t[0]], mesh.ring.vertices[t[1]], mesh.ring.vertices[t[2]]);
            best = std::min(best, std::sqrt(cp.dist2));
        }
    }
    return best;
}

} // namespace

// The heaviest Table 1 load (45 %, 15313 balls of 11 mm) fits, clear of the
// walls and of each other by the requested gaps (1 % of d), and fast.
TEST(Filling, FullestLoadNoOverlapInsideDrum) {
    const MillGeometrySpec geom;
    OperatingSpec op;
    op.fill_frac = 0.45;
    const int n = ball_count(op);
    const double r = op.ball_diameter_m / 2;
    const auto t0 = std::chrono::steady_clock::now();
    const auto pos = fill_positions(geom, n, r, 12345);
    const double fill_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(pos.size(), static_cast<std::size_t>(n));
    EXPECT_LT(fill_s, 2.0);
    EXPECT_GE(min_pair_distance(pos, 2 * r), 2 * r * 1.01 - 1e-12);
    const MillMesh mesh = build_mill_mesh(geom, 0);
    const double inner = geom.diameter_m / 2 - geom.lifter.height_m;
    EXPECT_GE(min_wall_distance(mesh, pos, inner, r), r * 1.02 - 1e-12);
    // filled from the bottom: a loose bed (volume fraction ~0.45) reaches above the centre
    double y_max = -1;
    for (const Vec3& c : pos)
        y_max = std::max(y_max, c.y);
    EXPECT_GT(y_max, 0.0);
    EXPECT_LT(y_max, 0.25);
}

TEST(Filling, DeterministicSortedAndBottomUp) {
    const MillGeometrySpec geom;
    const double r = 0.0055;
    const auto a = fill_positions(geom, 8508, r, 7), b = fill_positions(geom, 8508, r, 7);
    const auto c = fill_positions(geom, 8508, r, 8);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].x, b[k].x);
        EXPECT_EQ(a[k].y, b[k].y);
        EXPECT_EQ(a[k].z, b[k].z);
    }
    bool differs = false;
    for (std::size_t k = 0; k < a.size(); ++k)
        differs |= a[k].x != c[k].x;
    EXPECT_TRUE(differs);
    // sorted by lattice row: y never drops by more than the jitter (2 x 2 % of d)
    for (std::size_t k = 1; k < a.size(); ++k)
        EXPECT_GE(a[k].y, a[k - 1].y - 0.04 * 2 * r - 1e-12);
    // the 25 % bed stays lower than the 45 % bed
    double top25 = -1, top45 = -1;
    for (const Vec3& p : a)
        top25 = std::max(top25, p.y);
    for (const Vec3& p : fill_positions(geom, 15313, r, 7))
        top45 = std::max(top45, p.y);
    EXPECT_LT(top25, top45);
}

TEST(Filling, LargerBallsReducedCase) {
    const MillGeometrySpec geom;
    const double r = 0.01; // 20 mm balls: 2 layers between the 60 mm covers
    const auto pos = fill_positions(geom, 1500, r, 1);
    EXPECT_GE(min_pair_distance(pos, 2 * r), 2 * r * 1.01 - 1e-12);
    EXPECT_GE(min_wall_distance(build_mill_mesh(geom, 0), pos, 0.4725 - 0.034, r), r * 1.02 - 1e-12);
}

TEST(Filling, TooManyBallsIsAnError) {
    const MillGeometrySpec geom;
    EXPECT_THROW(fill_positions(geom, 40000, 0.0055, 1), Error);
    EXPECT_THROW(fill_positions(geom, 10, 0.031, 1), Error); // 62 mm balls between 60 mm covers
    EXPECT_THROW(fill_positions(geom, 10, -1, 1), Error);
    EXPECT_TRUE(fill_positions(geom, 0, 0.0055, 1).empty());
}

// A user's liner (mill.user_stl) with lifters taller and steeper than the
// case's parametric ones: the parametric fill puts balls into them, the fill
// of that liner keeps every ball clear of its triangles by the wall gap.
TEST(Filling, UserLinerIsFilledClearOfItsOwnTriangles) {
    const MillGeometrySpec spec; // the case: SetupD100 lifters, h = 34 mm
    MillGeometrySpec tall = spec;
    tall.lifter.height_m = 0.07;
    tall.lifter.front_face_angle_deg = 10;
    tall.first_lifter_back_face_deg = 95;
    const MillMesh user = build_mill_mesh(tall, 0);
    const double r = 0.0055, gap = 0.01 * 2 * r;
    const int n = 6000;
    const auto parametric = fill_positions(spec, n, r, 7);
    EXPECT_LT(min_wall_distance(user, parametric, 0.4725 - 0.07, r), r) << "the test liner must matter";
    const auto p = fill_positions_clear_of(spec, user.ring, n, r, 7);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
    EXPECT_GE(min_wall_distance(user, p, 0.4725 - 0.07, r), r + gap * 0.999);
    // and on the open side: the middle of a lifter is far from all its faces too
    const MillProfile tall_profile = build_profile(tall);
    int inside = 0;
    for (const Vec3& c : p)
        inside += signed_profile_distance(tall_profile.points, c.x, c.y) < r + gap * 0.999;
    EXPECT_EQ(inside, 0) << "balls in the user's lifters or beyond its liner";
    EXPECT_GE(min_pair_distance(p, 2 * r), 2 * r * 1.01 * 0.999);
    const auto again = fill_positions_clear_of(spec, user.ring, n, r, 7); // deterministic
    for (std::size_t k = 0; k < p.size(); k += 97)
        EXPECT_TRUE(again[k].x == p[k].x && again[k].y == p[k].y && again[k].z == p[k].z) << k;
}
