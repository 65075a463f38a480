#pragma once
// Geometry measured back from a built mesh: the face angles of eqs. 8-11 and
// the internal volume. Nothing here reads the spec's lifter dimensions; the
// tests use it to check that the mesh is the lifter the paper describes.
#include <array>
#include <vector>

#include "dem/walls.hpp"
#include "mill/mill_mesh.hpp"

namespace ms::mill {

/// Angles of one lifter, in degrees, relative to the angle of its BF foot,
/// the BF's vertex farthest from the axis (positive CCW, the sense of
/// rotation); lengths along the radial through that foot (n) and across it (s).
///
/// Paper definitions (eqs. 8-11), evaluated on the measured lifter: the paper
/// places the face centres on the lifter "as if the curvature of the ring did
/// not exist" (Fig. 10c), i.e. on the trapezoid whose base is the tangent to
/// the liner at the BF foot. gamma: centre of the TF (its area centroid);
/// epsilon: centre of the FF prolonged to that projected base (the point of
/// the FF plane at mid-height h/2); beta = 2 (epsilon - gamma); xi = pitch/2 +
/// beta/2 with the pitch measured between consecutive back faces.
///
/// Centroid definitions (what a sheet's force acts around on the real,
/// curved-ring lifter): area centroids of the FF and AL groups, and the angle
/// of the FF foot where the AL starts. They differ from epsilon, beta, xi by
/// 0.07-0.2 deg because the real FF ends on the liner circle, not on the
/// projected base (docs/mill-geometry.md).
struct MeasuredAngles {
    double gamma_deg = 0, epsilon_deg = 0, beta_deg = 0, xi_deg = 0;      // paper, eqs. 8-11
    double tf_centroid_deg = 0, ff_centroid_deg = 0, al_centroid_deg = 0; // area centroids
    double base_angle_deg = 0;                                            // FF foot = AL start
    double pitch_deg = 0;                                                 // BF to next BF
    // lifter dimensions measured from the faces: ring_radius_m is the liner's (the BF foot's distance
    // from the axis), shell_radius_m the covers' (the liner plus its plate); the height runs from the
    // foot to the lifter's vertex nearest the axis along n, the top width is the TF's extent in s
    double ring_radius_m = 0, shell_radius_m = 0, height_m = 0, top_width_m = 0, projected_base_width_m = 0;
    double front_face_angle_deg = 0; // the FF's lean from n (its area-weighted normal)
    double back_face_angle_deg = 0;  // the BF's lean back from n, away from the FF (its normal)
};

/// Measure lifter `lifter` of a mesh built by build_mill_mesh (or a user mesh
/// with the same group names). Throws ms::Error if a face group is empty.
MeasuredAngles measure_face_angles(const MillMesh& mesh, int lifter = 0);

/// One sheet of a lifter as a force acts around it: its area centroid (body
/// frame, t = 0) and its area-weighted mean normal. The compressive normal
/// points into the sheet (opposite to the mesh normal, which points to the
/// particles): a force of balls pressing on the sheet has F . n > 0.
struct SheetGeometry {
    Vec3 centroid{};               // m, body frame
    double centroid_radius_m = 0;  // distance of the centroid from the drum axis
    double centroid_angle_deg = 0; // polar angle of the centroid at t = 0
    double normal_angle_deg = 0;   // polar angle of the compressive normal (x-y part)
    double area_m2 = 0;
};

/// The four sheets of lifter `lifter`, in mill::LifterFace order (FF, BF, TF,
/// AL). Throws ms::Error if a group is empty.
std::array<SheetGeometry, 4> measure_sheets(const MillMesh& mesh, int lifter);

/// Angle of each lifter's BF foot at t = 0 (the BF vertex farthest from the
/// axis), degrees in [0, 360):
/// where the virtual sensors of a user mesh (mill.user_stl) start. NaN for a
/// lifter without a lifter{i}_BF group.
std::vector<double> back_face_angles_deg(const MillMesh& mesh);

/// Volume enclosed by the ring between z = 0 and z = L, by the divergence
/// theorem with F = (x, y, 0)/2 over the ring triangles (normals inward; F is
/// tangent to the covers so they contribute nothing). Exact for the mesh.
double ring_enclosed_volume_m3(const dem::TriangleMesh& ring);

/// Internal volume of the lined drum described by spec, from its built mesh.
double internal_volume_m3(const MillGeometrySpec& spec);

} // namespace ms::mill
