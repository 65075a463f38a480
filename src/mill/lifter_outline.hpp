#pragma once
// One lifter's outline in its own frame, resolved from a LifterProfile (the
// trapezoid or the user's polyline), and the error that names the case key
// of an impossible one. docs/mill-geometry.md, "General liner profiles".
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/file_schema.hpp"
#include "common/vec3.hpp"
#include "mill/mill_spec.hpp"

namespace ms::mill {

/// What is wrong with a liner description: the case key to change and why.
/// row: the index into MillGeometrySpec::lifter_rows, or -1 for [mill.lifter]
/// and for the ring's own keys in [mill] (n_lifters, diameter_m, ...).
struct LinerProblem {
    int row = -1;
    std::string key;
    std::string message;
    /// The case table holding the key: "mill", "mill.lifter" or "mill.lifter_rows[2]".
    std::string table() const;
};

/// An impossible liner; what() is "mill geometry: TABLE.KEY: message".
class LinerError : public Error {
  public:
    explicit LinerError(LinerProblem p);
    const LinerProblem& problem() const { return problem_; }

  private:
    LinerProblem problem_;
};

/// A point in a lifter's frame: n along the radial through its BF foot (the
/// distance from the axis), s perpendicular to it, positive CCW (towards the FF).
struct FramePoint {
    double n = 0, s = 0;
};

/// One lifter from its BF foot over its top to its FF foot, both feet on the
/// liner circle; segment k runs from points[k] to points[k + 1].
struct LifterOutline {
    std::vector<FramePoint> points;
    std::vector<LifterFace> segment_face; // BF first, then TF, then FF
    double foot_angle_rad = 0;            // the FF foot's angle from the BF foot: where the AL starts
    double min_angle_rad = 0;             // the outline's angular extent from the BF foot
    double max_angle_rad = 0;
};

/// The outline of `p` on the liner circle of radius `liner_radius_m`. Throws
/// LinerError (naming `row`'s key) when the lifter cannot be built: a width
/// or height out of range, a polyline that leaves the drum or crosses itself.
LifterOutline lifter_outline(const LifterProfile& p, double liner_radius_m, int row = -1);

/// Whether the closed segments ab and cd (their x and y) share a point.
bool segments_touch(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Rows of lifter profiles around the ring: lifter_rows.size(), or 1 without rows.
int n_profile_rows(const MillGeometrySpec& spec);
/// The profile of lifter i: lifter_rows[i % rows], or `lifter` without rows.
const LifterProfile& row_profile(const MillGeometrySpec& spec, int lifter);

/// Radius of the liner circle (the AL, the plates' surface): D_M/2 - plate thickness.
double liner_radius_m(const MillGeometrySpec& spec);

/// A lifter as the paper's trapezoid describes it, for summaries and the
/// analysis's paper model. A parametric profile gives its own values (the
/// projected base width from the top width when that is the one given); a
/// polyline's are measured from its outline: its largest height, its TF's
/// extent in s, where its last FF segment meets the tangent to the liner at
/// the BF foot, and the leans of its first BF and last FF segments.
struct LifterDimensions {
    double height_m = 0, top_width_m = 0, projected_base_width_m = 0;
    double front_face_angle_deg = 0, back_face_angle_deg = 0;
};
LifterDimensions lifter_dimensions(const LifterProfile& p, double liner_radius_m);

} // namespace ms::mill
