// A periodic slice of a mill (mill.periodic): the covers are gone (their
// groups stay, loaded by nothing), every ball stays in [0, L) while the drum
// turns, balls touch through the seam and the lists miss none of those
// contacts, and the ring drives the charge.
#include <gtest/gtest.h>

#include "dem/world.hpp"
#include "mill/mill_scene.hpp"

namespace ms::mill {
namespace {

std::size_t touching_pairs_nearest_image(const dem::Particles& p, double period, std::size_t& through_seam) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            Vec3 d = p.pos[i] - p.pos[j];
            const bool seam = std::abs(d.z) > 0.5 * period;
            d.z -= period * std::nearbyint(d.z / period);
            const double rs = p.radius[i] + p.radius[j];
            if (norm2(d) < rs * rs) {
                ++n;
                through_seam += seam;
            }
        }
    return n;
}

TEST(PeriodicSlice, NoCoversBallsStayInTheSliceAndTouchThroughTheSeam) {
    MillCaseSpec m;
    m.geometry.periodic = true;
    m.operating.mass_scale = 0.25; // ~2,900 balls: enough for the parallel paths
    m.schedule.settle_s = 0.05;
    m.schedule.ramp_s = 0.05;
    dem::World w;
    w.materials.add({"steel", 7850, 1e8, 0.3});
    w.materials.add({"technyl", 1140, 1e8, 0.39});
    w.materials.add({"acrylic", 1190, 1e8, 0.37});
    for (const char* b : {"steel", "technyl", "acrylic"})
        w.materials.set_interaction(w.materials.id("steel"), w.materials.id(b),
                                    dem::Interaction{0.5, 0.4, 0.35, 0.01, true});
    const MillScene sc = build_mill_scene(m, w);
    w.setup(mill_engine_settings({}, m.geometry));
    const double L = m.geometry.length_m;
    EXPECT_DOUBLE_EQ(w.settings().periodic_z_length_m, L);
    EXPECT_TRUE(w.walls[1].planes.empty() && w.walls[2].planes.empty()); // no covers
    const dem::GroupId c1 = sc.mesh.cover1_group(), c2 = sc.mesh.cover2_group();
    std::size_t seam_contacts = 0;
    double ring_work = 0;
    const auto steps = static_cast<int>(0.3 / w.dt());
    for (int k = 1; k <= steps; ++k) {
        w.step();
        ASSERT_EQ(w.group_loads()[c1].contacts + w.group_loads()[c2].contacts, 0u) << "at step " << k;
        for (std::size_t g = 0; g < w.group_loads().size(); ++g)
            if (g != c1 && g != c2) ring_work += w.group_loads()[g].power_w * w.dt();
        if (k % (steps / 4)) continue;
        for (const Vec3& x : w.particles.pos) {
            ASSERT_GE(x.z, 0.0);
            ASSERT_LT(x.z, L);
        }
        ASSERT_EQ(w.overlapping_listed_pairs(), touching_pairs_nearest_image(w.particles, L, seam_contacts))
            << "at step " << k;
    }
    EXPECT_GT(seam_contacts, 0u); // the settled bed is continuous through the seam
    EXPECT_GT(ring_work, 0.0);    // the turning ring drives the charge
}

} // namespace
} // namespace ms::mill
