#pragma once
// Case -> World for a mill: materials and interactions from the case, the
// lined drum as three rotating walls (ring, cover1, cover2) whose groups are
// the lifter faces and covers, and the ball load filled without overlaps.
#include "dem/world.hpp"
#include "io/case_spec.hpp"
#include "mill/mill_mesh.hpp"
#include "mill/operating.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::sensors {

struct MillScene {
    mill::MillMesh mesh;
    mill::OperatingCondition op;
    dem::Kinematics motion;
    SensorLayout layout;
    double ramp_end_s = 0;
    double revolution_s = 0;
    dem::EngineSettings settings;
};

/// Build everything but do not call World::setup (the caller may load a checkpoint first).
MillScene build_mill_scene(const io::CaseSpec& spec, dem::World& w);
/// Same without particles (dry run: geometry and condition only).
MillScene describe_mill_scene(const io::CaseSpec& spec);

} // namespace ms::sensors
