#pragma once
// Lifter faces of a virtual sensor: face-centre angles (paper eqs. 8-15),
// orthonormal local frames (eqs. 16-23, parallels corrected, see
// docs/analysis.md) and the lever-arm torques of eqs. 27-30.
#include <array>
#include <cmath>
#include <string>

#include "common/file_schema.hpp"

namespace ms::analysis {

/// The one face enum (common/file_schema.hpp). The analysis reports the
/// faces in the paper's order, kFaces; its per-face arrays follow it.
using Face = ms::LifterFace;
using ms::face_name;
inline constexpr std::array<Face, 4> kFaces = ms::kPaperFaceOrder;
inline constexpr int face_index(Face f) {
    for (int i = 0; i < 4; ++i)
        if (kFaces[static_cast<std::size_t>(i)] == f) return i;
    return 0;
}

struct LifterGeometry {
    double diameter_m = 0.945;                        // D_M
    int n_lifters = 30;                               // N_lf
    double lifter_height_m = 0.034;                   // h
    double base_width_m = 0.04774;                    // w_b0
    double front_face_angle_rad = 0.5235987755982988; // alpha
};

/// Angles of the face centres relative to the back face (eqs. 8-11), radians.
struct FaceAngles {
    double gamma_rad = 0, epsilon_rad = 0, beta_rad = 0, xi_rad = 0;
    /// theta_face - theta_BF (eqs. 13-15): TF gamma, FF epsilon, AL xi, BF 0.
    double offset_rad(Face f) const;
};
FaceAngles face_angles(const LifterGeometry& g);

/// Which radii multiply the tangential force in eqs. 27-30.
enum class LeverArmChoice {
    Paper,   // as printed: FF 0.25 D (1 + cos beta) - h, AL D/2, BF (D - h)/2, TF D/2 - h
    Centroid // distance from the axis to each face centre used by eqs. 8-9
};
struct LeverArms {
    double ff_m = 0, al_m = 0, bf_m = 0, tf_m = 0;
    double of(Face f) const;
};
LeverArms lever_arms(const LifterGeometry& g, LeverArmChoice choice);

/// Unit vectors (global x, y) of a face's local axes. F_N = F . n is positive
/// when the particles press into the face; F_P = F . p with p chosen so that a
/// positive F_P resists the (counter-clockwise) rotation, which is what makes
/// eqs. 27-30 hold with the paper's signs.
struct FaceFrame {
    double nx = 0, ny = 0, px = 0, py = 0;
};
FaceFrame face_frame(Face f, double theta_face_rad, double alpha_rad);

struct LocalForce {
    double normal_n = 0, parallel_n = 0;
};
inline LocalForce to_local(const FaceFrame& fr, double fx_n, double fy_n) {
    return {fx_n * fr.nx + fy_n * fr.ny, fx_n * fr.px + fy_n * fr.py};
}
/// Inverse of to_local (the frames are orthonormal): F = N n + P p.
inline std::array<double, 2> to_global(const FaceFrame& fr, LocalForce lf) {
    return {lf.normal_n * fr.nx + lf.parallel_n * fr.px, lf.normal_n * fr.ny + lf.parallel_n * fr.py};
}

/// Resisting torque of one face of one lifter (eqs. 27-30), N m; positive
/// when it opposes the counter-clockwise rotation (drive must supply it).
double paper_face_torque_nm(Face f, LocalForce lf, double alpha_rad, const LeverArms& arms);

/// A face as the methodology sees it, in the lifter's own frame: where its
/// centre is (angle from the back face, distance from the axis) and which
/// way its compressive normal points (angle from the back face). The frame
/// is (n, p) with p = n turned by -90 deg, which is the paper's p for every
/// face; the torque is that of the whole force acting at the centre,
/// T = -(c x F)_z = -r (F_N sin(phi_n - theta_c) - F_P cos(phi_n - theta_c)),
/// which for the paper's faces is eqs. 27-30 (docs/analysis.md, "Face models").
struct FaceModel {
    double centre_offset_rad = 0; // theta_c - theta_BF
    double normal_offset_rad = 0; // phi_n - theta_BF
    double lever_arm_m = 0;       // |c|
};

/// The paper's model of face f: centres at eqs. 8-11's angles, eqs. 16-23's
/// normals, the given arms.
FaceModel paper_face_model(Face f, const FaceAngles& fa, double alpha_rad, const LeverArms& arms);

/// The frame of a face model when the back face is at theta_bf.
inline FaceFrame model_frame(const FaceModel& m, double theta_bf_rad) {
    const double phi = theta_bf_rad + m.normal_offset_rad;
    const double c = std::cos(phi), s = std::sin(phi);
    return {c, s, s, -c};
}

/// T = -(c x F)_z of the face's force at its model centre, from its local components.
inline double model_torque_nm(const FaceModel& m, LocalForce lf) {
    const double d = m.normal_offset_rad - m.centre_offset_rad;
    return -m.lever_arm_m * (lf.normal_n * std::sin(d) - lf.parallel_n * std::cos(d));
}

/// The same from the global force when the back face is at theta_bf.
inline double model_torque_nm(const FaceModel& m, double theta_bf_rad, double fx_n, double fy_n) {
    const double th = theta_bf_rad + m.centre_offset_rad;
    return m.lever_arm_m * (fx_n * std::sin(th) - fy_n * std::cos(th));
}

} // namespace ms::analysis
