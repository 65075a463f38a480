// The four-lane contact arithmetic (lanes.hpp, pair_kernel.hpp) against the
// one-contact evaluators on random contacts: every model, sticking and
// sliding, loading and unloading, mixed materials, a pack's unused lanes.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dem/model_list.hpp"
#include "dem/pair_kernel.hpp"
#include "dem/particles.hpp"

namespace ms::dem {
namespace {

// The lane and scalar code are the same expressions; they round apart only
// where the compiler fuses a multiply-add in one and not the other (an ulp of
// an intermediate, amplified by the subtractions of a contact: the spring's
// projection, the loss as work minus stored energy). Measured on these
// scenes: 1,360 of the compared numbers differ by more than 1e-15 of their
// scale, 224 by 1e-14, 2 by 1e-13, none by 1e-12; 1e-12 is a millionth of what any
// verification test resolves. The lanes run every pair (no scalar tail), so
// a run's bits never depend on this difference.
constexpr double kRel = 1e-12;

double scale_of(const Vec3& v) {
    return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z), 1e-300});
}
void expect_near3(const Vec3& a, const Vec3& b, double scale, const char* what) {
    EXPECT_NEAR(a.x, b.x, kRel * scale) << what;
    EXPECT_NEAR(a.y, b.y, kRel * scale) << what;
    EXPECT_NEAR(a.z, b.z, kRel * scale) << what;
}

PairConstants random_constants(std::mt19937_64& g) {
    std::uniform_real_distribution<double> u(0, 1);
    PairConstants c;
    c.e_star = 1e7 * (1 + 100 * u(g));
    c.g_star = 0.4 * c.e_star;
    c.restitution = 0.3 + 0.6 * u(g);
    c.damping_ratio = 0.05 + 0.4 * u(g);
    c.mu_static = 0.2 + 0.5 * u(g);
    c.mu_dynamic = c.mu_static * (0.6 + 0.4 * u(g));
    c.mu_rolling = u(g) < 0.1 ? 0.0 : 0.01 + 0.1 * u(g); // some pairs without rolling resistance
    c.linear_stiffness_scale = c.e_star;
    c.tangential_ratio = 0.5 + u(g);
    c.rolling_damping_ratio = 0.3;
    return c;
}

// Particles in a small box, dense enough that many pairs overlap, with
// velocities, spins, last forces, and a history for every listed pair that
// mixes sticking and sliding, loading and unloading contacts.
struct Scene {
    Particles p;
    std::vector<PairConstants> constants;
    std::size_t nm = 2;
    std::vector<std::uint32_t> partner, row, rev_slot;
    std::vector<ContactHistory> hist;
    std::vector<PairJob> jobs;
    double dt = 2e-5;

    explicit Scene(unsigned seed) {
        std::mt19937_64 g(seed);
        std::uniform_real_distribution<double> u(0, 1);
        const int n = 60;
        for (int i = 0; i < n; ++i) {
            const double r = 0.004 + 0.003 * u(g);
            const Vec3 x{0.05 * u(g), 0.05 * u(g), 0.02 * u(g)};
            const Vec3 v{2 * u(g) - 1, 2 * u(g) - 1, 2 * u(g) - 1};
            const Vec3 w{50 * (u(g) - 0.5), 50 * (u(g) - 0.5), 50 * (u(g) - 0.5)};
            p.add(x, v, w, r, 2000 + 6000 * u(g), static_cast<MaterialId>(i % 2));
            p.force.back() = {u(g) - 0.5, u(g) - 0.5, u(g) - 0.5};
            p.torque.back() = {1e-4 * (u(g) - 0.5), 1e-4 * (u(g) - 0.5), 1e-4 * (u(g) - 0.5)};
        }
        for (std::size_t k = 0; k < nm * nm; ++k)
            constants.push_back(random_constants(g));
        constants[1] = constants[2]; // the table is symmetric
        for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(n); ++i)
            for (std::uint32_t j = i + 1; j < static_cast<std::uint32_t>(n); ++j) {
                const double rs = p.radius[i] + p.radius[j];
                if (norm2(p.pos[i] - p.pos[j]) >= rs * rs) continue;
                const auto k = static_cast<std::uint32_t>(partner.size());
                partner.push_back(j);
                row.push_back(i);
                rev_slot.push_back(k); // any one-to-one map will do
                jobs.push_back({k, i});
                ContactHistory h;
                const double s = 1e-6 * (1 + 1e3 * u(g) * u(g) * u(g)); // most stick, some slide
                h.tangential_spring = {s * (u(g) - 0.5), s * (u(g) - 0.5), s * (u(g) - 0.5)};
                h.rolling_torque = {1e-4 * (u(g) - 0.5), 1e-4 * (u(g) - 0.5), 1e-4 * (u(g) - 0.5)};
                h.max_overlap = (u(g) < 0.5 ? 0.0 : 2.0) * (rs - std::sqrt(norm2(p.pos[i] - p.pos[j])));
                h.sliding = u(g) < 0.3;
                hist.push_back(h);
            }
    }
};

// The scalar reference: what World::pair_pass computed before the lanes,
// one pair at a time through the one-contact evaluators.
template <class N, class R>
void reference(const Scene& s, std::vector<ContactHistory>& hist, std::vector<PairSide>& si,
               std::vector<PairSide>& sj, std::vector<double>& diss) {
    const Particles& p = s.p;
    const double h = 0.5 * s.dt;
    for (const PairJob& job : s.jobs) {
        const std::uint32_t i = job.i, j = s.partner[job.k];
        const Vec3 vi = p.vel[i] + p.force[i] * (p.inv_mass[i] * h);
        const Vec3 vj = p.vel[j] + p.force[j] * (p.inv_mass[j] * h);
        const Vec3 wi = p.omega[i] + p.torque[i] * (p.inv_inertia[i] * h);
        const Vec3 wj = p.omega[j] + p.torque[j] * (p.inv_inertia[j] * h);
        const Vec3 d = p.pos[i] - p.pos[j];
        const double ri = p.radius[i], rj = p.radius[j], rsum = ri + rj, dist = std::sqrt(norm2(d));
        const Vec3 n = d / dist;
        const double overlap = rsum - dist;
        const Vec3 ci = n * -(ri - 0.5 * overlap), cj = n * (rj - 0.5 * overlap);
        const Vec3 vrel = (vi + cross(wi, ci)) - (vj + cross(wj, cj));
        ContactState c;
        c.overlap = overlap;
        c.n = lanes(n);
        c.vn = dot(vrel, n);
        c.vt = lanes(vrel - n * c.vn);
        const Vec3 wrel = p.omega[i] - p.omega[j];
        c.omega_rel = lanes(wrel - n * dot(wrel, n));
        const double mi = p.mass[i], mj = p.mass[j], Ii = 1.0 / p.inv_inertia[i], Ij = 1.0 / p.inv_inertia[j];
        c.r_eff = ri * rj / rsum;
        c.m_eff = mi * mj / (mi + mj);
        c.i_rolling = 1.0 / (1.0 / (Ii + mi * ri * ri) + 1.0 / (Ij + mj * rj * rj));
        c.i_spin = 1.0 / (p.inv_inertia[i] + p.inv_inertia[j]);
        c.dt = s.dt;
        const ContactResult r =
            resolve_contact<N, R>(s.constants[p.material[i] * s.nm + p.material[j]], c, hist[job.k]);
        si[job.k] = {r.force, cross(ci, r.force) + r.rolling};
        sj[s.rev_slot[job.k]] = {-r.force, cross(cj, -r.force) - r.rolling};
        diss[job.k] = r.dissipated_j;
    }
}

struct Compare {
    int sliding = 0, unloading = 0, pairs = 0;
    template <class N, class R> void operator()() {
        for (unsigned seed = 1; seed <= 4; ++seed) {
            Scene s(seed);
            // drop 0..3 jobs so every count of unused lanes in the last pack is seen
            s.jobs.resize(s.jobs.size() - seed % 4);
            const std::size_t np = s.partner.size();
            std::vector<ContactHistory> h_ref = s.hist, h_lane = s.hist;
            std::vector<PairSide> si_ref(np), sj_ref(np), si_lane(np), sj_lane(np);
            std::vector<double> d_ref(np, 0.0), d_lane(np, 0.0);
            reference<N, R>(s, h_ref, si_ref, sj_ref, d_ref);
            const PairArrays a{s.p.pos.data(),
                               s.p.vel.data(),
                               s.p.force.data(),
                               s.p.omega.data(),
                               s.p.torque.data(),
                               s.p.radius.data(),
                               s.p.mass.data(),
                               s.p.inv_mass.data(),
                               s.p.inv_inertia.data(),
                               s.p.material.data(),
                               s.partner.data(),
                               s.rev_slot.data(),
                               s.constants.data(),
                               s.nm,
                               h_lane.data(),
                               si_lane.data(),
                               sj_lane.data(),
                               d_lane.data(),
                               s.dt};
            resolve_pairs<N, R>(a, s.jobs.data(), s.jobs.size());
            ASSERT_GE(s.jobs.size(), 40u) << "the scene should hold many contacts";
            // a contact's booked work (-F . v dt, signed: a relaxing spring gives
            // some back) is a sum of terms of size |F| |v_rel| dt
            double v_scale = 0;
            for (std::size_t i = 0; i < s.p.size(); ++i)
                v_scale = std::max(v_scale, 2 * (norm(s.p.vel[i]) + norm(s.p.omega[i]) * s.p.radius[i]));
            for (std::size_t k = 0; k < np; ++k) {
                const double fs = scale_of(si_ref[k].force), ts = scale_of(si_ref[k].torque);
                const double ds = std::max(std::abs(d_ref[k]), fs * v_scale * s.dt);
                expect_near3(si_lane[k].force, si_ref[k].force, fs, "force on i");
                expect_near3(si_lane[k].torque, si_ref[k].torque, ts, "torque on i");
                expect_near3(sj_lane[k].force, sj_ref[k].force, fs, "force on j");
                expect_near3(sj_lane[k].torque, sj_ref[k].torque, scale_of(sj_ref[k].torque), "torque on j");
                EXPECT_NEAR(d_lane[k], d_ref[k], kRel * std::max(ds, 1e-300)) << "dissipation";
                expect_near3(h_lane[k].tangential_spring, h_ref[k].tangential_spring,
                             scale_of(h_ref[k].tangential_spring), "spring");
                expect_near3(h_lane[k].rolling_torque, h_ref[k].rolling_torque,
                             scale_of(h_ref[k].rolling_torque), "rolling spring");
                EXPECT_NEAR(h_lane[k].max_overlap, h_ref[k].max_overlap,
                            kRel * h_ref[k].max_overlap + 1e-300);
                EXPECT_EQ(h_lane[k].sliding, h_ref[k].sliding) << "pair " << k;
                EXPECT_EQ(h_lane[k].unloading, h_ref[k].unloading) << "pair " << k;
                sliding += h_ref[k].sliding;
                unloading += h_ref[k].unloading;
            }
            // the jobs left out of the list are untouched: a pack's unused lanes write nothing
            for (std::size_t q = s.jobs.size(); q < np; ++q) {
                EXPECT_EQ(norm2(si_lane[q].force), 0.0);
                EXPECT_EQ(h_lane[q].max_overlap, s.hist[q].max_overlap);
            }
            pairs += static_cast<int>(s.jobs.size());
        }
    }
};

TEST(PairKernel, FourLanesAgreeWithOneContactAtATimeForEveryModel) {
    for (std::size_t n = 0; n < NormalModels::size; ++n)
        for (std::size_t r = 0; r < RollingModels::size; ++r) {
            Compare c;
            dispatch_models(n, r, c);
            EXPECT_GT(c.pairs, 200);
            EXPECT_GT(c.sliding, 10) << "sliding contacts must be among those compared";
            if (n == 1) {
                EXPECT_GT(c.unloading, 10) << "unloading contacts must be among those compared";
            }
        }
}

TEST(PairKernel, LaneSelectsKeepTheScalarBranchValues) {
    // max and min follow std::max / std::min lane by lane, and a select
    // keeps each lane's own choice
    const Pack a{1.0, -2.0, 3.0, 0.0}, b{0.5, 4.0, 3.0, -0.0};
    const Pack mx = lane_max(a, b), mn = lane_min(a, b);
    for (int l = 0; l < kLanes; ++l) {
        EXPECT_EQ(mx[l], std::max(a[l], b[l]));
        EXPECT_EQ(mn[l], std::min(a[l], b[l]));
        EXPECT_EQ(std::signbit(mx[l]), std::signbit(std::max(a[l], b[l])));
    }
    const Pack s = lane_sqrt(Pack{4.0, 2.0, 0.0, 1e-300});
    for (int l = 0; l < kLanes; ++l)
        EXPECT_EQ(s[l], std::sqrt(Pack{4.0, 2.0, 0.0, 1e-300}[l]));
}

} // namespace
} // namespace ms::dem
