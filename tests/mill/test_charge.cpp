// A polydisperse charge: classes from the case's description, the load's
// shares, and the filling (mass per class, no overlaps, inside the drum,
// deterministic, fast for an industrial slice), and the time step it gets.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "dem/contact_models.hpp"
#include "dem/world.hpp"
#include "mill/charge.hpp"
#include "mill/charge_filling.hpp"
#include "mill/filling.hpp"
#include "mill/mill_measure.hpp"
#include "mill/mill_mesh.hpp"
#include "mill/mill_scene.hpp"

using namespace ms;
using namespace ms::mill;

namespace {

ChargeComponentSpec component(const std::string& material, double density) {
    ChargeComponentSpec c;
    c.material = material;
    c.density_kg_m3 = density;
    return c;
}

double sphere_mass(double d, double rho) {
    return rho * kPi * d * d * d / 6;
}

/// The 5.5 m x 0.5 m ball-mill slice of issue 21, with its 38 rows of 65 mm lifters.
MillGeometrySpec ball_mill_slice() {
    MillGeometrySpec g;
    g.diameter_m = 5.5;
    g.length_m = 0.5;
    g.n_lifters = 38;
    g.lifter.height_m = 0.065;
    g.lifter.base_width_m = 0.15;
    g.lifter.front_face_angle_deg = 30;
    return g;
}

/// A Bond-style ball charge, 40-80 mm in five classes.
ChargeComponentSpec bond_balls() {
    ChargeComponentSpec b = component("steel", 7800);
    b.sizes_m = {0.04, 0.05, 0.06, 0.07, 0.08};
    for (double x : b.sizes_m)
        b.passing_fractions.push_back(std::pow(x / 0.08, 3.84) - std::pow(0.04 / 0.08, 3.84));
    for (double& p : b.passing_fractions)
        p /= b.passing_fractions.back();
    b.passing_fractions.front() = 0;
    b.passing_fractions.back() = 1;
    return b;
}

/// Every pair of spheres by brute force: the least gap over the smaller diameter.
double least_relative_gap(const std::vector<PlacedParticle>& p, const std::vector<ChargeClass>& cl) {
    double worst = 1e9;
    for (std::size_t a = 0; a < p.size(); ++a)
        for (std::size_t b = a + 1; b < p.size(); ++b) {
            const double da = cl[static_cast<std::size_t>(p[a].charge_class)].diameter_m;
            const double db = cl[static_cast<std::size_t>(p[b].charge_class)].diameter_m;
            const double gap = norm(p[a].pos - p[b].pos) - (da + db) / 2;
            worst = std::min(worst, gap / std::min(da, db));
        }
    return worst;
}

/// Every particle clear of the liner profile and the covers by the wall gap (1 % of its diameter).
void expect_inside_drum(const MillGeometrySpec& g, const std::vector<PlacedParticle>& p,
                        const std::vector<ChargeClass>& cl) {
    const MillProfile prof = build_profile(g);
    for (const PlacedParticle& q : p) {
        const double d = cl[static_cast<std::size_t>(q.charge_class)].diameter_m;
        const double clear = d / 2 + 0.01 * d - 1e-12;
        ASSERT_GE(signed_profile_distance(prof.points, q.pos.x, q.pos.y), clear);
        ASSERT_GE(q.pos.z, clear);
        ASSERT_LE(q.pos.z, g.length_m - clear);
    }
}

std::vector<int> counts_per_class(const std::vector<PlacedParticle>& p, std::size_t n_classes) {
    std::vector<int> n(n_classes, 0);
    for (const PlacedParticle& q : p)
        ++n[static_cast<std::size_t>(q.charge_class)];
    return n;
}

} // namespace

TEST(Charge, SizeDistributionTableSplitsAtGeometricMeans) {
    ChargeComponentSpec rock = component("rock", 2700);
    rock.sizes_m = {0.025, 0.05, 0.1, 0.1, 0.25};
    rock.passing_fractions = {0, 0.2, 0.5, 0.5, 1};
    EXPECT_TRUE(charge_component_problem(rock, 0)); // sizes must increase strictly
    rock.sizes_m = {0.025, 0.05, 0.1, 0.15, 0.25};
    rock.passing_fractions = {0, 0.2, 0.5, 0.5, 1}; // 0.1-0.15 holds nothing: no class
    ASSERT_FALSE(charge_component_problem(rock, 0));
    const auto cl = component_classes(rock, 0);
    ASSERT_EQ(cl.size(), 3u);
    EXPECT_DOUBLE_EQ(cl[0].first, std::sqrt(0.025 * 0.05));
    EXPECT_DOUBLE_EQ(cl[1].first, std::sqrt(0.05 * 0.1));
    EXPECT_DOUBLE_EQ(cl[2].first, std::sqrt(0.15 * 0.25));
    EXPECT_NEAR(cl[0].second, 0.2, 1e-15);
    EXPECT_NEAR(cl[1].second, 0.3, 1e-15);
    EXPECT_NEAR(cl[2].second, 0.5, 1e-15);
}

TEST(Charge, NumberFractionsWeighByTheCube) {
    ChargeComponentSpec b = component("steel", 7800);
    b.diameters_m = {0.04, 0.08};
    b.number_fractions = {0.5, 0.5};
    const auto by_number = component_classes(b, 0);
    EXPECT_NEAR(by_number[0].second, 1.0 / 9, 1e-15);
    EXPECT_NEAR(by_number[1].second, 8.0 / 9, 1e-15);
    // the same charge by mass: equal counts
    OperatingSpec op;
    op.fill_frac = 0.3;
    op.charge = {b};
    const auto classes = resolve_charge(op, 0.1);
    EXPECT_NEAR(classes[0].count, classes[1].count, 1);
    b.number_fractions.clear();
    b.mass_fractions = {1.0 / 9, 8.0 / 9};
    op.charge = {b};
    const auto by_mass = resolve_charge(op, 0.1);
    EXPECT_EQ(by_mass[0].count, classes[0].count);
    EXPECT_EQ(by_mass[1].count, classes[1].count);
}

// Balls at 12 % of the mill volume, rock to 25 % total (the SAG case), and
// the same by mass fractions: the masses follow the bulk volume, porosity and
// each material's density.
TEST(Charge, SharesOfTheLoad) {
    const double V = 2.0, phi = 0.4;
    ChargeComponentSpec balls = component("steel", 7800), rock = component("rock", 2700);
    balls.diameters_m = {0.125};
    rock.diameters_m = {0.05, 0.1};
    rock.mass_fractions = {0.5, 0.5};
    balls.volume_fraction_of_mill = 0.12;
    OperatingSpec op;
    op.fill_frac = 0.25;
    op.bulk_porosity = phi;
    op.charge = {balls, rock};
    auto m = component_masses_kg(op, V);
    EXPECT_NEAR(m[0], 0.12 * V * (1 - phi) * 7800, 1e-9);
    EXPECT_NEAR(m[1], 0.13 * V * (1 - phi) * 2700, 1e-9);
    // an explicit total: the rest is what the balls leave
    op.charge_mass_kg = 5000;
    m = component_masses_kg(op, V);
    EXPECT_NEAR(m[1], 5000 - 0.12 * V * (1 - phi) * 7800, 1e-9);
    op.charge_mass_kg = 1000; // less than the balls alone
    EXPECT_THROW(component_masses_kg(op, V), Error);
    // by mass: 70 % steel, the rock the rest; together they fill the bulk's solid volume
    op.charge_mass_kg = 0;
    op.charge[0].volume_fraction_of_mill = 0;
    op.charge[0].mass_fraction = 0.7;
    m = component_masses_kg(op, V);
    EXPECT_NEAR(m[0] / (m[0] + m[1]), 0.7, 1e-12);
    EXPECT_NEAR(m[0] / 7800 + m[1] / 2700, 0.25 * V * (1 - phi), 1e-12);
    op.mass_scale = 0.5;
    EXPECT_NEAR(component_masses_kg(op, V)[0], 0.5 * m[0], 1e-9);
}

TEST(Charge, BadDescriptionsNameTheirKeys) {
    ChargeComponentSpec c = component("steel", 7800);
    auto key = [](const ChargeComponentSpec& x) {
        const auto p = charge_component_problem(x, 2);
        return p ? p->text() : std::string();
    };
    EXPECT_NE(key(c).find("operating.charge[2].diameters_m"), std::string::npos) << key(c);
    c.diameters_m = {0.04, 0.06};
    EXPECT_NE(key(c).find("mass_fractions"), std::string::npos) << key(c);
    c.mass_fractions = {0.5, 0.6};
    EXPECT_NE(key(c).find("adds up to 1.1"), std::string::npos) << key(c);
    c.mass_fractions = {0.5, 0.5};
    c.number_fractions = {0.5, 0.5};
    EXPECT_NE(key(c).find("number_fractions"), std::string::npos) << key(c);
    c.number_fractions.clear();
    c.sizes_m = {0.04, 0.06};
    EXPECT_NE(key(c).find("sizes_m"), std::string::npos) << key(c);
    c.diameters_m.clear();
    c.mass_fractions.clear();
    c.passing_fractions = {0.1, 1};
    EXPECT_NE(key(c).find("passing_fractions': starts at 0.1"), std::string::npos) << key(c);
    c.passing_fractions = {0, 0.9};
    EXPECT_NE(key(c).find("ends at 0.9"), std::string::npos) << key(c);
    c.passing_fractions = {0, 1};
    EXPECT_EQ(key(c), "");
    c.volume_fraction_of_mill = 0.1;
    c.mass_fraction = 0.5;
    EXPECT_NE(key(c).find("not both"), std::string::npos) << key(c);

    // shares: two entries without one, mixed kinds, volume fractions beyond the fill
    OperatingSpec op;
    ChargeComponentSpec a = component("steel", 7800);
    a.diameters_m = {0.05};
    op.charge = {a, a};
    ASSERT_TRUE(charge_shares_problem(op));
    EXPECT_NE(charge_shares_problem(op)->text().find("only one"), std::string::npos);
    op.charge[0].volume_fraction_of_mill = 0.1;
    op.charge[1].mass_fraction = 0.5;
    EXPECT_NE(charge_shares_problem(op)->text().find("share the load by one of them"), std::string::npos);
    op.charge[1].mass_fraction = 0;
    op.charge[0].volume_fraction_of_mill = 0.35;
    op.fill_frac = 0.3;
    EXPECT_EQ(charge_shares_problem(op)->text().substr(0, 21), "key 'operating.fill_f");
    op.charge[0].volume_fraction_of_mill = 0.1;
    EXPECT_FALSE(charge_shares_problem(op));
}

// Two materials, three sizes, in the lab drum: every class gets its mass to
// within one particle, no two overlap (brute force), every particle is clear
// of the lined drum, and the same seed gives the same bed.
TEST(ChargeFilling, MassPerClassNoOverlapsDeterministic) {
    const MillGeometrySpec g; // SetupD100
    ChargeComponentSpec balls = component("steel", 7850), rock = component("rock", 2650);
    balls.diameters_m = {0.02};
    balls.volume_fraction_of_mill = 0.1;
    rock.diameters_m = {0.008, 0.014};
    rock.number_fractions = {0.7, 0.3};
    OperatingSpec op;
    op.fill_frac = 0.25;
    op.charge = {balls, rock};
    const double V = internal_volume_m3(g);
    const auto classes = resolve_charge(op, V);
    ASSERT_EQ(classes.size(), 3u);
    const auto masses = component_masses_kg(op, V);
    for (const ChargeClass& c : classes) {
        EXPECT_LE(std::abs(c.mass_kg() - c.requested_mass_kg), 0.5 * c.particle_mass_kg() + 1e-12);
        EXPECT_GT(c.count, 100);
    }
    EXPECT_NEAR(classes[1].requested_mass_kg + classes[2].requested_mass_kg, masses[1], 1e-9);

    const auto t0 = std::chrono::steady_clock::now();
    const auto a = fill_charge(g, classes, profile_clearance(g), 11);
    const double fill_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(fill_s, 5.0);
    const auto n = counts_per_class(a, classes.size());
    for (std::size_t k = 0; k < classes.size(); ++k)
        EXPECT_EQ(n[k], classes[k].count) << "class " << k;
    ASSERT_LT(a.size(), 8000u); // brute force stays quick
    EXPECT_GE(least_relative_gap(a, classes), 0.01 - 1e-9);
    expect_inside_drum(g, a, classes);

    const auto b = fill_charge(g, classes, profile_clearance(g), 11);
    ASSERT_EQ(a.size(), b.size());
    bool same = true;
    for (std::size_t k = 0; k < a.size(); ++k)
        same &= a[k].pos.x == b[k].pos.x && a[k].pos.y == b[k].pos.y && a[k].pos.z == b[k].pos.z &&
                a[k].charge_class == b[k].charge_class;
    EXPECT_TRUE(same);
    const auto c = fill_charge(g, classes, profile_clearance(g), 12);
    bool differs = false;
    for (std::size_t k = 0; k < std::min(a.size(), c.size()); ++k)
        differs |= a[k].pos.x != c[k].pos.x;
    EXPECT_TRUE(differs);
}

// The ball-mill slice: about 20,000 balls of 40-80 mm in a 5.5 m x
// 0.5 m drum, a 32 % fill, in a few seconds.
TEST(ChargeFilling, IndustrialBallMillSliceIsFast) {
    const MillGeometrySpec g = ball_mill_slice();
    OperatingSpec op;
    op.fill_frac = 0.32;
    op.charge = {bond_balls()};
    const auto classes = resolve_charge(op, internal_volume_m3(g));
    int total = 0;
    for (const auto& c : classes)
        total += c.count;
    EXPECT_GT(total, 12000);
    EXPECT_LT(total, 40000);
    const auto t0 = std::chrono::steady_clock::now();
    const auto p = fill_charge(g, classes, profile_clearance(g), 12345);
    const double fill_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  %d balls in %zu classes filled in %.2f s\n", total, classes.size(), fill_s);
    EXPECT_LT(fill_s, 10.0);
    const auto n = counts_per_class(p, classes.size());
    for (std::size_t k = 0; k < classes.size(); ++k)
        EXPECT_EQ(n[k], classes[k].count);
    expect_inside_drum(g, p, classes);
    // the bed starts at the bottom and stays below the axis plus a little (loose, ~0.5 solid)
    double y_max = -1e9;
    for (const auto& q : p)
        y_max = std::max(y_max, q.pos.y);
    EXPECT_LT(y_max, 0.5);
}

// A 10:1 size ratio: rock 25-250 mm with 125 mm balls, in a small drum so
// that the brute-force overlap check stays quick.
TEST(ChargeFilling, TenToOneSizeRatio) {
    MillGeometrySpec g;
    g.diameter_m = 1.6;
    g.length_m = 0.3;
    g.n_lifters = 16;
    g.lifter.height_m = 0.06;
    g.lifter.base_width_m = 0.1;
    ChargeComponentSpec balls = component("steel", 7800), rock = component("rock", 2700);
    balls.diameters_m = {0.125};
    balls.volume_fraction_of_mill = 0.12;
    rock.sizes_m = {0.025, 0.05, 0.1, 0.25};
    rock.passing_fractions = {0, 0.15, 0.4, 1};
    OperatingSpec op;
    op.fill_frac = 0.25;
    op.charge = {balls, rock};
    const auto classes = resolve_charge(op, internal_volume_m3(g));
    ASSERT_EQ(classes.size(), 4u);
    const auto p = fill_charge(g, classes, profile_clearance(g), 3);
    const auto n = counts_per_class(p, classes.size());
    for (std::size_t k = 0; k < classes.size(); ++k) {
        EXPECT_EQ(n[k], classes[k].count) << "class " << k;
        EXPECT_GT(classes[k].count, 0);
    }
    std::printf("  %zu particles, 25-250 mm rock and 125 mm balls\n", p.size());
    ASSERT_LT(p.size(), 8000u);
    EXPECT_GE(least_relative_gap(p, classes), 0.01 - 1e-9);
    expect_inside_drum(g, p, classes);
}

// A user's liner (mill.user_stl) with taller, steeper lifters than the
// case's: the charge is kept clear of that mesh's own triangles and out of
// its lifters, as the equal-ball filler does.
TEST(ChargeFilling, UserLinerIsFilledClearOfItsOwnTriangles) {
    const MillGeometrySpec spec;
    MillGeometrySpec tall = spec;
    tall.lifter.height_m = 0.07;
    tall.lifter.front_face_angle_deg = 10;
    tall.first_lifter_back_face_deg = 95;
    const MillMesh user = build_mill_mesh(tall, 0);
    ChargeComponentSpec b = component("steel", 7850);
    b.diameters_m = {0.008, 0.016};
    b.mass_fractions = {0.5, 0.5};
    OperatingSpec op;
    op.fill_frac = 0.3;
    op.charge = {b};
    const auto classes = resolve_charge(op, ring_enclosed_volume_m3(user.ring));
    const auto p = fill_charge(spec, classes, mesh_clearance(spec, user.ring, 0.016 * 0.51), 5);
    const auto n = counts_per_class(p, classes.size());
    EXPECT_EQ(n[0], classes[0].count);
    EXPECT_EQ(n[1], classes[1].count);
    const MillProfile tall_profile = build_profile(tall);
    double worst = 1e9; // least clearance from the user's profile, in diameters beyond the radius
    for (const PlacedParticle& q : p) {
        const double d = classes[static_cast<std::size_t>(q.charge_class)].diameter_m;
        worst = std::min(worst, (signed_profile_distance(tall_profile.points, q.pos.x, q.pos.y) - d / 2) / d);
    }
    EXPECT_GE(worst, 0.01 * 0.999);
}

TEST(ChargeFilling, ChargeThatDoesNotFitNamesTheKeys) {
    const MillGeometrySpec g;
    ChargeComponentSpec b = component("steel", 7850);
    b.diameters_m = {0.02};
    OperatingSpec op;
    op.fill_frac = 0.9;
    op.bulk_porosity = 0.0; // solid steel to 90 %: no loose lattice holds it
    op.charge = {b};
    const auto classes = resolve_charge(op, internal_volume_m3(g));
    try {
        fill_charge(g, classes, profile_clearance(g), 1);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("operating.fill_frac"), std::string::npos) << what;
        EXPECT_NE(what.find("operating.charge[0]"), std::string::npos) << what;
        EXPECT_NE(what.find("does not fit"), std::string::npos) << what;
    }
    b.diameters_m = {0.07}; // wider than the 60 mm between the covers
    op.fill_frac = 0.2;
    op.bulk_porosity = 0.4;
    op.charge = {b};
    EXPECT_THROW(fill_charge(g, resolve_charge(op, internal_volume_m3(g)), profile_clearance(g), 1), Error);
}

// The time step follows the smallest particle with its own material: small
// light stiff rock among steel balls sets it, and the Rayleigh step is the
// least over particles of each one's own Rayleigh time.
TEST(ChargeFilling, TimeStepFromTheSmallestParticleAndItsMaterial) {
    MillCaseSpec m;
    ChargeComponentSpec balls = component("steel", 7800), rock = component("rock", 2700);
    balls.diameters_m = {0.02};
    balls.volume_fraction_of_mill = 0.1;
    rock.diameters_m = {0.008, 0.012};
    rock.mass_fractions = {0.4, 0.6};
    m.operating.fill_frac = 0.2;
    m.operating.charge = {balls, rock};
    dem::World w;
    w.materials.add({"steel", 7800, 2e8, 0.3});
    w.materials.add({"rock", 2700, 5e8, 0.25});
    w.materials.add({"technyl", 1140, 1e8, 0.39});
    w.materials.add({"acrylic", 1190, 1e8, 0.37});
    for (const char* a : {"steel", "rock"})
        for (const char* b : {"steel", "rock", "technyl", "acrylic"})
            w.materials.set_interaction(w.materials.id(a), w.materials.id(b),
                                        dem::Interaction{0.5, 0.5, 0.4, 0, true});
    const MillScene sc = build_mill_scene(m, w);
    ASSERT_EQ(w.particles.size(), static_cast<std::size_t>(sc.op.ball_count));
    dem::EngineSettings s = mill_engine_settings({}, m.geometry);
    s.rayleigh_fraction = 0.2;
    w.setup(s);
    const double rock_small = dem::rayleigh_time(0.004, 2700, 5e8, 0.25);
    const double steel = dem::rayleigh_time(0.01, 7800, 2e8, 0.3);
    ASSERT_LT(rock_small, steel);
    EXPECT_DOUBLE_EQ(w.dt(), 0.2 * rock_small);
    // each particle has its class's material, radius and that material's density
    int small_rock = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
        const auto& mat = w.materials[w.particles.material[i]];
        EXPECT_NEAR(w.particles.mass[i], sphere_mass(2 * w.particles.radius[i], mat.density_kg_m3), 1e-15);
        small_rock += mat.name == "rock" && w.particles.radius[i] == 0.004;
    }
    EXPECT_EQ(small_rock, sc.op.charge[1].count);
    // the time-step check sees every material pair present: with a coarse step the
    // shortest contact, small rock on small rock (stiffest pair, lightest spheres), is named
    EXPECT_TRUE(w.warnings().empty());
    s.dt_s = 2e-4;
    w.setup(s);
    ASSERT_FALSE(w.warnings().empty());
    EXPECT_NE(w.warnings().back().find("sphere-sphere contact of 'rock' with 'rock'"), std::string::npos)
        << w.warnings().back();
}
