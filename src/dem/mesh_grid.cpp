#include "dem/mesh_grid.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::dem {

namespace {

// Cap on the number of cells: 4 M cells is 16 MB of CSR offsets. A 1 m drum
// with 15 mm cells needs 67^3 = 0.3 M; beyond the cap the cells grow instead.
constexpr double kMaxCells = 4.0 * 1024 * 1024;

} // namespace

void MeshGrid::build(const TriangleMesh& mesh, double cell) {
    if (!(cell > 0) || !std::isfinite(cell))
        throw Error(fmt::format("mesh grid: cell size must be positive and finite, got {}", cell));
    cell_start_.clear();
    cell_tris_.clear();
    nx_ = ny_ = nz_ = 0;
    const std::size_t n_tri = mesh.n_triangles();
    if (n_tri == 0) return;
    if (n_tri > UINT32_MAX) throw Error("mesh grid: too many triangles");

    Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const auto& tri : mesh.triangles)
        for (std::uint32_t v : tri) {
            const Vec3& x = mesh.vertices[v];
            lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
            hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
        }
    if (!std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z))
        throw Error("mesh grid: the mesh has non-finite vertex coordinates");

    const Vec3 extent = hi - lo;
    auto cells_for = [&](double c) {
        return std::max(1.0, std::ceil(extent.x / c)) * std::max(1.0, std::ceil(extent.y / c)) *
               std::max(1.0, std::ceil(extent.z / c));
    };
    while (cells_for(cell) > kMaxCells)
        cell *= std::cbrt(cells_for(cell) / kMaxCells) * 1.01;

    lo_ = lo;
    hi_ = hi;
    cell_ = cell;
    inv_cell_ = 1.0 / cell;
    nx_ = static_cast<int>(std::max(1.0, std::ceil(extent.x * inv_cell_)));
    ny_ = static_cast<int>(std::max(1.0, std::ceil(extent.y * inv_cell_)));
    nz_ = static_cast<int>(std::max(1.0, std::ceil(extent.z * inv_cell_)));
    const std::size_t n_cells = std::size_t(nx_) * std::size_t(ny_) * std::size_t(nz_);

    // Bin each triangle into the cells its AABB overlaps whose box the
    // triangle's plane crosses (the plane half of the separating-axis test:
    // still conservative, and it keeps large tilted triangles out of most
    // cells of their AABB). The tolerance covers rounding in the test.
    auto for_cells_of = [&](std::size_t t, auto&& fn) {
        const auto& tri = mesh.triangles[t];
        const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
        const Vec3 tlo{std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}), std::min({a.z, b.z, c.z})};
        const Vec3 thi{std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y}), std::max({a.z, b.z, c.z})};
        int i0, i1, j0, j1, k0, k1;
        cell_range(tlo.x, thi.x, 0, i0, i1);
        cell_range(tlo.y, thi.y, 1, j0, j1);
        cell_range(tlo.z, thi.z, 2, k0, k1);
        const Vec3 n = cross(b - a, c - a);
        const double h = 0.5 * cell_;
        const double box_reach = h * (std::abs(n.x) + std::abs(n.y) + std::abs(n.z));
        const double tol = 1e-9 * (box_reach + std::abs(dot(n, a)) + norm(n) * cell_);
        for (int k = k0; k <= k1; ++k)
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i) {
                    const Vec3 centre = lo_ + Vec3{(i + 0.5) * cell_, (j + 0.5) * cell_, (k + 0.5) * cell_};
                    if (std::abs(dot(n, centre - a)) > box_reach + tol) continue;
                    fn(cell_index(i, j, k));
                }
    };

    cell_start_.assign(n_cells + 1, 0);
    for (std::size_t t = 0; t < n_tri; ++t)
        for_cells_of(t, [&](std::size_t c) { ++cell_start_[c + 1]; });
    for (std::size_t c = 0; c < n_cells; ++c)
        cell_start_[c + 1] += cell_start_[c];
    cell_tris_.resize(cell_start_[n_cells]);
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    // Triangles enter each cell in ascending index order, which query relies on.
    for (std::size_t t = 0; t < n_tri; ++t)
        for_cells_of(t, [&](std::size_t c) { cell_tris_[fill[c]++] = static_cast<std::uint32_t>(t); });
}

void MeshGrid::cell_range(double lo, double hi, int axis, int& i0, int& i1) const {
    // The interval [lo, hi] against the box [lo_, hi_] on one axis: empty if
    // they do not meet (or NaN), else the cells, clamped in double before the
    // cast so that far points never overflow an int. Empty means i0 > i1.
    const double box_lo = lo_[axis], box_hi = hi_[axis];
    const int n = axis == 0 ? nx_ : (axis == 1 ? ny_ : nz_);
    if (!(hi >= box_lo) || !(lo <= box_hi)) {
        i0 = 1;
        i1 = 0;
        return;
    }
    const double a = std::floor((lo - box_lo) * inv_cell_);
    const double b = std::floor((hi - box_lo) * inv_cell_);
    i0 = static_cast<int>(std::clamp(a, 0.0, double(n - 1))); // a == n for lo on the upper face
    i1 = static_cast<int>(std::clamp(b, 0.0, double(n - 1)));
}

void MeshGrid::query(const TriangleMesh& /*mesh*/, const Vec3& p, double reach,
                     std::vector<std::uint32_t>& out) const {
    if (cell_start_.empty() || !(reach >= 0)) return;
    int i0, i1, j0, j1, k0, k1;
    cell_range(p.x - reach, p.x + reach, 0, i0, i1);
    if (i0 > i1) return;
    cell_range(p.y - reach, p.y + reach, 1, j0, j1);
    if (j0 > j1) return;
    cell_range(p.z - reach, p.z + reach, 2, k0, k1);
    if (k0 > k1) return;

    const std::size_t first = out.size();
    int n_cells_hit = 0;
    for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                const std::size_t c = cell_index(i, j, k);
                const std::uint32_t b = cell_start_[c], e = cell_start_[c + 1];
                if (b == e) continue;
                out.insert(out.end(), cell_tris_.begin() + b, cell_tris_.begin() + e);
                ++n_cells_hit;
            }
    // One cell's list is already ascending and unique; several need merging.
    if (n_cells_hit > 1) {
        std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
        out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
    }
}

} // namespace ms::dem
