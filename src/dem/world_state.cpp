// Exact binary state of a World for checkpoint/resume. Everything that
// influences the next step is written: particle arrays, contact histories and
// lists (so the rebuild and sort schedule continue unchanged), wall slots,
// counters. Static set-up (materials, walls, settings) is rebuilt from the case.
#include <algorithm>
#include <cstring>
#include <istream>
#include <ostream>
#include <type_traits>

#include "common/error.hpp"
#include "dem/world_impl.hpp"

namespace ms::dem {

namespace {
constexpr std::uint64_t kMagic = 0x4d494c4c53454e53ull; // "MILLSENS"
// Bump with every change of what save_state writes or of a raw-copied
// struct's layout (WallSlot, ContactHistory, PairResult, WallCandidate,
// GroupLoad): an old checkpoint is then refused by name instead of being
// misread. load_state also checks every array's size against the case.
constexpr std::uint32_t kStateVersion = 4; // 2: WallSlot holds the wall torque, rolling couple included;
                                           // 3: and the force-map triangle of a plane contact;
                                           // 4: the triangles' wear sums follow the group loads

// Checkpoints copy these records as raw bytes: a change of their layout
// must come with a new kStateVersion (and the sizes here), or a checkpoint
// written before would be read into the wrong fields.
static_assert(sizeof(Vec3) == 24 && sizeof(ContactHistory) == 64 && sizeof(PairResult) == 80);
static_assert(sizeof(WallSlot) == 184 && sizeof(WallCandidate) == 8 && sizeof(GroupLoad) == 72,
              "a record that checkpoints copy changed: bump kStateVersion and update these sizes");
// ... and none has implicit padding (its bytes would be whatever the heap
// held, and bench's state digest, a hash of these bytes, varied from one
// invocation to the next): every field's size summed is the record's size
static_assert(sizeof(WallSlot) == sizeof(ContactHistory) + 3 * sizeof(Vec3) + 4 + 2 + sizeof(GroupId) + 1 +
                                      3 + 4 + 3 * sizeof(double) + 1 + 7);
static_assert(sizeof(GroupLoad) == 2 * sizeof(Vec3) + 2 * sizeof(double) + 4 + 4);
static_assert(sizeof(ContactHistory) == 2 * sizeof(Vec3) + sizeof(double) + 1 + 1 + 6);

template <class T> void put(std::ostream& o, const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T, class A> void put_vec(std::ostream& o, const std::vector<T, A>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(o, v.size());
    if (!v.empty())
        o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T> void get(std::istream& i, T& v) {
    if (!i.read(reinterpret_cast<char*>(&v), sizeof(T))) throw Error("checkpoint is truncated");
}
template <class T, class A> void get_vec(std::istream& i, std::vector<T, A>& v) {
    std::uint64_t n = 0;
    get(i, n);
    if (n > (1ull << 34) / sizeof(T)) throw Error("checkpoint is corrupt (array size)");
    v.resize(n);
    if (n && !i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
        throw Error("checkpoint is truncated");
}
} // namespace

void World::save_state(std::ostream& o) const {
    const Impl& im = *impl_;
    put(o, kMagic);
    put(o, kStateVersion);
    put(o, time_);
    put(o, dt_);
    put(o, step_);
    put(o, rebuilds_);
    put(o, slot_overflows_);
    put(o, tri_force_steps_);
    const Particles& p = particles;
    put_vec(o, p.pos);
    put_vec(o, p.vel);
    put_vec(o, p.omega);
    put_vec(o, p.force);
    put_vec(o, p.torque);
    put_vec(o, p.radius);
    put_vec(o, p.mass);
    put_vec(o, p.inv_mass);
    put_vec(o, p.inv_inertia);
    put_vec(o, p.material);
    put_vec(o, p.id);
    put_vec(o, wall_slots_);
    put_vec(o, im.row_start);
    put_vec(o, im.partner);
    put_vec(o, im.pair_hist);
    {
        std::vector<PairResult> results(im.side_i.size());
        for (std::size_t k = 0; k < results.size(); ++k)
            results[k] = {im.side_i[k].force, im.side_i[k].torque, im.side_j[im.rev_slot[k]].torque,
                          im.pair_dissipated_j[k]};
        put_vec(o, results);
    }
    put_vec(o, im.pair_active);
    put_vec(o, im.slot_mask);
    put_vec(o, im.rev_start);
    put_vec(o, im.rev_pair);
    put_vec(o, im.wall_start);
    put_vec(o, im.wall_cand);
    put_vec(o, im.ref_pos);
    put<std::uint64_t>(o, im.ref_body.size());
    for (const auto& rb : im.ref_body)
        put_vec(o, rb);
    put(o, im.dissipated_j);
    put(o, im.drive_work_j);
    put(o, im.last_dissipation_w);
    put(o, im.last_drive_w);
    put<std::uint64_t>(o, tri_force_sum_.size());
    for (const auto& t : tri_force_sum_)
        put_vec(o, t);
    put_vec(o, group_loads_);
    put<std::uint64_t>(o, tri_wear_sum_.size());
    for (const auto& t : tri_wear_sum_)
        put_vec(o, t);
}

void World::load_state(std::istream& in) {
    Impl& im = *impl_;
    std::uint64_t magic = 0;
    std::uint32_t version = 0;
    get(in, magic);
    if (magic != kMagic) throw Error("not a millsense checkpoint");
    get(in, version);
    // version 2 differs only by the zero padding where a slot now keeps its force-map triangle,
    // version 3 by the wear sums it lacks at the end
    if (version != kStateVersion && version != 2 && version != 3)
        throw Error(fmt::format("checkpoint state version {} is not this build's version {}", version,
                                kStateVersion));
    get(in, time_);
    get(in, dt_);
    get(in, step_);
    get(in, rebuilds_);
    get(in, slot_overflows_);
    get(in, tri_force_steps_);
    Particles& p = particles;
    const std::size_t n_expected = p.size();
    get_vec(in, p.pos);
    get_vec(in, p.vel);
    get_vec(in, p.omega);
    get_vec(in, p.force);
    get_vec(in, p.torque);
    get_vec(in, p.radius);
    get_vec(in, p.mass);
    get_vec(in, p.inv_mass);
    get_vec(in, p.inv_inertia);
    get_vec(in, p.material);
    get_vec(in, p.id);
    if (p.size() != n_expected)
        throw Error(fmt::format("checkpoint holds {} particles, the case {}: it was written for another case",
                                p.size(), n_expected));
    get_vec(in, wall_slots_);
    if (version == 2)
        for (WallSlot& sl : wall_slots_)
            sl.map_triangle = 0xffffffffu;
    get_vec(in, im.row_start);
    get_vec(in, im.partner);
    get_vec(in, im.pair_hist);
    std::vector<PairResult> results;
    get_vec(in, results);
    get_vec(in, im.pair_active);
    get_vec(in, im.slot_mask);
    get_vec(in, im.rev_start);
    get_vec(in, im.rev_pair);
    if (results.size() != im.partner.size() || im.rev_pair.size() != results.size())
        throw Error("checkpoint pair lists are inconsistent");
    im.rev_slot.resize(results.size());
    for (std::size_t q = 0; q < im.rev_pair.size(); ++q) {
        if (im.rev_pair[q] >= results.size()) throw Error("checkpoint pair lists are inconsistent");
        im.rev_slot[im.rev_pair[q]] = static_cast<std::uint32_t>(q);
    }
    im.side_i.resize(results.size());
    im.side_j.resize(results.size());
    im.pair_dissipated_j.resize(results.size());
    for (std::size_t k = 0; k < results.size(); ++k) {
        im.side_i[k] = {results[k].force, results[k].torque_i};
        im.side_j[im.rev_slot[k]] = {-results[k].force, results[k].torque_j};
        im.pair_dissipated_j[k] = results[k].dissipated_j;
    }
    get_vec(in, im.wall_start);
    get_vec(in, im.wall_cand);
    get_vec(in, im.ref_pos);
    std::uint64_t nrb = 0;
    get(in, nrb);
    if (nrb != walls.size())
        throw Error("checkpoint was written for a case with a different number of walls");
    im.ref_body.resize(nrb);
    for (auto& rb : im.ref_body)
        get_vec(in, rb);
    get(in, im.dissipated_j);
    get(in, im.drive_work_j);
    get(in, im.last_dissipation_w);
    get(in, im.last_drive_w);
    std::uint64_t nt = 0;
    get(in, nt);
    tri_force_sum_.resize(nt);
    for (auto& t : tri_force_sum_)
        get_vec(in, t);
    // a state written without a wall's sums (accumulation off, or a build before its force map)
    // starts them from zero: the sums are output, and the step writes into every one of them
    if (settings_.accumulate_triangle_forces && tri_force_sum_.size() == walls.size())
        for (std::size_t w = 0; w < walls.size(); ++w)
            if (tri_force_sum_[w].empty()) tri_force_sum_[w].assign(walls[w].output_triangles(), Vec3{});
    get_vec(in, group_loads_);
    // versions 2 and 3 had no wear sums: they start from zero (output, like the force sums)
    tri_wear_sum_.assign(walls.size(), {});
    if (version >= 4) {
        std::uint64_t nw = 0;
        get(in, nw);
        tri_wear_sum_.resize(nw);
        for (auto& t : tri_wear_sum_)
            get_vec(in, t);
    }
    if (settings_.accumulate_triangle_forces && tri_wear_sum_.size() == walls.size())
        for (std::size_t w = 0; w < walls.size(); ++w)
            if (tri_wear_sum_[w].empty())
                tri_wear_sum_[w].assign(walls[w].output_triangles(), TriangleWear{});
    check_loaded_sizes();
    for (std::size_t w = 0; w < walls.size(); ++w)
        im.poses[w] = walls[w].pose_at(time_);
}

// Every array read back against the particle, pair, wall and group counts:
// a checkpoint of another layout or case fails here, by name, instead of
// indexing past an array in the next step.
void World::check_loaded_sizes() const {
    const Impl& im = *impl_;
    const std::size_t n = particles.size(), np = im.partner.size();
    auto need = [](bool ok, const char* what) {
        if (!ok)
            throw Error(fmt::format("checkpoint state is inconsistent ({}): it was written by another "
                                    "layout of millsense or for another case",
                                    what));
    };
    need(wall_slots_.size() == n * kWallSlots, "wall slots");
    need(im.row_start.size() == n + 1 && im.row_start.back() == np, "pair list rows");
    need(im.pair_hist.size() == np && im.pair_active.size() == np, "pair histories");
    need(im.slot_mask.size() == n, "wall slot masks");
    need(im.rev_start.size() == n + 1, "reverse pair index");
    need(std::all_of(im.partner.begin(), im.partner.end(), [&](std::uint32_t j) { return j < n; }),
         "pair partners");
    need(im.wall_start.size() == n + 1 && im.wall_start.back() == im.wall_cand.size(), "wall candidate rows");
    for (const WallCandidate& c : im.wall_cand)
        need(c.wall < walls.size() && c.triangle < walls[c.wall].mesh.n_triangles(), "wall candidates");
    need(im.ref_pos.size() == n, "reference positions");
    for (const auto& rb : im.ref_body)
        need(rb.empty() || rb.size() == n, "body-frame reference positions");
    need(tri_force_sum_.size() == walls.size(), "triangle force sums");
    for (std::size_t w = 0; w < walls.size(); ++w)
        need(tri_force_sum_[w].empty() || tri_force_sum_[w].size() == walls[w].output_triangles(),
             "triangle force sums");
    need(group_loads_.size() == groups.size(), "wall group loads");
    need(tri_wear_sum_.size() == walls.size(), "triangle wear sums");
    for (std::size_t w = 0; w < walls.size(); ++w)
        need(tri_wear_sum_[w].empty() || tri_wear_sum_[w].size() == walls[w].output_triangles(),
             "triangle wear sums");
}

World::OverlapStats World::overlap_stats() const {
    OverlapStats st;
    DeepestContact& d = st.deepest;
    double sum = 0;
    const Particles& p = particles;
    const Impl& im = *impl_;
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::uint32_t k = im.row_start[i]; k < im.row_start[i + 1]; ++k) {
            const std::uint32_t j = im.partner[k];
            const double ov = p.radius[i] + p.radius[j] - norm(im.periodic.image(p.pos[i] - p.pos[j]));
            if (ov <= 0) continue;
            const double ratio = ov / std::min(p.radius[i], p.radius[j]);
            sum += ratio;
            ++st.contacts;
            if (ratio > d.overlap_ratio) d = {ratio, i, static_cast<std::int64_t>(j), 0};
        }
        for (int q = 0; q < kWallSlots; ++q) {
            const WallSlot& s = wall_slots_[i * kWallSlots + q];
            if (!s.active) continue;
            const double ratio = s.overlap / p.radius[i];
            sum += ratio;
            ++st.contacts;
            if (ratio > d.overlap_ratio) d = {ratio, i, -1, s.wall};
        }
    }
    st.mean_ratio = st.contacts ? sum / static_cast<double>(st.contacts) : 0.0;
    return st;
}

} // namespace ms::dem
