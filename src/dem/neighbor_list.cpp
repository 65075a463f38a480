// Neighbour search: linked cells -> Verlet half list with a skin. History of a
// pair is carried across rebuilds by the particles' stable ids, so spatial
// re-sorting never loses a tangential or rolling spring.
#include <algorithm>
#include <cmath>

#include "dem/triangle_contact.hpp"
#include "dem/world_impl.hpp"

namespace ms::dem {

namespace {

struct CellGrid {
    Vec3 lo;
    double inv = 1;
    double inv_z = 1; // = inv, except in a periodic domain: nz cells fill the period exactly
    int nx = 1, ny = 1, nz = 1;
    bool periodic_z = false; // z neighbours wrap around (nz >= 3)
    int clampi(double v, int n) const { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); }
    int cell_of(const Vec3& p, int& ix, int& iy, int& iz) const {
        ix = clampi((p.x - lo.x) * inv, nx);
        iy = clampi((p.y - lo.y) * inv, ny);
        iz = clampi((p.z - lo.z) * inv_z, nz);
        return (iz * ny + iy) * nx + ix;
    }
};

/// At most this many cells per particle (and at least kMinCells in all): a
/// particle flung far away stretches the bounding box, and cells of the
/// contact size would then need memory without bound (1024^3 cells were 4 GB).
/// Larger cells stay correct (a cell only has to be at least the cutoff);
/// they cost time, not memory, until the stray particle is caught.
constexpr double kCellsPerParticle = 8;
constexpr double kMinCells = 4096;

CellGrid make_grid(const Particles& p, double cell, int team, const PeriodicZ& per) {
    // min and max are exact, so the parallel reduction gives the serial box
    double lx = 1e300, ly = 1e300, lz = 1e300, hx = -1e300, hy = -1e300, hz = -1e300;
    const auto ni = static_cast<long>(p.size());
#pragma omp parallel for schedule(static) reduction(min                                                      \
                                                    : lx, ly, lz)                                            \
    reduction(max                                                                                            \
              : hx, hy, hz) if (ni >= kParallelMin) num_threads(team)
    for (long i = 0; i < ni; ++i) {
        const Vec3& x = p.pos[i];
        lx = std::min(lx, x.x), ly = std::min(ly, x.y), lz = std::min(lz, x.z);
        hx = std::max(hx, x.x), hy = std::max(hy, x.y), hz = std::max(hz, x.z);
    }
    // a periodic period is one box along z, from its origin (positions are wrapped into it)
    if (per.on()) lz = per.origin, hz = per.origin + per.length;
    const Vec3 lo{lx, ly, lz}, hi{hx, hy, hz};
    const double cap = std::max(kMinCells, kCellsPerParticle * static_cast<double>(p.size()));
    auto count = [&](double a, double b, double c) { return std::min(std::floor((b - a) / c) + 1, 1e15); };
    for (int k = 0; k < 200; ++k) { // grows the cell by 2^(1/3) until the grid fits the cap
        const double total = count(lo.x, hi.x, cell) * count(lo.y, hi.y, cell) * count(lo.z, hi.z, cell);
        if (total <= cap) break;
        cell *= std::max(1.2599210498948732, std::cbrt(total / cap));
    }
    CellGrid g;
    g.lo = lo;
    g.inv = 1.0 / cell;
    auto n = [&](double a, double b) {
        return std::max(1, static_cast<int>(std::min(count(a, b, cell), static_cast<double>(1 << 20))));
    };
    g.nx = n(lo.x, hi.x);
    g.ny = n(lo.y, hi.y);
    g.nz = n(lo.z, hi.z);
    g.inv_z = g.inv;
    if (per.on()) {
        // whole cells in the period, each at least the cutoff (setup checked
        // that three fit). Cells grown by the cap (a stray particle far out in
        // x or y) may not: then one cell spans the period, and the nearest
        // image in the distance test still finds every pair.
        const int fit = static_cast<int>(std::floor(per.length / cell));
        g.periodic_z = fit >= 3;
        g.nz = g.periodic_z ? fit : 1;
        g.inv_z = g.periodic_z ? g.nz * per.inv : 0;
    }
    return g;
}

/// Builds a CSR list (start, items) with one search per row: rows go in
/// blocks, each block appends its rows' entries to a buffer of its own, and
/// the buffers are concatenated in block order, so the result does not depend
/// on the thread count or the schedule. (Counting first and filling second
/// searched every row twice; the search is most of a rebuild.)
/// visit_row(i, out, scratch) appends row i's entries to out.
/// block: the blocks' buffers, kept between rebuilds so that a rebuild
/// allocates nothing once the lists have reached their size.
template <class T, class VisitRow>
void gather_rows(std::size_t n, std::vector<std::uint32_t>& start, std::vector<T>& items,
                 std::vector<std::vector<T>>& block, int team, VisitRow&& visit_row) {
    constexpr std::size_t kBlock = 256;
    const std::size_t nb = (n + kBlock - 1) / kBlock;
    if (block.size() < nb) block.resize(nb);
    start.assign(n + 1, 0);
    const auto nbl = static_cast<long>(nb);
    const bool par = static_cast<long>(n) >= kParallelMin;
#pragma omp parallel if (par) num_threads(team)
    {
        std::vector<std::uint32_t> scratch;
        scratch.reserve(64);
#pragma omp for schedule(dynamic, 1)
        for (long b = 0; b < nbl; ++b) {
            std::vector<T>& out = block[static_cast<std::size_t>(b)];
            out.clear();
            const std::size_t i0 = static_cast<std::size_t>(b) * kBlock, i1 = std::min(n, i0 + kBlock);
            for (std::size_t i = i0; i < i1; ++i) {
                const std::size_t before = out.size();
                visit_row(i, out, scratch);
                start[i + 1] = static_cast<std::uint32_t>(out.size() - before);
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i)
        start[i + 1] += start[i];
    items.resize(start[n]);
#pragma omp parallel for schedule(static) if (par) num_threads(team)
    for (long b = 0; b < nbl; ++b) {
        const auto& src = block[static_cast<std::size_t>(b)];
        std::copy(src.begin(), src.end(), items.begin() + start[static_cast<std::size_t>(b) * kBlock]);
    }
}

} // namespace

// Spatial sort + list rebuild. Called from World::step when the two largest
// moves since the last build sum to the skin, or a particle moved a whole
// skin in a turning mesh's frame (World::kick_drift).
void rebuild_lists(World& w, World::Impl& im, bool sort_now, HugeVector<WallSlot>& slots) {
    Particles& p = w.particles;
    const std::size_t n = p.size();
    const double rmax = p.max_radius();
    const double cell = 2 * rmax + im.skin;

    const auto ni = static_cast<long>(n);
    const bool par = ni >= kParallelMin;
    const int team = w.team();
    // old list, keyed by stable ids; the old and new lists are two buffers
    // swapped at each rebuild (no allocation once they have their size)
    std::vector<std::uint32_t>& old_row_of_id = im.old_row_of_id;
    old_row_of_id.resize(n);
#pragma omp parallel for schedule(static) if (par) num_threads(team)
    for (long i = 0; i < ni; ++i)
        old_row_of_id[p.id[i]] = static_cast<std::uint32_t>(i);
    std::swap(im.row_start, im.old_start);
    const std::vector<std::uint32_t>& old_start = im.old_start;
    std::vector<std::uint32_t>& old_partner_id = im.old_partner_id;
    old_partner_id.resize(im.partner.size());
    const auto nold = static_cast<long>(old_start.empty() ? 0 : old_start.size() - 1);
#pragma omp parallel for schedule(static) if (par) num_threads(team)
    for (long i = 0; i < nold; ++i)
        for (std::uint32_t k = old_start[i]; k < old_start[i + 1]; ++k)
            old_partner_id[k] = p.id[im.partner[k]];
    std::swap(im.pair_hist, im.old_hist);
    std::swap(im.pair_active, im.old_active);
    const HugeVector<ContactHistory>& old_hist = im.old_hist;
    const std::vector<std::uint8_t>& old_active = im.old_active;

    const PeriodicZ per = im.periodic;
    CellGrid g = make_grid(p, cell, team, per);
    const int ncell = g.nx * g.ny * g.nz;
    std::vector<int>& cell_of = im.cell_of;
    cell_of.resize(n);
#pragma omp parallel for schedule(static) if (par) num_threads(team)
    for (long i = 0; i < ni; ++i) {
        int ix, iy, iz;
        cell_of[i] = g.cell_of(p.pos[i], ix, iy, iz);
    }

    // each cell's first item (a sort keeps every cell's count)
    im.cell_start.assign(static_cast<std::size_t>(ncell) + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
        ++im.cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
    for (int c = 0; c < ncell; ++c)
        im.cell_start[c + 1] += im.cell_start[c];
    std::vector<std::uint32_t>& fill = im.cell_fill;

    if (sort_now) {
        // a counting sort by cell, stable in the current order: O(n), and the
        // same order for any thread count (a comparison sort by (cell, id) was
        // a fifth of a rebuild)
        std::vector<std::uint32_t>& perm = im.perm_scratch;
        perm.resize(n);
        fill.assign(im.cell_start.begin(), im.cell_start.end() - 1);
        for (std::size_t i = 0; i < n; ++i)
            perm[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
        p.permute(perm, team);
        // a slot outside its particle's mask is all zeros (the particle pass
        // clears a slot when its contact ends): only the masked ones move,
        // into a buffer kept between sorts (a fresh one cost a page fault per
        // 4 kB, 1.1 kB of slots per particle). That buffer holds the slots
        // of the sort before, non-zero where sorted_mask says: those are
        // cleared, not the whole buffer (11 MB at every rebuild).
        HugeVector<WallSlot>& s2 = im.sorted_slots;
        const bool reuse = s2.size() == slots.size() && im.sorted_mask.size() == n;
        if (!reuse) s2.assign(slots.size(), WallSlot{});
        std::vector<int>& c2 = im.cell_scratch; // swapped with cell_of below, as m2 with slot_mask
        std::vector<std::uint8_t>& m2 = im.mask_scratch;
        c2.resize(n);
        m2.resize(n);
#pragma omp parallel for schedule(static) if (par) num_threads(team)
        for (long kk = 0; kk < ni; ++kk) {
            const auto k = static_cast<std::size_t>(kk);
            if (reuse)
                for (unsigned m = im.sorted_mask[k]; m; m &= m - 1)
                    s2[k * kWallSlots + static_cast<std::size_t>(__builtin_ctz(m))] = WallSlot{};
            m2[k] = im.slot_mask[perm[k]];
            for (unsigned m = m2[k]; m; m &= m - 1) {
                const auto q = static_cast<std::size_t>(__builtin_ctz(m));
                s2[k * kWallSlots + q] = slots[perm[k] * kWallSlots + q];
            }
            c2[k] = cell_of[perm[k]];
        }
        im.sorted_mask = im.slot_mask; // what s2 holds after the swap below, by the old order
        slots.swap(s2);
        cell_of.swap(c2);
        im.slot_mask.swap(m2);
    }

    // particles into cells (after a sort: in slot order)
    im.cell_items.resize(n);
    {
        fill.assign(im.cell_start.begin(), im.cell_start.end() - 1);
        for (std::size_t i = 0; i < n; ++i)
            im.cell_items[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
    }

    // half list: row i holds the partners j > i within the cutoff. The three
    // cells of a row along x are consecutive cells, so their items are one
    // range of cell_items: nine ranges per particle instead of 27 cells.
    // Sorted at this rebuild, the particles of a cell are consecutive and
    // the cells in order: a row of cells below the particle's own holds only
    // j < i and is skipped, a row above only j > i, and the own row's
    // partners start after i. Half the items of the search, for a sort that
    // is one counting pass.
    auto visit = [&](std::size_t i, std::vector<std::uint32_t>& out, std::vector<std::uint32_t>&) {
        int ix, iy, iz;
        const int own = g.cell_of(p.pos[i], ix, iy, iz);
        const int own_row = own - ix;
        const int x0 = std::max(ix - 1, 0), x1 = std::min(ix + 1, g.nx - 1);
        const Vec3 xi = p.pos[i];
        const double ri = p.radius[i];
        // z neighbours: iz - 1 .. iz + 1, wrapped around a periodic period
        const int z0 = g.periodic_z ? iz - 1 : std::max(iz - 1, 0);
        const int z1 = g.periodic_z ? iz + 1 : std::min(iz + 1, g.nz - 1);
        for (int zz = z0; zz <= z1; ++zz)
            for (int cy = std::max(iy - 1, 0); cy <= std::min(iy + 1, g.ny - 1); ++cy) {
                const int cz = g.periodic_z ? (zz + g.nz) % g.nz : zz;
                const int row = (cz * g.ny + cy) * g.nx;
                std::uint32_t k0 = im.cell_start[row + x0];
                const std::uint32_t k1 = im.cell_start[row + x1 + 1];
                if (sort_now) {
                    if (row < own_row) continue;
                    if (row == own_row) k0 = std::max(k0, static_cast<std::uint32_t>(i) + 1);
                }
                // branch-free: every item is written, and kept when it is a
                // partner (half of the items are j < i, and a branch on it
                // or on the distance was mispredicted)
                std::size_t m = out.size();
                out.resize(m + (k1 - k0));
                std::uint32_t* o = out.data();
                for (std::uint32_t k = k0; k < k1; ++k) {
                    const std::uint32_t j = im.cell_items[k];
                    const double reach = ri + p.radius[j] + im.skin;
                    o[m] = j;
                    m += (j > i) & (norm2(per.image(xi - p.pos[j])) < reach * reach);
                }
                out.resize(m);
            }
    };
    gather_rows(n, im.row_start, im.partner, im.pair_blocks, team, visit);
    const std::size_t npairs = im.row_start[n];
    im.pair_hist.assign(npairs, ContactHistory{});
    im.side_i.assign(npairs, PairSide{});
    im.side_j.assign(npairs, PairSide{});
    im.pair_dissipated_j.assign(npairs, 0.0);
    im.pair_active.assign(npairs, 0);

    // The history of pair (a, b) is oriented from its row particle, the lower
    // slot: the spring is the displacement of that particle's surface and the
    // force on it is -kt s; the rolling torque acts on it. A spatial sort can
    // swap which of the two has the lower slot; the record found in b's old row
    // is then b's view and both vectors change sign. (Copied unchanged, a
    // sticking contact's friction reversed at every sort that flipped it.)
    // The activity flag goes along: a contact that ends on the step of a
    // rebuild is then seen ending by the force pass, which clears its history;
    // with the flag reset to 0 here, its spring, rolling torque and the
    // Walton-Braun maximum overlap outlived it and came back at the next touch.
    auto find_old = [&](std::uint32_t id_a, std::uint32_t id_b, ContactHistory& out, std::uint8_t& active) {
        if (old_start.empty()) return;
        const std::uint32_t ra = old_row_of_id[id_a];
        for (std::uint32_t k = old_start[ra]; k < old_start[ra + 1]; ++k)
            if (old_partner_id[k] == id_b) {
                if (!old_active[k]) return;
                out = old_hist[k];
                active = 1;
                return;
            }
        const std::uint32_t rb = old_row_of_id[id_b];
        for (std::uint32_t k = old_start[rb]; k < old_start[rb + 1]; ++k)
            if (old_partner_id[k] == id_a) {
                if (!old_active[k]) return;
                out = old_hist[k];
                out.tangential_spring = -out.tangential_spring;
                out.rolling_torque = -out.rolling_torque;
                active = 1;
                return;
            }
    };
    // old_row_of_id maps id -> old slot; after a sort the slots moved but the
    // old CSR is still indexed by old slot, which is what the map holds
#pragma omp parallel for schedule(dynamic, 256) if (par) num_threads(team)
    for (long ii = 0; ii < ni; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        const std::uint32_t k0 = im.row_start[i], k = im.row_start[i + 1];
        std::sort(im.partner.begin() + k0, im.partner.begin() + k);
        for (std::uint32_t q = k0; q < k; ++q)
            find_old(p.id[i], p.id[im.partner[q]], im.pair_hist[q], im.pair_active[q]);
    }

    // reverse index for the deterministic gather
    im.rev_start.assign(n + 1, 0);
    for (std::size_t k = 0; k < npairs; ++k)
        ++im.rev_start[im.partner[k] + 1];
    for (std::size_t i = 0; i < n; ++i)
        im.rev_start[i + 1] += im.rev_start[i];
    im.rev_pair.resize(npairs);
    {
        fill.assign(im.rev_start.begin(), im.rev_start.end() - 1); // the cells' scratch, reused
        for (std::size_t i = 0; i < n; ++i)
            for (std::uint32_t k = im.row_start[i]; k < im.row_start[i + 1]; ++k)
                im.rev_pair[fill[im.partner[k]]++] = k;
    }
    im.rev_slot.resize(npairs);
    for (std::size_t q = 0; q < npairs; ++q)
        im.rev_slot[im.rev_pair[q]] = static_cast<std::uint32_t>(q);

    // wall candidates: triangles within r + skin in each mesh wall's body frame
    const std::size_t nw = w.walls.size();
    auto visit_walls = [&](std::size_t i, std::vector<WallCandidate>& out,
                           std::vector<std::uint32_t>& scratch) {
        for (std::size_t wi = 0; wi < nw; ++wi) {
            const Wall& wall = w.walls[wi];
            if (wall.mesh.triangles.empty()) continue;
            const Vec3 pb = im.poses[wi].to_body(p.pos[i]);
            const double reach = p.radius[i] + im.skin;
            scratch.clear();
            im.grids[wi].query(wall.mesh, pb, reach, scratch);
            for (std::uint32_t t : scratch) {
                const auto& tri = wall.mesh.triangles[t];
                // exact distance test keeps the per-step list short
                const Vec3 a = wall.mesh.vertices[tri[0]], b = wall.mesh.vertices[tri[1]],
                           c = wall.mesh.vertices[tri[2]];
                if (closest_point_on_triangle(pb, a, b, c).dist2 <= reach * reach)
                    out.push_back(WallCandidate{t, static_cast<std::uint16_t>(wi)});
            }
        }
    };
    gather_rows(n, im.wall_start, im.wall_cand, im.wall_blocks, team, visit_walls);

    // reference positions for the next rebuild test
    im.ref_pos = p.pos;
    for (std::size_t wi = 0; wi < nw; ++wi) {
        if (!w.walls[wi].kinematics.moving() || w.walls[wi].mesh.triangles.empty()) {
            im.ref_body[wi].clear();
            continue;
        }
        std::vector<Vec3>& ref = im.ref_body[wi];
        ref.resize(n);
        const WallPose& pose = im.poses[wi];
#pragma omp parallel for schedule(static) if (par) num_threads(team)
        for (long i = 0; i < ni; ++i)
            ref[i] = pose.to_body(p.pos[i]);
    }
}

} // namespace ms::dem
