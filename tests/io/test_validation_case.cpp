// Input validation of case files (issue 6, item 4): for every table an
// unknown key gets a "did you mean", every value reader rejects a wrong type,
// and every range check a bad value, each with the full message a user sees
// (file:line: key 'table.key': ...). test_case_parser.cpp covers the
// parser's general behaviour; this file is the catalogue of messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "io/case_spec.hpp"

using namespace ms;
using namespace ms::io;

namespace {

const std::string kGeneric = R"([simulation]
end_time_s = 0.1

[[materials]]
name = "steel"
density_kg_m3 = 7800
youngs_modulus_pa = 1e8

[[interactions]]
materials = ["steel", "steel"]
restitution = 0.9
mu_static = 0.4

[[particles]]
position_m = [0, 0.1, 0]
radius_m = 0.01
material = "steel"

[[walls]]
name = "floor"
type = "plane"
material = "steel"
point_m = [0, 0, 0]
normal = [0, 1, 0]

[walls.rotation]
omega_rad_s = 1

[output]
vtk_interval_s = 0.01
)";

const std::string kMill = R"([mill]
n_lifters = 30

[mill.lifter]
height_m = 0.034

[operating]
speed_frac = 0.75

[sensors]
sample_rate_hz = 2000

[schedule]
revolutions = 5
)";

std::string error_of(const std::string& text) {
    try {
        parse_case(text, "case.toml");
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

/// base with the first occurrence of `from` replaced by `to`.
std::string edit(const std::string& base, const std::string& from, const std::string& to) {
    const auto pos = base.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos == std::string::npos) return base;
    return std::string(base).replace(pos, from.size(), to);
}

int line_of(const std::string& text, const std::string& needle) {
    const auto pos = text.find(needle);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

struct BadInput {
    const std::string* base;
    std::string from, to; // edit applied to the base case
    std::string expect;   // the message after "case.toml:LINE: "
};

void expect_messages(const std::vector<BadInput>& cases) {
    for (const BadInput& c : cases) {
        const std::string text = edit(*c.base, c.from, c.to);
        // The message points at the key it names: the last line of the edit.
        const std::string last_line = c.to.substr(c.to.rfind('\n') + 1);
        const std::string want = "case.toml:" + std::to_string(line_of(text, last_line)) + ": " + c.expect;
        EXPECT_EQ(error_of(text), want) << "edit: " << c.to;
    }
}

} // namespace

// One misspelt key per table: the message names the table and the key it
// most likely was (edit distance <= max(2, a third of the word)).
TEST(ValidationCase, UnknownKeyInEveryTableSuggestsTheKey) {
    const std::string* g = &kGeneric;
    const std::string* m = &kMill;
    expect_messages({
        {g, "end_time_s = 0.1", "end_time = 0.1",
         "key 'simulation.end_time': unknown key in [simulation]; did you mean 'end_time_s'?"},
        {g, "density_kg_m3 = 7800", "densty_kg_m3 = 7800",
         "key 'materials[0].densty_kg_m3': unknown key in [materials]; did you mean 'density_kg_m3'?"},
        {g, "mu_static = 0.4", "mu_statc = 0.4",
         "key 'interactions[0].mu_statc': unknown key in [interactions]; did you mean 'mu_static'?"},
        {g, "position_m = [0, 0.1, 0]", "positon_m = [0, 0.1, 0]",
         "key 'particles[0].positon_m': unknown key in [particles]; did you mean 'position_m'?"},
        {g, "point_m = [0, 0, 0]", "pointm = [0, 0, 0]",
         "key 'walls[0].pointm': unknown key in [walls]; did you mean 'point_m'?"},
        {g, "omega_rad_s = 1", "omega_rad = 1",
         "key 'walls[0].rotation.omega_rad': unknown key in [walls.rotation]; did you mean 'omega_rad_s'?"},
        {g, "vtk_interval_s = 0.01", "vtk_intervall_s = 0.01",
         "key 'output.vtk_intervall_s': unknown key in [output]; did you mean 'vtk_interval_s'?"},
        {m, "n_lifters = 30", "n_lifter = 30",
         "key 'mill.n_lifter': unknown key in [mill]; did you mean 'n_lifters'?"},
        {m, "height_m = 0.034", "hieght_m = 0.034",
         "key 'mill.lifter.hieght_m': unknown key in [mill.lifter]; did you mean 'height_m'?"},
        {m, "speed_frac = 0.75", "sped_frac = 0.75",
         "key 'operating.sped_frac': unknown key in [operating]; did you mean 'speed_frac'?"},
        {m, "sample_rate_hz = 2000", "sample_rate = 2000",
         "key 'sensors.sample_rate': unknown key in [sensors]; did you mean 'sample_rate_hz'?"},
        {m, "revolutions = 5", "revolution = 5",
         "key 'schedule.revolution': unknown key in [schedule]; did you mean 'revolutions'?"},
        {m, "[schedule]", "[schedul]", "key 'schedul': unknown table [schedul]; did you mean 'schedule'?"},
    });
}

// A key nothing like any valid one lists what is valid instead of guessing.
TEST(ValidationCase, UnknownKeyWithoutNearMatchListsTheValidKeys) {
    const std::string text = edit(kGeneric, "vtk_interval_s = 0.01", "colour = 1");
    EXPECT_EQ(error_of(text), "case.toml:" + std::to_string(line_of(text, "colour")) +
                                  ": key 'output.colour': unknown key in [output]; valid here: "
                                  "particles_csv_interval_s, vtk_interval_s, groups_csv_interval_s, "
                                  "checkpoint_interval_s, checkpoint_interval_wall_s, "
                                  "vtk_window_frames_per_revolution, vtk_particles, "
                                  "vtk_meshes");
}

// Every kind of value reader: number, integer, boolean, string, [x, y, z],
// array of numbers, array of strings, table.
TEST(ValidationCase, WrongTypes) {
    const std::string* g = &kGeneric;
    const std::string* m = &kMill;
    expect_messages({
        {g, "end_time_s = 0.1", "end_time_s = \"0.1\"",
         "key 'simulation.end_time_s': expected a number, got a string"},
        {g, "end_time_s = 0.1", "end_time_s = 0.1\nthreads = 2.5",
         "key 'simulation.threads': expected an integer, got a float"},
        {g, "vtk_interval_s = 0.01", "vtk_particles = 1",
         "key 'output.vtk_particles': expected true or false, got an integer"},
        {g, "name = \"steel\"", "name = 7", "key 'materials[0].name': expected a string, got an integer"},
        {g, "position_m = [0, 0.1, 0]", "position_m = 0.1",
         "key 'particles[0].position_m': expected an array of 3 numbers [x, y, z], got a float"},
        {g, "position_m = [0, 0.1, 0]", "position_m = [0, \"up\", 0]",
         "key 'particles[0].position_m': element 1 is a string, expected a number"},
        {g, "materials = [\"steel\", \"steel\"]", "materials = [\"steel\", 2]",
         "key 'interactions[0].materials': expected an array of strings, found an integer"},
        {m, "sample_rate_hz = 2000", "theta0_deg = [90, \"x\"]",
         "key 'sensors.theta0_deg': expected an array of numbers, found a string"},
        {m, "n_lifters = 30", "user_stl = \"liner.stl\"",
         "key 'mill.user_stl': expected an array of strings, got a string"},
        {g, "[walls.rotation]\nomega_rad_s = 1", "rotation = 1",
         "key 'walls[0].rotation': expected a table [walls.rotation], got an integer"},
        {g, "end_time_s = 0.1", "end_time_s = 1979-05-27",
         "key 'simulation.end_time_s': expected a number, got a date"},
    });
}

// TOML has nan and inf literals and 64-bit integers; none may reach the engine.
TEST(ValidationCase, NonFiniteAndOverflowingNumbers) {
    const std::string* g = &kGeneric;
    expect_messages({
        {g, "end_time_s = 0.1", "end_time_s = nan", "key 'simulation.end_time_s': must be a finite number"},
        {g, "radius_m = 0.01", "radius_m = inf", "key 'particles[0].radius_m': must be a finite number"},
        {g, "position_m = [0, 0.1, 0]", "position_m = [0, -inf, 0]",
         "key 'particles[0].position_m': must be a finite number"},
        {g, "end_time_s = 0.1", "end_time_s = 0.1\nthreads = 9999999999",
         "key 'simulation.threads': integer out of range"},
    });
}

// Range checks not in test_case_parser.cpp's PhysicallyImpossibleValues.
TEST(ValidationCase, OutOfRangeValues) {
    const std::string* g = &kGeneric;
    const std::string* m = &kMill;
    expect_messages({
        {g, "end_time_s = 0.1", "end_time_s = 0.1\nrayleigh_fraction = 1.5",
         "key 'simulation.rayleigh_fraction': must be in (0, 1], got 1.5"},
        {g, "end_time_s = 0.1", "end_time_s = 0.1\ndt_s = -1e-5",
         "key 'simulation.dt_s': must be >= 0, got -1e-05"},
        {g, "end_time_s = 0.1", "end_time_s = 0.1\nthreads = -2",
         "key 'simulation.threads': must be >= 0, got -2"},
        {g, "end_time_s = 0.1", "end_time_s = 0.1\ntorque_axis_dir = [0, 0, 0]",
         "key 'simulation.torque_axis_dir': must be a non-zero direction"},
        {g, "mu_static = 0.4", "mu_static = 0.4\nmu_rolling = -0.01",
         "key 'interactions[0].mu_rolling': must be >= 0, got -0.01"},
        {g, "omega_rad_s = 1", "omega_rad_s = 1\nramp_start_s = 0.5\nramp_end_s = 0.2",
         "key 'walls[0].rotation.ramp_end_s': must be >= ramp_start_s (0.2 < 0.5)"},
        {g, "omega_rad_s = 1", "omega_rad_s = 1\naxis_dir = [0, 0, 0]",
         "key 'walls[0].rotation.axis_dir': must be a non-zero direction"},
        {g, "vtk_interval_s = 0.01", "vtk_interval_s = -0.01",
         "key 'output.vtk_interval_s': must be >= 0, got -0.01"},
        {g, "vtk_interval_s = 0.01", "checkpoint_interval_wall_s = -60",
         "key 'output.checkpoint_interval_wall_s': must be >= 0, got -60"},
        {m, "n_lifters = 30", "n_lifters = -1", "key 'mill.n_lifters': must be >= 2, got -1"},
        {m, "n_lifters = 30", "n_lifters = 1", "key 'mill.n_lifters': must be >= 2, got 1"},
        {m, "n_lifters = 30", "liner_segments = -1", "key 'mill.liner_segments': must be >= 0, got -1"},
        {m, "n_lifters = 30", "diameter_m = 0", "key 'mill.diameter_m': must be > 0, got 0"},
        {m, "height_m = 0.034", "height_m = 0.5",
         "key 'mill.lifter.height_m': must be smaller than the mill radius"},
        {m, "height_m = 0.034", "front_face_angle_deg = 80",
         "key 'mill.lifter.front_face_angle_deg': must be in [0, 80), got 80"},
        {m, "height_m = 0.034", "front_face_angle_deg = -1",
         "key 'mill.lifter.front_face_angle_deg': must be in [0, 80), got -1"},
        {m, "height_m = 0.034", "front_face_angle_deg = 60\nbase_width_m = 0.04774",
         "key 'mill.lifter.base_width_m': the lifter has no top face: base_width_m - height_m "
         "tan(front_face_angle_deg) = -0.01115 m must be positive"},
        {m, "speed_frac = 0.75", "speed_frac = -0.75", "key 'operating.speed_frac': must be > 0, got -0.75"},
        {m, "speed_frac = 0.75", "fill_frac = 1.2", "key 'operating.fill_frac': must be in (0, 1), got 1.2"},
        {m, "speed_frac = 0.75", "mass_scale = 2", "key 'operating.mass_scale': must be in (0, 1], got 2"},
        {m, "speed_frac = 0.75", "table_mass_kg = [60, 90]\ntable_fill = [0.2, 0.1]",
         "key 'operating.table_fill': must be increasing"},
        {m, "speed_frac = 0.75", "table_mass_kg = [60]\ntable_fill = [0.3]",
         "key 'operating.table_fill': needs at least 2 fill levels"},
        {m, "speed_frac = 0.75", "table_fill = [0.2, 0.3]\ntable_mass_kg = [60]",
         "key 'operating.table_mass_kg': has 1 values but table_fill has 2"},
        {m, "sample_rate_hz = 2000", "sample_rate_hz = 0",
         "key 'sensors.sample_rate_hz': must be > 0, got 0"},
        {m, "revolutions = 5", "revolutions = 0", "key 'schedule.revolutions': must be > 0, got 0"},
        {m, "revolutions = 5", "settle_s = -1", "key 'schedule.settle_s': must be >= 0, got -1"},
    });
}

// A mill case that names a user liner STL which is not there fails at parse
// time, before any simulation starts.
TEST(ValidationCase, MissingUserStl) {
    const std::string text = edit(kMill, "n_lifters = 30", "user_stl = [\"no-such-liner.stl\"]");
    const std::string msg = error_of(text);
    EXPECT_EQ(msg.rfind("case.toml:" + std::to_string(line_of(text, "user_stl")) +
                            ": key 'mill.user_stl': STL file not found: ",
                        0),
              0u)
        << msg;
    EXPECT_NE(msg.find("no-such-liner.stl"), std::string::npos) << msg;
}

// A path the OS rejects (longer than PATH_MAX) is still "not found", not an
// internal filesystem error.
TEST(ValidationCase, OverlongStlPathIsAnInputError) {
    const std::string name(5000, 'a');
    const std::string wall =
        "\n[[walls]]\nname = \"drum\"\ntype = \"stl\"\nmaterial = \"steel\"\nfile = \"" + name + ".stl\"\n";
    const std::string msg = error_of(kGeneric + wall);
    EXPECT_NE(msg.find("key 'walls[1].file': STL file not found: "), std::string::npos) << msg.substr(0, 200);
    const std::string mill = edit(kMill, "n_lifters = 30", "user_stl = [\"" + name + ".stl\"]");
    const std::string m2 = error_of(mill);
    EXPECT_NE(m2.find("key 'mill.user_stl': STL file not found: "), std::string::npos) << m2.substr(0, 200);
}

// Found by fuzz_case_parser: directions are normalized on reading, and
// normalizing (1, 0, -1)/sqrt(2) once more moved it by an ulp, so
// case.resolved.toml did not parse back to itself and `simulate --resume`
// refused the run's own checkpoint ("written for another case").
TEST(ValidationCase, ResolvedCaseIsAFixedPointForTiltedDirections) {
    std::string text = edit(kGeneric, "normal = [0, 1, 0]", "normal = [1, 0, -1]");
    text = edit(text, "omega_rad_s = 1", "omega_rad_s = 1\naxis_dir = [0, 1, 1]");
    text = edit(text, "end_time_s = 0.1", "end_time_s = 0.1\ntorque_axis_dir = [0, 3, 3]");
    const std::string once = resolved_toml(parse_case(text, "case.toml"));
    const std::string twice = resolved_toml(parse_case(once, "case.toml"));
    EXPECT_EQ(once, twice);
}
