#pragma once
// Uniform grid over a mesh's triangles in the body frame, built once: a
// turning mesh is queried by taking the particle into the body frame.
#include <cstdint>
#include <vector>

#include "common/vec3.hpp"
#include "dem/walls.hpp"

namespace ms::dem {

class MeshGrid {
  public:
    /// cell: edge length of the cubic cells (the engine passes about 2 * (r_max + skin)).
    void build(const TriangleMesh& mesh, double cell);
    /// Append to out the indices of triangles whose distance to p may be <= reach
    /// (every triangle within reach is listed; duplicates are removed; ascending order).
    void query(const TriangleMesh& mesh, const Vec3& p, double reach, std::vector<std::uint32_t>& out) const;
    bool empty() const { return cell_start_.empty(); }

  private:
    Vec3 lo_{};
    double cell_ = 1, inv_cell_ = 1;
    int nx_ = 0, ny_ = 0, nz_ = 0;
    std::vector<std::uint32_t> cell_start_; // CSR over cells
    std::vector<std::uint32_t> cell_tris_;
};

} // namespace ms::dem
