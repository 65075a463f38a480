#pragma once
// The kinds of wall a particle can touch, behind one small interface: each
// kind turns (a wall, its pose, a sphere) into WallContacts in the wall's body
// frame. The particle pass (world_forces.cpp) asks every kind of every wall in
// turn and resolves what they return; a new kind is one struct here and one
// call there (docs/ARCHITECTURE.md, "Adding a wall kind").
#include <cstdint>

#include "dem/triangle_contact.hpp"
#include "dem/walls.hpp"

namespace ms::dem {

/// One contact of a sphere with a wall, in the wall's body frame.
struct LocalContact {
    WallContact c;
    bool plane;
};

/// A plane of a wall in the world frame at this step: a cheap test that
/// rejects spheres clear of it without taking them into the body frame.
struct PlaneInWorld {
    Vec3 point, normal;
};

/// The body-frame position of a sphere, computed at most once per wall and
/// only when a kind needs it.
struct BodyPoint {
    const WallPose& pose;
    const Vec3& x;
    bool have = false;
    Vec3 pb{};
    const Vec3& get() {
        if (!have) {
            pb = pose.to_body(x);
            have = true;
        }
        return pb;
    }
};

/// Infinite planes. A sphere whose world-frame distance exceeds its radius by
/// more than kPlaneGuard_m is clear of the plane whatever the rounding of
/// the frame change (1e-9 m against rounding of 1e-15 m at 1 m from the
/// axis); the others get the exact body-frame distance, so a contact's
/// numbers are those of the body frame to the last bit.
struct PlaneWallKind {
    static constexpr double kPlaneGuard_m = 1e-9;
    static int contacts(const Wall& wall, const PlaneInWorld* world, BodyPoint& body, const Vec3& x, double r,
                        LocalContact* out, int cap) {
        int n = 0;
        for (std::size_t pl = 0; pl < wall.planes.size() && n < cap; ++pl) {
            if (dot(x - world[pl].point, world[pl].normal) >= r + kPlaneGuard_m) continue;
            const Plane& P = wall.planes[pl];
            const Vec3& pb = body.get();
            const double dist = dot(pb - P.point, P.normal);
            if (dist >= r) continue;
            out[n++] = {WallContact{pb - P.normal * dist, P.normal, r - dist, static_cast<std::uint32_t>(pl),
                                    P.group, Feature::Face},
                        true};
        }
        return n;
    }
};

/// Triangle meshes: the candidate triangles of the sphere (found at the last
/// list rebuild) through sphere_mesh_contacts, which merges the duplicate
/// contacts of one smooth surface (docs/walls.md).
struct MeshWallKind {
    static int contacts(const Wall& wall, const std::uint32_t* tri, int ntri, BodyPoint& body, double r,
                        WallContact* scratch, LocalContact* out, int cap) {
        if (ntri == 0 || cap <= 0) return 0;
        const int nmc = sphere_mesh_contacts(wall.mesh, tri, ntri, body.get(), r, scratch, cap);
        for (int q = 0; q < nmc; ++q)
            out[q] = {scratch[q], false};
        return nmc;
    }
};

} // namespace ms::dem
