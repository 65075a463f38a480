#pragma once
// Which of a particle's wall slots continues each of its contacts with one
// wall this step, so that tangential springs and rolling torques carry over.
#include <cstdint>

#include "dem/world.hpp"

namespace ms::dem {

/// What identifies a wall contact from one step to the next.
struct SlotKey {
    std::uint32_t primitive; // triangle or plane index within the wall
    bool plane;
    Vec3 normal; // contact normal in the wall's body frame
};

/// Slots for a wall's n current contacts, in two passes: every contact whose
/// primitive still has its slot keeps it; then each of the others takes, in
/// order, the closest normal (within 30 degrees) among the wall's slots left
/// (a sphere rolling across the facets of a triangulated cylinder keeps its
/// spring); then a free slot, -1 when none is left. (In one greedy pass a
/// contact that had moved to a new facet could take the slot of a contact
/// that had stayed on its own, which then lost its history.)
/// mask: slots holding last step's contacts; touched: slots taken this step
/// already (by the particle's earlier walls). out[k] for contact k.
inline void match_wall_slots(const WallSlot* slots, unsigned mask, unsigned touched, std::uint16_t wall,
                             const SlotKey* keys, int n, int* out) {
    unsigned taken = touched;
    // pass 1: the same primitive
    for (int k = 0; k < n; ++k) {
        out[k] = -1;
        for (unsigned m = mask & ~taken; m; m &= m - 1) {
            const int q = __builtin_ctz(m);
            const WallSlot& s = slots[q];
            if (s.wall == wall && s.is_plane == keys[k].plane && s.primitive == keys[k].primitive) {
                out[k] = q;
                taken |= 1u << q;
                break;
            }
        }
    }
    // pass 2: the closest normal on the same wall, else a free slot
    unsigned used_free = 0;
    for (int k = 0; k < n; ++k) {
        if (out[k] >= 0) continue;
        int best = -1;
        double best_dot = 0.866; // 30 degrees
        for (unsigned m = mask & ~taken; m; m &= m - 1) {
            const int q = __builtin_ctz(m);
            const WallSlot& s = slots[q];
            if (s.wall != wall || s.is_plane != keys[k].plane) continue;
            const double d = dot(s.normal_body, keys[k].normal);
            if (d > best_dot) {
                best_dot = d;
                best = q;
            }
        }
        if (best < 0) {
            const unsigned free = ~(mask | used_free) & ((1u << kWallSlots) - 1);
            if (free) best = __builtin_ctz(free), used_free |= 1u << best;
        } else {
            taken |= 1u << best;
        }
        out[k] = best;
    }
}

} // namespace ms::dem
