// Virtual sensors on a general liner (docs/mill-geometry.md, "General liner
// profiles"): a high-low SAG ring with inclined back faces. The sensors sit
// at the BF feet, on the regular pitch, for the parametric drum and for the
// same drum read back from its STL files.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "mill/mill_measure.hpp"
#include "mill/mill_mesh.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::sensors {
namespace {

mill::MillGeometrySpec sag_high_low() {
    mill::MillGeometrySpec g;
    g.diameter_m = 10.4;
    g.length_m = 0.5;
    g.n_lifters = 64;
    g.plate_thickness_m = 0.075;
    g.liner_segments = 0;
    mill::LifterProfile high;
    high.height_m = 0.2;
    high.base_width_m = 0;
    high.top_width_m = 0.15;
    high.front_face_angle_deg = 25;
    high.back_face_angle_deg = 10;
    mill::LifterProfile low = high;
    low.height_m = 0.15;
    g.lifter_rows = {high, low};
    return g;
}

TEST(LinerSensors, HighLowSensorsSitAtTheBackFaceFeet) {
    const mill::MillGeometrySpec g = sag_high_low();
    const mill::MillMesh mesh = mill::build_mill_mesh(g, 0);
    mill::SensorSpec spec;
    spec.all_lifters = true;
    const SensorLayout L = make_layout(mesh, g, spec);
    ASSERT_EQ(L.sensors.size(), 64u);
    for (int i = 0; i < 64; ++i) {
        const auto& s = L.sensors[static_cast<std::size_t>(i)];
        EXPECT_NEAR(s.theta0_deg, std::fmod(90.0 + 5.625 * i, 360.0), 1e-9);
        const auto rel = [&](double a) { return std::remainder(a - s.theta0_deg, 360.0); };
        // the inclined BF presses 90 - 10 deg ahead of its foot; its centroid leans back with it
        EXPECT_NEAR(rel(s.geometry[static_cast<int>(mill::LifterFace::BF)].normal_angle_deg), 80, 1e-9);
        EXPECT_NEAR(rel(s.geometry[static_cast<int>(mill::LifterFace::FF)].normal_angle_deg), -65, 1e-9);
        EXPECT_GT(rel(s.geometry[static_cast<int>(mill::LifterFace::BF)].centroid_angle_deg), 0.1);
        // the high row's top is 50 mm nearer the axis than the low row's
        const double top_r = s.geometry[static_cast<int>(mill::LifterFace::TF)].centroid_radius_m;
        EXPECT_LT(top_r, 5.125 - (i % 2 == 0 ? 0.2 : 0.15) + 0.01) << i;
    }
    spec.all_lifters = false;
    spec.theta0_deg = {95.625}; // lifter 1, a low one
    EXPECT_EQ(make_layout(mesh, g, spec).sensors.at(0).lifter, 1);
}

// The same drum as a user's STL files: the back faces lean, so their feet,
// not their centroids, give the sensors' angles (float STL: 1e-4 deg).
TEST(LinerSensors, UserMeshOfInclinedBackFacesStartsAtTheirFeet) {
    const mill::MillGeometrySpec g = sag_high_low();
    const mill::MillMesh mesh = mill::build_mill_mesh(g, 0);
    const auto dir = std::filesystem::temp_directory_path() / "ms_liner_sensors_stl";
    std::filesystem::remove_all(dir);
    mill::export_stl(mesh, dir.string(), true);
    std::vector<std::string> files;
    for (const auto& name : mesh.group_names)
        files.push_back((dir / (name + ".stl")).string());
    const mill::MillMesh user = mill::load_mill_mesh_from_stl(files, 0, g.length_m);
    const std::vector<double> feet = mill::back_face_angles_deg(user);
    ASSERT_EQ(feet.size(), 64u);
    for (int i = 0; i < 64; ++i)
        EXPECT_NEAR(std::remainder(feet[static_cast<std::size_t>(i)] - (90.0 + 5.625 * i), 360.0), 0, 1e-4)
            << i;
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace ms::sensors
