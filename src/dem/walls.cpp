#include "dem/walls.hpp"

namespace ms::dem {

double Kinematics::omega_at(double t) const {
    if (t <= ramp_start_s) return 0;
    if (ramp_end_s <= ramp_start_s || t >= ramp_end_s) return omega_rad_s;
    return omega_rad_s * (t - ramp_start_s) / (ramp_end_s - ramp_start_s);
}

double Kinematics::angle_at(double t) const {
    if (t <= ramp_start_s) return 0;
    if (ramp_end_s <= ramp_start_s) return omega_rad_s * (t - ramp_start_s);
    const double tr = ramp_end_s - ramp_start_s;
    if (t < ramp_end_s) {
        const double s = t - ramp_start_s;
        return 0.5 * omega_rad_s * s * s / tr;
    }
    return 0.5 * omega_rad_s * tr + omega_rad_s * (t - ramp_end_s);
}

WallPose Wall::pose_at(double t) const {
    WallPose p;
    p.axis_point = kinematics.axis_point;
    p.axis_dir = normalized(kinematics.axis_dir);
    p.set(kinematics.angle_at(t));
    p.omega = kinematics.omega_at(t);
    return p;
}

void TriangleMesh::add_triangle(const Vec3& a, const Vec3& b, const Vec3& c, GroupId g) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    vertices.push_back(a);
    vertices.push_back(b);
    vertices.push_back(c);
    triangles.push_back({base, base + 1, base + 2});
    triangle_group.push_back(g);
}

void TriangleMesh::append(const TriangleMesh& o) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    vertices.insert(vertices.end(), o.vertices.begin(), o.vertices.end());
    for (std::size_t k = 0; k < o.triangles.size(); ++k) {
        const auto& t = o.triangles[k];
        triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
        triangle_group.push_back(o.triangle_group[k]);
    }
}

namespace {
double triangle_area(const TriangleMesh& m, std::size_t t) {
    const auto& tri = m.triangles[t];
    const Vec3 a = m.vertices[tri[0]], b = m.vertices[tri[1]], c = m.vertices[tri[2]];
    return 0.5 * norm(cross(b - a, c - a));
}
} // namespace

std::vector<double> Wall::output_triangle_areas() const {
    std::vector<double> a;
    a.reserve(output_triangles());
    for (std::size_t t = 0; t < mesh.n_triangles(); ++t)
        a.push_back(triangle_area(mesh, t));
    for (std::size_t t = 0; t < plane_map.n_triangles(); ++t)
        a.push_back(triangle_area(plane_map, t));
    return a;
}

std::vector<GroupId> Wall::output_triangle_groups() const {
    std::vector<GroupId> g(mesh.triangle_group.begin(), mesh.triangle_group.end());
    g.insert(g.end(), plane_map.n_triangles(), planes.empty() ? GroupId{0} : planes[0].group);
    return g;
}

} // namespace ms::dem
