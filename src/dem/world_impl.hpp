#pragma once
// Internal state of World: neighbour lists, contact histories, per-pair
// results. Cold bookkeeping kept out of world.hpp.
#include <vector>

#include "dem/contact_kernel.hpp"
#include "dem/mesh_grid.hpp"
#include "dem/pair_kernel.hpp"
#include "dem/periodic.hpp"
#include "dem/plane_map.hpp"
#include "dem/wall_kinds.hpp"
#include "dem/world.hpp"

namespace ms::dem {

/// Below this many particles the loops run on one thread: opening a parallel
/// region costs more than the work (measured: 9x CPU time on a 200-sphere gas).
inline constexpr long kParallelMin = 2000;

/// One pair's results as the checkpoint stores them (the format predates the
/// split into PairSide arrays and is kept so older checkpoints still load).
struct PairResult {
    Vec3 force{};    // on i
    Vec3 torque_i{}; // total torque on i
    Vec3 torque_j{}; // total torque on j
    double dissipated_j = 0;
};

struct WallCandidate {
    std::uint32_t triangle;
    std::uint16_t wall;
    std::uint16_t pad = 0;
};

struct World::Impl {
    // material pair constants, n_materials^2
    std::vector<PairConstants> pair_constants;
    std::size_t n_materials = 0;
    const PairConstants& constants(MaterialId a, MaterialId b) const {
        return pair_constants[a * n_materials + b];
    }

    // half pair list (CSR over particle slots, partner slot > own slot)
    std::vector<std::uint32_t> row_start, partner;
    HugeVector<ContactHistory> pair_hist;
    // Pair results, zero while a pair is not in contact, so the gather sums
    // whole ranges without testing pair_active. side_i is indexed by pair k
    // (row order: particle i reads its own row); side_j by reverse slot q
    // (particle j reads rev_start[j]..rev_start[j+1] contiguously). The pair
    // pass scatters side_j writes instead of the gather scattering reads:
    // those reads were a third of the gather's time.
    HugeVector<PairSide> side_i, side_j;
    std::vector<double> pair_dissipated_j; // by pair k
    std::vector<std::uint32_t> rev_slot;   // pair k -> its reverse slot q
    // 1 while the pair touches: lets the passes skip the (large) result and
    // history records of listed pairs that are not in contact
    std::vector<std::uint8_t> pair_active;
    // per thread, the touching pairs of this step (pair_pass): scratch
    std::vector<std::vector<PairJob>> pair_jobs;
    // per particle, bit q set while wall slot q holds a contact: most particles
    // touch no wall, and their 6 slots are then never read
    std::vector<std::uint8_t> slot_mask;
    // reverse list: for particle j, the pairs where it is the partner
    std::vector<std::uint32_t> rev_start, rev_pair;

    // wall candidates (CSR over particle slots)
    std::vector<std::uint32_t> wall_start;
    std::vector<WallCandidate> wall_cand;
    std::vector<MeshGrid> grids; // one per wall (empty for plane walls)

    // rebuild reference: world positions and, per moving wall, body-frame positions
    std::vector<Vec3> ref_pos;
    std::vector<std::vector<Vec3>> ref_body; // [wall][particle], empty for fixed walls
    double skin = 0;
    PeriodicZ periodic; // off unless EngineSettings::periodic_z_length_m > 0

    // cell grid scratch
    std::vector<std::uint32_t> cell_start, cell_items, cell_fill;
    // rebuild scratch, kept so that a rebuild allocates nothing: the previous
    // lists (swapped with the current ones), the old list's partner ids, each
    // particle's cell, the row blocks of the two list searches
    std::vector<std::uint32_t> old_start, old_partner_id, old_row_of_id;
    HugeVector<ContactHistory> old_hist;
    std::vector<std::uint8_t> old_active;
    std::vector<int> cell_of;
    HugeVector<WallSlot> sorted_slots;     // the spatial sort's target, swapped with the slots
    std::vector<std::uint8_t> sorted_mask; // sorted_slots' non-zero slots, per particle of its order
    // the sort's permutation and the cells and slot masks in its order (swapped in)
    std::vector<std::uint32_t> perm_scratch;
    std::vector<int> cell_scratch;
    std::vector<std::uint8_t> mask_scratch;
    std::vector<std::vector<std::uint32_t>> pair_blocks;
    std::vector<std::vector<WallCandidate>> wall_blocks;

    // cumulative energy counters
    double dissipated_j = 0, drive_work_j = 0;
    double last_dissipation_w = 0, last_drive_w = 0;

    std::vector<WallPose> poses;
    std::vector<PlaneMap> plane_maps; // per wall; empty unless the wall has a plane_map
    // every wall's planes in the world frame at this step, wall w's at
    // [planes_world_start[w], planes_world_start[w + 1]): scratch, not state
    std::vector<PlaneInWorld> planes_world;
    std::vector<std::size_t> planes_world_start;

    // account_step scratch (per-chunk partial sums), not state
    std::vector<GroupLoad> acct_partial;
    std::vector<double> acct_dissipated, acct_drive;
};

} // namespace ms::dem
