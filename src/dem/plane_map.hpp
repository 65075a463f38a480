#pragma once
// A plane wall's output triangulation (the covers' discs): the engine
// contacts a plane exactly, without triangles, but a user wants to see where
// on the cover the charge presses. PlaneMap finds the triangle of the map
// under a contact point in O(1), so that the per-triangle force sums of a
// plane cost one look-up per plane contact (docs/walls.md, "Force maps of
// plane walls").
#include <cstdint>
#include <vector>

#include "common/vec3.hpp"
#include "dem/walls.hpp"

namespace ms::dem {

class PlaneMap {
  public:
    /// map: triangles lying in the plane (body frame; a triangle's distance to
    /// it must be below 1e-9 of the map's size). Throws an Error naming `what`
    /// otherwise.
    void build(const TriangleMesh& map, const Plane& plane, const char* what);
    bool empty() const { return cell_start_.empty(); }
    /// The lowest-index triangle whose closed area holds the projection of p
    /// (body frame) on the plane, or -1 when none does (p beyond the map).
    std::int64_t locate(const Vec3& p) const;

  private:
    struct Tri2 {
        double ax, ay, e1x, e1y, e2x, e2y, inv_det; // a, b - a, c - a in plane coordinates
    };
    Vec3 origin_{}, u_{}, v_{};
    double lo_u_ = 0, lo_v_ = 0, inv_cell_ = 1, tol_ = 0;
    int nu_ = 0, nv_ = 0;
    std::vector<Tri2> tris_;
    std::vector<std::uint32_t> cell_start_, cell_tris_; // CSR over cells, triangle ids ascending
};

} // namespace ms::dem
