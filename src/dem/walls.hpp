#pragma once
// Rigid walls: infinite planes and triangle meshes. A wall is a rigid body that
// is fixed or turns about an axis with omega(t). Geometry is stored in the
// wall's body frame; contacts are found by taking particles into that frame,
// so a turning mesh never has its triangles re-binned.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/vec3.hpp"
#include "dem/materials.hpp"

namespace ms::dem {

/// Rotation about a fixed axis: omega ramps linearly from 0 at t = ramp_start_s
/// to omega_rad_s at ramp_end_s, then stays constant. ramp_end_s <= ramp_start_s
/// means a step to omega_rad_s at ramp_start_s. Positive omega turns
/// counter-clockwise about axis_dir (right-hand rule).
struct Kinematics {
    Vec3 axis_point{0, 0, 0};
    Vec3 axis_dir{0, 0, 1}; // unit
    double omega_rad_s = 0;
    double ramp_start_s = 0;
    double ramp_end_s = 0;

    bool moving() const { return omega_rad_s != 0; }
    double omega_at(double t) const;
    /// Rotation angle at time t (closed-form integral of omega_at, so it never drifts).
    double angle_at(double t) const;
};

/// The pose of a turning wall at one instant: rotation by `angle` about the
/// axis. cos/sin are computed once per step, not once per particle.
struct WallPose {
    double angle = 0;    // rad, body frame -> world rotation about axis_dir
    double omega = 0;    // rad/s
    double c = 1, s = 0; // cos(angle), sin(angle)
    Vec3 axis_point, axis_dir{0, 0, 1};

    void set(double a) {
        angle = a;
        c = std::cos(a);
        s = std::sin(a);
    }
    Vec3 rot(const Vec3& v, double sn) const {
        return v * c + cross(axis_dir, v) * sn + axis_dir * (dot(axis_dir, v) * (1 - c));
    }
    Vec3 dir_to_world(const Vec3& d) const { return rot(d, s); }
    Vec3 dir_to_body(const Vec3& d) const { return rot(d, -s); }
    Vec3 to_world(const Vec3& body) const { return axis_point + dir_to_world(body - axis_point); }
    Vec3 to_body(const Vec3& world) const { return axis_point + dir_to_body(world - axis_point); }
    Vec3 velocity_at(const Vec3& world) const { return cross(axis_dir * omega, world - axis_point); }
    Vec3 angular_velocity() const { return axis_dir * omega; }
};

using GroupId = std::uint16_t;

struct Plane {
    Vec3 point;  // body frame
    Vec3 normal; // unit, pointing into the particle side
    GroupId group = 0;
};

/// Triangle soup with per-triangle group. Vertices are in the body frame.
struct TriangleMesh {
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<GroupId> triangle_group;

    std::size_t n_triangles() const { return triangles.size(); }
    void add_triangle(const Vec3& a, const Vec3& b, const Vec3& c, GroupId g);
    /// Append another mesh (vertices shifted, groups kept).
    void append(const TriangleMesh& other);
};

/// A wall is either a set of planes or one mesh, with one material and one motion.
struct Wall {
    std::string name;
    MaterialId material = 0;
    Kinematics kinematics;
    std::vector<Plane> planes;
    TriangleMesh mesh;
    /// For output only, on a wall of one plane: triangles in that plane (a
    /// cover's disc). Contacts stay exact on the plane; each one's force is
    /// also summed on the map triangle under its contact point, so the
    /// per-triangle force sums and the VTK drum show where the plane is loaded.
    TriangleMesh plane_map;

    WallPose pose_at(double t) const;
    /// Triangles of the wall's output surface: the mesh's, then the plane map's.
    std::size_t output_triangles() const { return mesh.n_triangles() + plane_map.n_triangles(); }
    /// Per output triangle (the mesh's, then the plane map's): its area, m^2, and its group (a
    /// plane map's triangles belong to the wall's one plane).
    std::vector<double> output_triangle_areas() const;
    std::vector<GroupId> output_triangle_groups() const;
};

/// A named surface. Every plane and triangle belongs to exactly one group; the
/// engine accumulates per group the force the particles exert on it.
struct WallGroup {
    std::string name;
    std::uint16_t wall = 0; // owning wall
};

} // namespace ms::dem
