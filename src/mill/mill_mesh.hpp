#pragma once
// The lined drum of a mill as triangle meshes: the ring (liner + lifters, one
// wall) and the two covers (one wall each), in the body frame.
//
// Conventions (docs/mill-geometry.md): drum axis z, back cover (cover1) at
// z = 0, front cover (cover2, the transparent one) at z = L; angles from +x,
// growing counter-clockwise seen from +z (the sense of rotation). Going CCW
// from a lifter's back face (BF, radial, trailing) one crosses its top face
// (TF), its front face (FF, leading) and then the adjacent liner (AL) up to
// the next lifter's BF. Every triangle normal points into the drum interior.
// A lifter's angle is that of its BF foot on the liner; its outline comes
// from its row's profile (mill/lifter_outline.hpp).
#include <string>
#include <vector>

#include "common/file_schema.hpp"
#include "common/vec3.hpp"
#include "dem/walls.hpp"
#include "mill/lifter_outline.hpp"
#include "mill/mill_spec.hpp"

namespace ms::mill {

/// The four wall groups of one lifter, in the order of their group ids
/// (the one face enum, common/file_schema.hpp).
using ms::face_name;
using ms::kFacesPerLifter;
using ms::LifterFace;

/// The lined cross-section, a CCW polygon in the xy plane (z = 0), interior on
/// the left. Edge k runs from point k to point k+1 (mod size) and belongs to
/// group edge_group[k] (relative: lifter i face f -> 4 i + f).
struct MillProfile {
    std::vector<Vec3> points;
    std::vector<int> edge_group;
    double area_m2() const; // shoelace
};
/// Throws LinerError naming the case key when the liner cannot be built: a
/// lifter that cannot be (lifter_outline), lifters overlapping their
/// neighbours, an outline crossing its neighbour's liner.
MillProfile build_profile(const MillGeometrySpec& spec);

struct MillMesh {
    dem::TriangleMesh ring;               // liner + lifters (technyl)
    dem::TriangleMesh cover1, cover2;     // back cover z = 0, front cover z = L (acrylic)
    dem::GroupId first_group = 0;         // group id of group_names[0]
    std::vector<std::string> group_names; // index = group id - first_group
    std::vector<int> group_wall;          // per group: 0 ring, 1 cover1, 2 cover2
    int n_lifters = 0;                    // lifters named lifter{i}_* (0 for user meshes without them)
    double length_m = 0;                  // L

    dem::GroupId lifter_group(int lifter, LifterFace f) const;
    dem::GroupId cover1_group() const;
    dem::GroupId cover2_group() const;
    /// Group id by name; throws ms::Error listing the known names if absent.
    dem::GroupId group_id(const std::string& name) const;
    bool has_group(const std::string& name) const;
    std::size_t n_triangles() const {
        return ring.n_triangles() + cover1.n_triangles() + cover2.n_triangles();
    }
};

/// Build the SetupD100-style drum. Group ids: lifter i face f -> first_group +
/// 4 i + f (f as LifterFace), then cover1, cover2. Lifter 0's BF foot lies at
/// spec.first_lifter_back_face_deg, lifter i at that + i 360/N_lf; the
/// covers reach the shell, radius D_M/2.
MillMesh build_mill_mesh(const MillGeometrySpec& spec, dem::GroupId first_group);

/// Covers as flat discs of radius D_M/2 triangulated in concentric rings of
/// roughly equilateral triangles (edge ~ target_edge_m), normal +z at z = 0
/// (facing_plus_z) or -z.
dem::TriangleMesh build_cover_disc(double radius_m, double z_m, bool facing_plus_z, double target_edge_m,
                                   dem::GroupId group);

/// The three walls (ring, cover1, cover2) carrying the meshes, with materials
/// and one shared motion. Groups must be registered with the world in
/// group_names order so that the world's ids equal first_group + index.
std::vector<dem::Wall> make_mill_walls(const MillMesh& mesh, dem::MaterialId ring_material,
                                       dem::MaterialId cover_material, const dem::Kinematics& motion);

/// Write ring.stl, cover1.stl, cover2.stl into dir (created if missing) and,
/// when per_group, one <group name>.stl per group. Binary STL, metres.
void export_stl(const MillMesh& mesh, const std::string& dir, bool per_group = false);

/// A user's liner geometry, one STL per group; the group name is the file
/// stem. Stems "cover1" and "cover2" become the covers, all others the ring.
/// Lifters are counted from stems lifter{i}_BF. scale converts file units to m.
MillMesh load_mill_mesh_from_stl(const std::vector<std::string>& files, dem::GroupId first_group,
                                 double length_m, double scale = 1.0);

} // namespace ms::mill
