// Which wall slot continues which contact (src/dem/wall_slot_match.hpp).
#include <cmath>

#include <gtest/gtest.h>

#include "dem/wall_slot_match.hpp"

namespace ms::dem {
namespace {

Vec3 at_deg(double a) {
    const double r = a * kPi / 180;
    return {std::sin(r), std::cos(r), 0};
}

WallSlot slot(std::uint16_t wall, std::uint32_t prim, const Vec3& n, bool plane = false) {
    WallSlot s;
    s.wall = wall;
    s.primitive = prim;
    s.normal_body = n;
    s.is_plane = plane;
    s.active = 1;
    return s;
}

// A ball touching two facets: the contact on facet 5 has moved on to facet 9
// (its normal turned by 8 deg, now 2 deg from the other slot's), the contact
// on facet 7 has stayed. Each keeps its own history.
TEST(WallSlotMatch, AContactThatStayedKeepsItsSlotWhateverTheOrder) {
    WallSlot slots[kWallSlots] = {slot(0, 5, at_deg(0)), slot(0, 7, at_deg(10))};
    const SlotKey moved{9, false, at_deg(8)}, stayed{7, false, at_deg(10)};
    for (int order = 0; order < 2; ++order) {
        const SlotKey keys[2] = {order ? stayed : moved, order ? moved : stayed};
        int out[2];
        match_wall_slots(slots, 0b11, 0, 0, keys, 2, out);
        EXPECT_EQ(out[order ? 1 : 0], 0) << "the moved contact continues facet 5's slot";
        EXPECT_EQ(out[order ? 0 : 1], 1) << "the contact on facet 7 keeps its slot";
    }
}

TEST(WallSlotMatch, OtherWallsPlanesTakenAndFullSlots) {
    WallSlot slots[kWallSlots] = {slot(1, 5, at_deg(0)), slot(0, 5, at_deg(0), true), slot(0, 3, at_deg(0))};
    int out[2];
    // wall 0, triangle 5: not wall 1's slot, not the plane 5 slot; the normal
    // matches slot 2 (triangle 3), unless slot 2 was taken by an earlier wall
    const SlotKey k{5, false, at_deg(5)};
    match_wall_slots(slots, 0b111, 0, 0, &k, 1, out);
    EXPECT_EQ(out[0], 2);
    match_wall_slots(slots, 0b111, 0b100, 0, &k, 1, out);
    EXPECT_EQ(out[0], 3) << "a free slot, with a fresh history";
    // two new contacts far from every normal: two different free slots
    const SlotKey far[2] = {{40, false, at_deg(90)}, {41, false, at_deg(180)}};
    match_wall_slots(slots, 0b111, 0, 0, far, 2, out);
    EXPECT_EQ(out[0], 3);
    EXPECT_EQ(out[1], 4);
    // every slot holds a contact of another wall: nothing left
    WallSlot busy[kWallSlots];
    for (auto& s : busy)
        s = slot(2, 1, at_deg(0));
    match_wall_slots(busy, (1u << kWallSlots) - 1, 0, 0, &k, 1, out);
    EXPECT_EQ(out[0], -1);
}

} // namespace
} // namespace ms::dem
