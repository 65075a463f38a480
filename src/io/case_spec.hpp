#pragma once
// A case file, parsed and validated, with every default filled in. The
// parser (case_parser.cpp) is the only place that knows TOML; everything else
// (scene builder, mill run, writers) reads these plain structs.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/vec3.hpp"
#include "dem/materials.hpp"
#include "dem/world.hpp"
#include "mill/mill_spec.hpp"

namespace ms::io {

/// [simulation]: the run's end and threads, and the engine's own settings,
/// into which its keys go straight (case_keys.cpp binds them to the members).
struct SimulationSpec {
    double end_time_s = 0; // required for generic scenes; 0 in a mill case: derived from [schedule]
    int threads = 0;       // 0: all available
    dem::EngineSettings engine{};
};

struct InteractionSpec {
    std::string material_a, material_b;
    dem::Interaction values;
};

struct ParticleSpec {
    Vec3 position_m, velocity_m_s, angular_velocity_rad_s;
    double radius_m = 0;
    std::string material;
};

enum class Arrangement { Lattice, Random };

/// A box filled with spheres: lattice sites (spacing) or random positions
/// (count). Radii are uniform in [radius_min_m, radius_max_m].
struct BlockSpec {
    std::string material;
    double radius_min_m = 0, radius_max_m = 0;
    Vec3 min_corner_m, max_corner_m;
    Arrangement arrangement = Arrangement::Lattice;
    int count = 0;        // random: required; lattice: 0 = every site
    double spacing_m = 0; // lattice: centre distance; 0 -> 2.02 radius_max_m
    Vec3 velocity_m_s;
    int seed = 1;
};

enum class WallType { Plane, Stl };

struct WallSpec {
    std::string name;
    WallType type = WallType::Plane;
    std::string material;
    Vec3 point_m, normal; // plane
    std::string file;     // stl: absolute path (resolved relative to the case file)
    double scale = 1.0;   // stl: multiplies the file's coordinates (1e-3 for mm)
    std::string group;    // wall group name; defaults to the wall's name
    dem::Kinematics rotation;
};

struct OutputSpec {
    double particles_csv_interval_s = 0; // 0: off
    double vtk_interval_s = 0;           // 0: off
    double groups_csv_interval_s = 1e-3; // 0: off; each row is the mean over the interval
    double checkpoint_interval_s = 0;    // simulated time; 0: off
    // wall-clock time; 0: off. On by default: a kill -9 or a power cut costs at most this much
    double checkpoint_interval_wall_s = 300;
    int vtk_window_frames_per_revolution = 24; // mill runs: frames over the window's first revolution
    bool vtk_particles = true;
    bool vtk_meshes = true;
};

/// The mill part of a case (defined with the mill, which builds from it).
using MillCaseSpec = mill::MillCaseSpec;

struct CaseSpec {
    std::string source_path; // the case file as given (for messages)
    std::string source_dir;  // absolute directory of the case file
    SimulationSpec simulation;
    std::vector<dem::Material> materials;
    std::vector<InteractionSpec> interactions;
    std::vector<ParticleSpec> particles;
    std::vector<BlockSpec> blocks;
    std::vector<WallSpec> walls;
    OutputSpec output;
    std::optional<MillCaseSpec> mill;
    std::vector<std::string> warnings; // legal but suspicious input (logged by simulate)
};

/// A command-line override of one case value, e.g. {"operating.speed_frac", "0.8"}.
/// The value is TOML syntax (numbers, booleans, "strings", [arrays]).
using Override = std::pair<std::string, std::string>;

/// Read, apply the overrides, validate and fill defaults. Throws ms::Error
/// naming file, line and key for every kind of bad input.
CaseSpec load_case(const std::string& path, const std::vector<Override>& overrides = {});
/// Same, from text (path is used for messages and for relative STL paths).
CaseSpec parse_case(const std::string& toml_text, const std::string& path,
                    const std::vector<Override>& overrides = {});

/// The resolved case as TOML, every default written out; parse_case of it
/// gives the same CaseSpec.
std::string resolved_toml(const CaseSpec& c);

/// Re-resolve c with one more override (validated like a file value).
void apply_override(CaseSpec& c, const Override& o);

/// The short command-line options of `simulate` as overrides: --speed and
/// --fill map to operating.speed_frac and operating.fill_frac.
Override speed_override(double speed_frac);
Override fill_override(double fill_frac);

const char* normal_model_name(dem::NormalModel m);
const char* rolling_model_name(dem::RollingModel m);

} // namespace ms::io
