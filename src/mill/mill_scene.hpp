#pragma once
// A mill case -> World: the lined drum as three rotating walls (ring, cover1,
// cover2) whose groups are the lifter faces and covers, and the ball load
// filled without overlaps. The materials must be in the World already.
#include "dem/world.hpp"
#include "mill/mill_mesh.hpp"
#include "mill/mill_spec.hpp"
#include "mill/operating.hpp"

namespace ms::mill {

struct MillScene {
    MillMesh mesh;
    OperatingCondition op;
    dem::Kinematics motion; // of the drum: about z through the origin
    double ramp_end_s = 0;
    double revolution_s = 0;
};

/// Geometry, condition and drive without building anything (dry run).
MillScene describe_mill_scene(const MillCaseSpec& m);
/// Walls, groups (world group ids = mesh group ids) and balls into w; does
/// not call World::setup (the caller may load a checkpoint first). Throws
/// ms::Error when w already has groups or a material is not in w.
MillScene build_mill_scene(const MillCaseSpec& m, dem::World& w);

/// The engine settings a mill run needs on top of the case's: torques of wall
/// groups about the drum axis, the ring's time-averaged force per triangle
/// (Fig. 4b) always accumulated, and for a periodic slice the period along z.
dem::EngineSettings mill_engine_settings(dem::EngineSettings case_settings, const MillGeometrySpec& g);

} // namespace ms::mill
