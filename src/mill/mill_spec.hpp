#pragma once
// What defines a mill and its operating condition. Defaults are SetupD100
// (paper §2-3; lifter dimensions derived in docs/mill-geometry.md).
#include <array>
#include <string>
#include <vector>

namespace ms::mill {

/// One lifter, in its own frame (docs/mill-geometry.md, "General liner
/// profiles"): either the trapezoid given by its height, one of its widths and
/// its two face angles, or the user's polyline. Heights are measured from the
/// liner (the plate's surface), along the radial through the BF foot.
struct LifterProfile {
    double height_m = 0.034;            // h
    double base_width_m = 0.04774;      // w_b0, projected base width (no ring curvature); 0: top_width_m
    double top_width_m = 0;             // w_top, the alternative to base_width_m; 0: from base_width_m
    double front_face_angle_deg = 30.0; // alpha, the FF's lean from the BF foot's radial
    double back_face_angle_deg = 0.0;   // the BF's lean back (away from the FF); 0: radial
    // (height, offset) points from the BF foot [0, 0] over the top to the FF foot; empty: the trapezoid
    // above, else the fields above are unused
    std::vector<std::array<double, 2>> profile_polyline_m;
    int profile_bf_segments = 1; // the polyline's first segments form the BF,
    int profile_ff_segments = 1; // its last ones the FF, those between the TF
};

struct MillGeometrySpec {
    double diameter_m = 0.945; // D_M, inside diameter of the shell; the liner is at D_M/2 - plate_thickness_m
    double length_m = 0.060;   // L, inner length between covers
    int n_lifters = 30;        // N_lf, rows of lifters
    LifterProfile lifter;
    std::vector<LifterProfile> lifter_rows; // non-empty: lifter i is lifter_rows[i % size] (high-low liners)
    double plate_thickness_m = 0;           // liner plate between the lifters, on the shell
    int liner_segments = 8; // facets per liner span between lifters (0: automatic, <= 1.5 deg)
    double first_lifter_back_face_deg = 90.0; // angle of lifter 0's BF foot at t = 0
    std::vector<std::string> user_stl;        // optional user geometry, one STL per group (group = file stem)
    // true: an axial slice of length length_m repeated along the axis (no
    // covers; dem/periodic.hpp), standing for the middle of a long mill
    bool periodic = false;
};

/// One component of a charge ([[operating.charge]]): particles of one
/// material, by size classes (diameters_m with mass_fractions or
/// number_fractions) or by a size distribution (sizes_m with cumulative
/// passing_fractions), and the component's share of the load. Empty vectors
/// and zero shares are "not given"; fractions are kept as the case gives
/// them and normalised where they are used (docs/charge.md).
struct ChargeComponentSpec {
    std::string material;
    std::vector<double> diameters_m;
    std::vector<double> mass_fractions;
    std::vector<double> number_fractions;
    std::vector<double> sizes_m;           // increasing
    std::vector<double> passing_fractions; // cumulative mass passing each size, 0 first, 1 last
    double volume_fraction_of_mill = 0;    // bulk volume / mill internal volume; 0: not given
    double mass_fraction = 0;              // share of the total load mass; 0: not given
    double density_kg_m3 = 0;              // of the material (filled in by the case parser)
};

struct OperatingSpec {
    double speed_frac = 0.75; // fraction of critical speed (eq. 1)
    double fill_frac = 0.30;  // J_c, fraction of the internal volume
    // Table 1 load mass (kg) vs fill; the ball count follows it
    std::vector<double> table_fill{0.25, 0.275, 0.30, 0.325, 0.35, 0.375, 0.40, 0.425, 0.45};
    std::vector<double> table_mass_kg{46.25, 50.87, 55.49, 60.12, 64.74, 69.37, 73.99, 78.61, 83.24};
    // The drum the table's masses were measured in (SetupD100's 945 x 60 mm):
    // another shell diameter or length scales them by D^2 L, so that a fill
    // level stays a fraction of the drum's volume; the lifters do not (a
    // liner compare keeps its charge).
    double table_diameter_m = 0.945;
    double table_length_m = 0.060;
    double ball_diameter_m = 0.011;
    double ball_density_kg_m3 = 7850;      // gives the issue's ~8,450-15,200 balls for Table 1
    double mass_scale = 1.0;               // reduced cases: fraction of the Table 1 mass to load
    bool allow_fill_extrapolation = false; // fill outside the table: extrapolate linearly instead of an error
    bool allow_supercritical = false;      // speed_frac > 1: run it (a warning) instead of an error
    // A polydisperse charge replaces the ball size and Table 1 above: empty
    // for SetupD100. The total load is fill_frac of the internal volume as a
    // bulk of this porosity, or charge_mass_kg when that is > 0.
    std::vector<ChargeComponentSpec> charge;
    double bulk_porosity = 0.4;
    double charge_mass_kg = 0;
};

struct SensorSpec {
    std::vector<double> theta0_deg{90, 210, 330}; // back-face angles of the recorded lifters at t = 0
    bool all_lifters = false;
    double sample_rate_hz = 2000;
};

struct ScheduleSpec {
    double settle_s = 0.5;     // settling under gravity before the drive starts
    double ramp_s = 0.5;       // linear ramp to full speed
    double steady_start_s = 0; // 0: detect; else start of the analysis window (time after ramp end)
    int revolutions = 5;       // whole revolutions in the analysis window (window_rel_stderr = 0)
    // > 0: the window grows revolution by revolution until the batch-means
    // standard errors of P_DEM,Ring and P_DEM,Mill are at most this fraction
    // of their means, within [min_revolutions, max_revolutions]
    double window_rel_stderr = 0;
    int min_revolutions = 6;
    int max_revolutions = 20;
    int seed = 12345; // filling RNG
};

/// Energy wear coefficients of the liner (sensors/wear_meter.hpp): wear
/// volume per joule of contact work; 0 = not given (the run then reports the
/// work and its intensity, without volumes and depths).
struct WearSpec {
    double shear_coefficient_m3_per_j = 0;  // Archard: k / H, per joule of friction work
    double impact_coefficient_m3_per_j = 0; // per joule of impact (normal) work
};

/// Critical speed, eq. 1: N_c = 42.3 / sqrt(D_M) rpm, in rad/s.
/// The mill part of a case ([mill], [operating], [sensors], [schedule]).
struct MillCaseSpec {
    MillGeometrySpec geometry;
    OperatingSpec operating;
    SensorSpec sensors;
    ScheduleSpec schedule;
    WearSpec wear;
    std::string ball_material = "steel";
    std::string ring_material = "technyl";
    std::string cover_material = "acrylic";
};

double critical_speed_rad_s(double diameter_m);

} // namespace ms::mill
