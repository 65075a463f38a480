#pragma once
// Uniform grid over a mesh's triangles in the body frame, built once: a
// turning mesh is queried by taking the particle into the body frame.
#include <cstddef>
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
    /// Points beyond the mesh's bounding box by more than reach get nothing.
    /// Allocates nothing when out has the capacity.
    void query(const TriangleMesh& mesh, const Vec3& p, double reach, std::vector<std::uint32_t>& out) const;
    bool empty() const { return cell_start_.empty(); }
    /// Actual cell edge (larger than requested when the cell cap applies).
    double cell_size() const { return cell_; }
    std::size_t n_cells() const { return std::size_t(nx_) * std::size_t(ny_) * std::size_t(nz_); }
    /// Triangle references stored (memory is 4 bytes each plus 4 per cell).
    std::size_t n_entries() const { return cell_tris_.size(); }

  private:
    void cell_range(double lo, double hi, int axis, int& i0, int& i1) const;
    std::size_t cell_index(int i, int j, int k) const {
        return (std::size_t(k) * std::size_t(ny_) + std::size_t(j)) * std::size_t(nx_) + std::size_t(i);
    }

    Vec3 lo_{}, hi_{}; // mesh bounding box
    double cell_ = 1, inv_cell_ = 1;
    int nx_ = 0, ny_ = 0, nz_ = 0;
    std::vector<std::uint32_t> cell_start_; // CSR over cells
    std::vector<std::uint32_t> cell_tris_;
};

} // namespace ms::dem
