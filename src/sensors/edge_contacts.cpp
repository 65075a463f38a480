#include "sensors/edge_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "common/error.hpp"
#include "dem/triangle_contact.hpp"

namespace ms::sensors {
namespace {

using Key = std::tuple<long long, long long, long long>;
Key key_of(const Vec3& p) { // positions to 0.1 um: the profile's shared vertices coincide exactly or nearly
    return {std::llround(p.x * 1e7), std::llround(p.y * 1e7), std::llround(p.z * 1e7)};
}

double segment_distance2(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double t = std::clamp(dot(p - a, ab) / std::max(dot(ab, ab), 1e-300), 0.0, 1.0);
    return norm2(p - (a + ab * t));
}

} // namespace

EdgeContactMeter::EdgeContactMeter(const mill::MillMesh& mesh, std::uint16_t ring_wall)
    : ring_wall_(ring_wall) {
    const dem::TriangleMesh& m = mesh.ring;
    std::map<std::pair<Key, Key>, std::set<dem::GroupId>> edge_groups;
    std::map<Key, std::set<dem::GroupId>> vertex_groups;
    const auto edge_key = [&](std::size_t t, int k) {
        const Key a = key_of(m.vertices[m.triangles[t][static_cast<std::size_t>(k)]]);
        const Key b = key_of(m.vertices[m.triangles[t][static_cast<std::size_t>((k + 1) % 3)]]);
        return a < b ? std::pair{a, b} : std::pair{b, a};
    };
    for (std::size_t t = 0; t < m.n_triangles(); ++t)
        for (int k = 0; k < 3; ++k) {
            edge_groups[edge_key(t, k)].insert(m.triangle_group[t]);
            vertex_groups[key_of(m.vertices[m.triangles[t][static_cast<std::size_t>(k)]])].insert(
                m.triangle_group[t]);
        }
    mask_.assign(m.n_triangles(), 0);
    for (std::size_t t = 0; t < m.n_triangles(); ++t)
        for (int k = 0; k < 3; ++k) {
            if (edge_groups[edge_key(t, k)].size() > 1) mask_[t] |= static_cast<std::uint8_t>(1u << k);
            if (vertex_groups[key_of(m.vertices[m.triangles[t][static_cast<std::size_t>(k)]])].size() > 1)
                mask_[t] |= static_cast<std::uint8_t>(1u << (3 + k));
        }
    std::size_t n_groups = 0;
    for (std::size_t g = 0; g < mesh.group_names.size(); ++g)
        n_groups = std::max(n_groups, mesh.first_group + g + 1);
    face_of_.assign(n_groups, -1);
    for (int i = 0; i < mesh.n_lifters; ++i)
        for (int f = 0; f < mill::kFacesPerLifter; ++f)
            face_of_[mesh.lifter_group(i, static_cast<mill::LifterFace>(f))] = static_cast<std::int8_t>(f);
}

void EdgeContactMeter::sample(const dem::World& w) {
    if (ring_wall_ >= w.walls.size()) return;
    const dem::Wall& ring = w.walls[ring_wall_];
    const dem::TriangleMesh& m = ring.mesh;
    if (m.n_triangles() != mask_.size()) throw Error("edge-contact meter: the ring mesh changed");
    const dem::WallPose pose = ring.pose_at(w.time());
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
        const dem::WallSlot* slots = w.wall_slots(i);
        bool have_body = false;
        Vec3 pb{};
        for (int q = 0; q < dem::kWallSlots; ++q) {
            const dem::WallSlot& s = slots[q];
            if (!s.active || s.is_plane || s.wall != ring_wall_ || s.primitive >= mask_.size()) continue;
            if (s.group >= face_of_.size() || face_of_[s.group] < 0) continue;
            if (!have_body) pb = pose.to_body(w.particles.pos[i]), have_body = true;
            const auto& tri = m.triangles[s.primitive];
            const Vec3 &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &c = m.vertices[tri[2]];
            const dem::ClosestPoint cp = dem::closest_point_on_triangle(pb, a, b, c);
            const std::uint8_t mask = mask_[s.primitive];
            bool shared = false;
            if (cp.feature == dem::Feature::Edge) {
                const Vec3* v[3] = {&a, &b, &c};
                int best = 0;
                double best_d = 1e300;
                for (int k = 0; k < 3; ++k) {
                    const double d = segment_distance2(cp.point, *v[k], *v[(k + 1) % 3]);
                    if (d < best_d) best_d = d, best = k;
                }
                shared = (mask >> best) & 1u;
            } else if (cp.feature == dem::Feature::Vertex) {
                const Vec3* v[3] = {&a, &b, &c};
                int best = 0;
                double best_d = 1e300;
                for (int k = 0; k < 3; ++k) {
                    const double d = norm2(cp.point - *v[k]);
                    if (d < best_d) best_d = d, best = k;
                }
                shared = (mask >> (3 + best)) & 1u;
            }
            const auto f = static_cast<std::size_t>(face_of_[s.group]);
            const double torque = -s.wall_torque.z, force = norm(s.force); // resisting sign, as the analysis
            t_[f] += torque, f_[f] += force;
            if (shared) t_edge_[f] += torque, f_edge_[f] += force;
        }
    }
    samples_ += 1;
}

nlohmann::json EdgeContactMeter::to_json() const {
    nlohmann::json j = nlohmann::json::object();
    const double n = std::max(samples_, 1.0);
    for (int f = 0; f < mill::kFacesPerLifter; ++f) {
        const auto k = static_cast<std::size_t>(f);
        const auto share = [](double part, double all) {
            return all != 0 ? nlohmann::json(part / all) : nlohmann::json();
        };
        j[std::string(mill::face_name(static_cast<mill::LifterFace>(f)))] = {
            {"t_nm", t_[k] / n},
            {"t_edge_nm", t_edge_[k] / n},
            {"edge_torque_share", share(t_edge_[k], t_[k])},
            {"edge_force_share", share(f_edge_[k], f_[k])}};
    }
    j["samples"] = samples_;
    return j;
}

std::vector<double> EdgeContactMeter::state() const {
    std::vector<double> s;
    for (const auto* a : {&t_, &t_edge_, &f_, &f_edge_})
        s.insert(s.end(), a->begin(), a->end());
    s.push_back(samples_);
    return s;
}

void EdgeContactMeter::set_state(const std::vector<double>& s) {
    if (s.size() != 17) throw Error("checkpoint edge-contact sums have the wrong size");
    std::size_t q = 0;
    for (auto* a : {&t_, &t_edge_, &f_, &f_edge_})
        for (double& x : *a)
            x = s[q++];
    samples_ = s[q];
}

} // namespace ms::sensors
