#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "analysis/face_geometry.hpp"

using namespace ms::analysis;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180;
}

// Paper §4.2.1 quotes the SetupD100 values; they are printed to 3 decimals.
TEST(FaceGeometry, SetupD100AnglesMatchPaper) {
    const FaceAngles fa = face_angles(LifterGeometry{});
    EXPECT_NEAR(fa.gamma_rad / kDeg, 1.836, 0.002);
    EXPECT_NEAR(fa.epsilon_rad / kDeg, 4.762, 0.005);
    EXPECT_NEAR(fa.beta_rad / kDeg, 5.853, 0.01);
    EXPECT_NEAR(fa.xi_rad / kDeg, 8.927, 0.005);
}

// The printed eqs. 17 and 19 use directions that are not perpendicular to the
// normals of eqs. 16 and 18 (dot product 2 sin cos != 0): reason for the
// corrected frames. Ours are orthonormal and invert exactly.
TEST(FaceGeometry, FramesOrthonormalAndInverse) {
    const double alpha = 30 * kDeg;
    const double th = 37 * kDeg;
    const double printed17_dot16 =
        std::cos(alpha + th) * std::sin(alpha + th) + std::sin(alpha + th) * std::cos(alpha + th);
    const double printed19_dot18 = std::sin(th) * std::cos(th) + std::cos(th) * std::sin(th);
    EXPECT_GT(std::abs(printed17_dot16), 0.1);
    EXPECT_GT(std::abs(printed19_dot18), 0.1);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-500, 500), ang(0, 6.283185307179586);
    for (Face f : kFaces)
        for (int k = 0; k < 200; ++k) {
            const FaceFrame fr = face_frame(f, ang(rng), alpha);
            EXPECT_NEAR(fr.nx * fr.nx + fr.ny * fr.ny, 1, 1e-14);
            EXPECT_NEAR(fr.px * fr.px + fr.py * fr.py, 1, 1e-14);
            EXPECT_NEAR(fr.nx * fr.px + fr.ny * fr.py, 0, 1e-14);
            const double fx = u(rng), fy = u(rng);
            const auto g = to_global(fr, to_local(fr, fx, fy));
            EXPECT_NEAR(g[0], fx, 1e-10);
            EXPECT_NEAR(g[1], fy, 1e-10);
        }
}

// Normals as printed (eqs. 16, 18, 20, 22) are kept exactly.
TEST(FaceGeometry, NormalsAsPrinted) {
    const double a = 30 * kDeg, th = 123 * kDeg, fx = 3, fy = -7;
    EXPECT_NEAR(to_local(face_frame(Face::FF, th, a), fx, fy).normal_n,
                fx * std::sin(a + th) - fy * std::cos(a + th), 1e-12);
    EXPECT_NEAR(to_local(face_frame(Face::AL, th, a), fx, fy).normal_n, fx * std::cos(th) + fy * std::sin(th),
                1e-12);
    EXPECT_NEAR(to_local(face_frame(Face::BF, th, a), fx, fy).normal_n,
                -fx * std::sin(th) + fy * std::cos(th), 1e-12);
    EXPECT_NEAR(to_local(face_frame(Face::TF, th, a), fx, fy).parallel_n,
                fx * std::sin(th) - fy * std::cos(th), 1e-12);
}

// Derivation check: eqs. 27-30 equal -(r x F)_z for the force applied at the
// face centre (radius = the lever arm, angle = the face angle), i.e. the
// paper's resisting-positive torque. Exact identity, so 1e-9 relative.
TEST(FaceGeometry, PaperTorqueIsMinusCrossProductAtFaceCentre) {
    const LifterGeometry g;
    const LeverArms arms = lever_arms(g, LeverArmChoice::Paper);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-500, 500), ang(0, 6.283185307179586);
    for (Face f : kFaces)
        for (int k = 0; k < 100; ++k) {
            const double th = ang(rng), fx = u(rng), fy = u(rng);
            const LocalForce lf = to_local(face_frame(f, th, g.front_face_angle_rad), fx, fy);
            const double r = arms.of(f);
            const double tz = r * std::cos(th) * fy - r * std::sin(th) * fx;
            EXPECT_NEAR(paper_face_torque_nm(f, lf, g.front_face_angle_rad, arms), -tz,
                        1e-9 * (1 + std::abs(tz)));
        }
}

// Sign conventions of the paper: compressive F_N on FF resists (T > 0), on BF aids (eq. 29, T < 0).
TEST(FaceGeometry, SignConventions) {
    const LifterGeometry g;
    const LeverArms arms = lever_arms(g, LeverArmChoice::Paper);
    EXPECT_GT(paper_face_torque_nm(Face::FF, {100, 0}, g.front_face_angle_rad, arms), 0);
    EXPECT_LT(paper_face_torque_nm(Face::BF, {100, 0}, g.front_face_angle_rad, arms), 0);
    // Particles at rest on the FF of a lifter at 0 deg (right side, face looks up): gravity pushes down, into
    // the face.
    const double th_ff = face_angles(g).epsilon_rad;
    EXPECT_GT(to_local(face_frame(Face::FF, th_ff, g.front_face_angle_rad), 0, -10).normal_n, 0);
    // Lever arms: paper FF arm (eq. 27) is shorter than the face-centre distance by about h/2.
    const LeverArms c = lever_arms(g, LeverArmChoice::Centroid);
    EXPECT_NEAR(c.ff_m - arms.ff_m, 0.5 * g.lifter_height_m, 0.005);
    EXPECT_DOUBLE_EQ(c.bf_m, arms.bf_m);
}

// The centroid lever arms and the face-centre angles from the lifter's
// corners, built here by hand and not through eqs. 8-11: in the lifter's
// frame (x radial out along the back face, y tangential towards the front
// face) the back face runs from (D/2, 0) to (D/2 - h, 0), the top face from
// (D/2 - h, 0) to (D/2 - h, w_t) with w_t = w_b - h tan(alpha), the front face
// from (D/2 - h, w_t) to (D/2, w_b). Each face's centre is its midpoint; its
// arm is the distance from the drum axis, its angle atan(y/x). Exact to
// round-off: a 1 % error in any arm is 1e10 times the tolerance.
TEST(FaceGeometry, CentroidArmsAreTheDistancesOfTheFaceMidpoints) {
    const LifterGeometry g;
    const double R = 0.5 * g.diameter_m, h = g.lifter_height_m, wb = g.base_width_m;
    const double wt = wb - h * std::tan(g.front_face_angle_rad);
    struct P {
        double x, y;
    };
    auto mid = [](P a, P b) { return P{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}; };
    const P ff = mid({R - h, wt}, {R, wb}), tf = mid({R - h, 0}, {R - h, wt}), bf = mid({R, 0}, {R - h, 0});
    const LeverArms c = lever_arms(g, LeverArmChoice::Centroid);
    EXPECT_NEAR(c.ff_m, std::hypot(ff.x, ff.y), 1e-12);
    EXPECT_NEAR(c.tf_m, std::hypot(tf.x, tf.y), 1e-12);
    EXPECT_NEAR(c.bf_m, std::hypot(bf.x, bf.y), 1e-12);
    EXPECT_NEAR(c.al_m, R, 1e-12);
    const FaceAngles fa = face_angles(g);
    EXPECT_NEAR(fa.epsilon_rad, std::atan2(ff.y, ff.x), 1e-12); // eq. 9
    EXPECT_NEAR(fa.gamma_rad, std::atan2(tf.y, tf.x), 1e-12);   // eq. 8
    // the SetupD100 numbers, for the record: 0.457076, 0.438725, 0.4555 m
    EXPECT_NEAR(c.ff_m, 0.4570761, 1e-7);
    EXPECT_NEAR(c.tf_m, 0.4387252, 1e-7);
}

// The face models: the paper's faces as models give eqs. 16-23's frames and
// eqs. 27-30's torques (the same identities, so 1e-12), and a model's torque
// from its local components is the one from the global force, -(c x F)_z at
// the model's centre, whatever its normal (a tilted mesh normal included).
TEST(FaceGeometry, PaperFaceModelsAreEqs16To30AndModelTorqueIsMinusCrossProduct) {
    const LifterGeometry g;
    const double alpha = g.front_face_angle_rad;
    const FaceAngles fa = face_angles(g);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-500, 500), ang(0, 6.283185307179586), tilt(-0.2, 0.2);
    for (LeverArmChoice choice : {LeverArmChoice::Paper, LeverArmChoice::Centroid}) {
        const LeverArms arms = lever_arms(g, choice);
        for (Face f : kFaces) {
            const FaceModel m = paper_face_model(f, fa, alpha, arms);
            for (int k = 0; k < 100; ++k) {
                const double th_bf = ang(rng), fx = u(rng), fy = u(rng);
                const FaceFrame a = face_frame(f, th_bf + fa.offset_rad(f), alpha), b = model_frame(m, th_bf);
                EXPECT_NEAR(a.nx, b.nx, 1e-12);
                EXPECT_NEAR(a.ny, b.ny, 1e-12);
                EXPECT_NEAR(a.px, b.px, 1e-12);
                EXPECT_NEAR(a.py, b.py, 1e-12);
                const LocalForce lf = to_local(a, fx, fy);
                const double paper = paper_face_torque_nm(f, lf, alpha, arms);
                EXPECT_NEAR(model_torque_nm(m, lf), paper, 1e-12 * (1 + std::abs(paper)));
                EXPECT_NEAR(model_torque_nm(m, th_bf, fx, fy), paper, 1e-12 * (1 + std::abs(paper)));
            }
        }
    }
    for (int k = 0; k < 200; ++k) {
        const FaceModel m{tilt(rng), ang(rng), 0.3 + 0.1 * tilt(rng)};
        const double th_bf = ang(rng), fx = u(rng), fy = u(rng);
        const double th = th_bf + m.centre_offset_rad;
        const double tz = m.lever_arm_m * (std::cos(th) * fy - std::sin(th) * fx);
        const LocalForce lf = to_local(model_frame(m, th_bf), fx, fy);
        EXPECT_NEAR(model_torque_nm(m, lf), -tz, 1e-12 * (1 + std::abs(tz)));
        EXPECT_NEAR(model_torque_nm(m, th_bf, fx, fy), -tz, 1e-12 * (1 + std::abs(tz)));
    }
}
