#include "analysis/face_geometry.hpp"

#include <cmath>

#include "common/error.hpp"
#include "common/vec3.hpp"

namespace ms::analysis {

double FaceAngles::offset_rad(Face f) const {
    switch (f) {
    case Face::FF:
        return epsilon_rad;
    case Face::AL:
        return xi_rad;
    case Face::BF:
        return 0.0;
    case Face::TF:
        return gamma_rad;
    }
    return 0.0;
}

FaceAngles face_angles(const LifterGeometry& g) {
    const double d = g.diameter_m, h = g.lifter_height_m, wb = g.base_width_m, a = g.front_face_angle_rad;
    if (!(d > 0) || !(h > 0) || !(wb > 0) || g.n_lifters < 1 || !(2 * h < d))
        throw Error(fmt::format("lifter geometry is not usable: D = {} m, h = {} m, w_b0 = {} m, N_lf = {}",
                                d, h, wb, g.n_lifters));
    if (wb - h * std::tan(a) <= 0)
        throw Error(fmt::format("lifter geometry: top face width w_b0 - h tan(alpha) = {} m is not positive",
                                wb - h * std::tan(a)));
    FaceAngles fa;
    fa.gamma_rad = std::atan((wb - h * std::tan(a)) / (d - 2 * h));   // eq. 8
    fa.epsilon_rad = std::atan((2 * wb - h * std::tan(a)) / (d - h)); // eq. 9
    fa.beta_rad = 2 * (fa.epsilon_rad - fa.gamma_rad);                // eq. 10
    fa.xi_rad = kPi / g.n_lifters + fa.beta_rad / 2;                  // eq. 11
    return fa;
}

double LeverArms::of(Face f) const {
    switch (f) {
    case Face::FF:
        return ff_m;
    case Face::AL:
        return al_m;
    case Face::BF:
        return bf_m;
    case Face::TF:
        return tf_m;
    }
    return 0.0;
}

LeverArms lever_arms(const LifterGeometry& g, LeverArmChoice choice) {
    const FaceAngles fa = face_angles(g);
    const double d = g.diameter_m, h = g.lifter_height_m;
    LeverArms arms;
    if (choice == LeverArmChoice::Paper) {
        arms.ff_m = 0.25 * d * (1 + std::cos(fa.beta_rad)) - h; // eq. 27
        arms.al_m = 0.5 * d;                                    // eq. 28
        arms.bf_m = 0.5 * (d - h);                              // eq. 29
        arms.tf_m = 0.5 * d - h;                                // eq. 30
    } else {
        // Eqs. 8-9 place the FF centre at radial distance (D-h)/2 and the TF
        // centre at D/2-h along the back-face direction, offset tangentially
        // by tan(epsilon) resp. tan(gamma) times that: the distance is the
        // hypotenuse.
        arms.ff_m = 0.5 * (d - h) / std::cos(fa.epsilon_rad);
        arms.al_m = 0.5 * d;
        arms.bf_m = 0.5 * (d - h);
        arms.tf_m = (0.5 * d - h) / std::cos(fa.gamma_rad);
    }
    return arms;
}

FaceFrame face_frame(Face f, double th, double alpha) {
    // e_r = (cos th, sin th) outward, e_t = (-sin th, cos th) in the rotation direction.
    switch (f) {
    case Face::FF: {
        // Compressive normal sin(a) e_r - cos(a) e_t (eq. 16); parallel
        // -(cos(a) e_r + sin(a) e_t), i.e. along the face towards the top.
        const double s = std::sin(alpha + th), c = std::cos(alpha + th);
        return {s, -c, -c, -s};
    }
    case Face::AL:
    case Face::TF: {
        // Normal e_r (eqs. 18, 22); parallel -e_t (eq. 23, eq. 19 corrected).
        const double s = std::sin(th), c = std::cos(th);
        return {c, s, s, -c};
    }
    case Face::BF: {
        // Normal +e_t: the particles push the trailing face forwards (eq. 20); parallel e_r (eq. 21).
        const double s = std::sin(th), c = std::cos(th);
        return {-s, c, c, s};
    }
    }
    return {};
}

double paper_face_torque_nm(Face f, LocalForce lf, double alpha, const LeverArms& arms) {
    switch (f) {
    case Face::FF:
        return (lf.normal_n * std::cos(alpha) + lf.parallel_n * std::sin(alpha)) * arms.ff_m; // eq. 27
    case Face::AL:
        return lf.parallel_n * arms.al_m; // eq. 28
    case Face::BF:
        return -lf.normal_n * arms.bf_m; // eq. 29
    case Face::TF:
        return lf.parallel_n * arms.tf_m; // eq. 30
    }
    return 0.0;
}

FaceModel paper_face_model(Face f, const FaceAngles& fa, double alpha, const LeverArms& arms) {
    const double off = fa.offset_rad(f);
    switch (f) {
    case Face::FF:
        return {off, off + alpha - 0.5 * kPi, arms.ff_m}; // eq. 16: sin(a + th) e_x - cos(a + th) e_y
    case Face::BF:
        return {0.0, 0.5 * kPi, arms.bf_m}; // eq. 20: e_t
    case Face::TF:
        return {off, off, arms.tf_m}; // eq. 22: e_r
    case Face::AL:
        return {off, off, arms.al_m}; // eq. 18: e_r
    }
    return {};
}

} // namespace ms::analysis
