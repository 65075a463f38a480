#include "dem/plane_map.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::dem {

void PlaneMap::build(const TriangleMesh& map, const Plane& plane, const char* what) {
    *this = PlaneMap{};
    if (map.triangles.empty()) return;
    const Vec3 n = normalized(plane.normal);
    // any unit u normal to n, and v = n x u
    const Vec3 seed = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    u_ = normalized(cross(n, seed));
    v_ = cross(n, u_);
    origin_ = plane.point;
    double lo_u = 1e300, hi_u = -1e300, lo_v = 1e300, hi_v = -1e300, off = 0, edge = 0;
    for (const Vec3& x : map.vertices) {
        const double pu = dot(x - origin_, u_), pv = dot(x - origin_, v_);
        lo_u = std::min(lo_u, pu), hi_u = std::max(hi_u, pu);
        lo_v = std::min(lo_v, pv), hi_v = std::max(hi_v, pv);
        off = std::max(off, std::abs(dot(x - origin_, n)));
    }
    const double size = std::max(hi_u - lo_u, hi_v - lo_v);
    if (!(size > 0) || off > 1e-9 * size)
        throw Error(fmt::format("{}: the force map does not lie in its plane ({:.3g} m off it)", what, off));
    tol_ = 1e-12;
    for (const auto& t : map.triangles) {
        const Vec3 &a = map.vertices[t[0]], &b = map.vertices[t[1]], &c = map.vertices[t[2]];
        const Tri2 q{dot(a - origin_, u_),
                     dot(a - origin_, v_),
                     dot(b - a, u_),
                     dot(b - a, v_),
                     dot(c - a, u_),
                     dot(c - a, v_),
                     0};
        const double det = q.e1x * q.e2y - q.e1y * q.e2x;
        if (!(std::abs(det) > 0))
            throw Error(fmt::format("{}: the force map has a degenerate triangle", what));
        Tri2 s = q;
        s.inv_det = 1.0 / det;
        tris_.push_back(s);
        edge += std::sqrt(norm2(b - a)) + std::sqrt(norm2(c - b)) + std::sqrt(norm2(a - c));
    }
    // cells of about one mean edge: a handful of triangles each
    const double cell = std::max(edge / (3.0 * static_cast<double>(tris_.size())), size / 4096);
    inv_cell_ = 1.0 / cell;
    lo_u_ = lo_u, lo_v_ = lo_v;
    nu_ = static_cast<int>((hi_u - lo_u) * inv_cell_) + 1;
    nv_ = static_cast<int>((hi_v - lo_v) * inv_cell_) + 1;
    const auto cell_of = [&](double pu, double pv, int& i, int& j) {
        i = std::clamp(static_cast<int>((pu - lo_u_) * inv_cell_), 0, nu_ - 1);
        j = std::clamp(static_cast<int>((pv - lo_v_) * inv_cell_), 0, nv_ - 1);
    };
    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nu_) *
                                                  static_cast<std::size_t>(nv_));
    const double pad = 1e-9 * size; // a point on a shared edge finds both triangles
    for (std::size_t t = 0; t < tris_.size(); ++t) {
        const Tri2& q = tris_[t];
        const double xs[3] = {q.ax, q.ax + q.e1x, q.ax + q.e2x}, ys[3] = {q.ay, q.ay + q.e1y, q.ay + q.e2y};
        int i0, j0, i1, j1;
        cell_of(*std::min_element(xs, xs + 3) - pad, *std::min_element(ys, ys + 3) - pad, i0, j0);
        cell_of(*std::max_element(xs, xs + 3) + pad, *std::max_element(ys, ys + 3) + pad, i1, j1);
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i)
                cells[static_cast<std::size_t>(j) * static_cast<std::size_t>(nu_) +
                      static_cast<std::size_t>(i)]
                    .push_back(static_cast<std::uint32_t>(t));
    }
    cell_start_.assign(cells.size() + 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c)
        cell_start_[c + 1] = cell_start_[c] + static_cast<std::uint32_t>(cells[c].size());
    for (const auto& c : cells)
        cell_tris_.insert(cell_tris_.end(), c.begin(), c.end());
}

std::int64_t PlaneMap::locate(const Vec3& p) const {
    if (cell_start_.empty()) return -1;
    const double pu = dot(p - origin_, u_), pv = dot(p - origin_, v_);
    const double fi = (pu - lo_u_) * inv_cell_, fj = (pv - lo_v_) * inv_cell_;
    if (!(fi >= 0 && fj >= 0 && fi < nu_ && fj < nv_)) return -1;
    const std::size_t c =
        static_cast<std::size_t>(fj) * static_cast<std::size_t>(nu_) + static_cast<std::size_t>(fi);
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const Tri2& q = tris_[cell_tris_[k]];
        // barycentric coordinates (b, c) of p in the triangle
        const double dx = pu - q.ax, dy = pv - q.ay;
        const double sb = (dx * q.e2y - dy * q.e2x) * q.inv_det, sc = (q.e1x * dy - q.e1y * dx) * q.inv_det;
        if (sb >= -tol_ && sc >= -tol_ && sb + sc <= 1 + tol_) return cell_tris_[k];
    }
    return -1;
}

} // namespace ms::dem
