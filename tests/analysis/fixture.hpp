#pragma once
// Synthetic run folders with known answers: each face gets a prescribed
// force profile vs its own angle (raised-cosine bumps), turned into global
// x/y sheet forces with the inverse of the local transform, plus noise.
#include <array>
#include <filesystem>
#include <vector>

#include "analysis/face_geometry.hpp"
#include "analysis/run_input.hpp"

namespace ms::analysis::testing {

/// peak * (1 + cos(pi d / w)) / 2 for |d| < w, d = angle - centre (wrapped); 0 elsewhere.
struct Bump {
    double centre_deg = 0, half_width_deg = 30, peak = 0;
    double at(double angle_rad) const;
    double mean_over_revolution() const; // peak * w / (2 pi), w in radians
};

struct FaceProfiles {
    std::array<Bump, 4> normal, parallel; // indexed by face_index()
};
FaceProfiles default_profiles();

struct FixtureSpec {
    LifterGeometry geometry; // SetupD100 defaults (30 lifters)
    std::vector<double> theta0_deg{90, 210, 330};
    std::vector<int> lifter;                // empty: 0, 1, 2, ...
    double omega_rad_s = 6.283185307179586; // 1 rev/s keeps the files small
    double sample_rate_hz = 1000;
    int revolutions_total = 6; // recorded
    int window_first_rev = 1;  // window = [first, total) revolutions
    double noise_n = 0;        // Gaussian, per global component
    unsigned seed = 7;
    bool tz_exact_at_paper_arms = true; // tz = -(paper torque) of the noisy force
};

/// Builds the RunInput directly (no files) ...
RunInput make_run(const FixtureSpec& spec, const FaceProfiles& prof);
/// ... or writes signals.csv and summary.json into dir.
void write_run(const std::filesystem::path& dir, const FixtureSpec& spec, const FaceProfiles& prof);

/// Eq. 32 in closed form: P = omega * sum_F N_lf * (angular mean of the single-lifter torque).
double analytic_p_forces_w(const FixtureSpec& spec, const FaceProfiles& prof, const LeverArms& arms);

/// A fresh empty folder under the test temp dir.
std::filesystem::path fresh_dir(const std::string& name);

} // namespace ms::analysis::testing
