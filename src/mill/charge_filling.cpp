#include "mill/charge_filling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::mill {
namespace {

// At most this many grid cells (4 bytes each); a finer grid is coarsened.
constexpr double kMaxCells = 1 << 24;

/// Placed spheres binned on a cubic grid over the drum. A sphere is listed in
/// every cell its bounding box touches, so that with cells about the smallest
/// diameter a candidate looks at only the few cells of its own box, however
/// large its neighbours are (a 10:1 size ratio would otherwise put a
/// thousand small spheres in the reach of every large one).
class SphereGrid {
  public:
    SphereGrid(double radius_m, double length_m, double cell_m)
        : lo_(-radius_m), cell_(cell_m),
          nxy_(std::max(1, static_cast<int>(std::ceil(2 * radius_m / cell_m)))),
          nz_(std::max(1, static_cast<int>(std::ceil(length_m / cell_m)))),
          head_(static_cast<std::size_t>(nxy_) * nxy_ * nz_, -1) {}

    void insert(const Vec3& c, double r) {
        const auto id = static_cast<std::int32_t>(centre_.size());
        centre_.push_back(c);
        radius_.push_back(r);
        for_cells(c, r, [&](std::size_t k) {
            entries_.push_back({id, head_[k]});
            head_[k] = static_cast<std::int32_t>(entries_.size() - 1);
            return true;
        });
    }

    /// Whether a sphere (c, r) is at least `gap` from every placed sphere.
    bool clear(const Vec3& c, double r, double gap) const {
        return for_cells(c, r + gap, [&](std::size_t k) {
            for (std::int32_t e = head_[k]; e >= 0; e = entries_[static_cast<std::size_t>(e)].next) {
                const auto j = static_cast<std::size_t>(entries_[static_cast<std::size_t>(e)].sphere);
                const double reach = r + radius_[j] + gap;
                if (norm2(c - centre_[j]) < reach * reach) return false;
            }
            return true;
        });
    }

  private:
    struct Entry {
        std::int32_t sphere, next;
    };
    double lo_, cell_;
    int nxy_, nz_;
    std::vector<std::int32_t> head_;
    std::vector<Entry> entries_;
    std::vector<Vec3> centre_;
    std::vector<double> radius_;

    int index(double v, double lo, int n) const {
        return std::clamp(static_cast<int>(std::floor((v - lo) / cell_)), 0, n - 1);
    }
    /// f(cell) for every cell of the box c +- h, until f returns false.
    template <class F> bool for_cells(const Vec3& c, double h, F&& f) const {
        const int x0 = index(c.x - h, lo_, nxy_), x1 = index(c.x + h, lo_, nxy_);
        const int y0 = index(c.y - h, lo_, nxy_), y1 = index(c.y + h, lo_, nxy_);
        const int z0 = index(c.z - h, 0, nz_), z1 = index(c.z + h, 0, nz_);
        for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x)
                    if (!f((static_cast<std::size_t>(z) * nxy_ + y) * nxy_ + x)) return false;
        return true;
    }
};

std::string class_name(const ChargeClass& c) {
    return fmt::format("{:.4g} mm '{}' particles (operating.charge[{}])", c.diameter_m * 1e3, c.material,
                       c.component);
}

} // namespace

std::vector<PlacedParticle> fill_charge(const MillGeometrySpec& spec, const std::vector<ChargeClass>& classes,
                                        const LinerClearance& liner, unsigned seed, const FillOptions& opt) {
    const double R = spec.diameter_m / 2, L = spec.length_m;
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < classes.size(); ++k) {
        if (classes[k].count < 0)
            throw Error(fmt::format("fill: {}: negative count", class_name(classes[k])));
        if (!(classes[k].diameter_m > 0))
            throw Error(fmt::format("fill: {}: the diameter must be positive", class_name(classes[k])));
        if (classes[k].count > 0) order.push_back(k);
    }
    if (order.empty()) return {};
    // largest first: small particles can go into the voids of large ones, not the other way round
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return classes[a].diameter_m > classes[b].diameter_m;
    });
    const double d_min = classes[order.back()].diameter_m;
    double cell = d_min * (1 + opt.pair_gap_frac);
    const double cells = std::ceil(2 * R / cell) * std::ceil(2 * R / cell) * std::ceil(L / cell);
    if (cells > kMaxCells) cell *= std::cbrt(cells / kMaxCells);
    SphereGrid grid(R, L, cell);

    std::mt19937_64 rng(seed);
    std::vector<PlacedParticle> out;
    long long total = 0;
    for (std::size_t k : order)
        total += classes[k].count;
    out.reserve(static_cast<std::size_t>(total));
    struct Site {
        int col, layer;
    };
    std::vector<Site> row_sites;
    for (std::size_t k : order) {
        const ChargeClass& cl = classes[k];
        const double d = cl.diameter_m, r = d / 2;
        const double gap = opt.pair_gap_frac * d, wall_gap = opt.wall_gap_frac * d,
                     jitter = opt.jitter_frac * d;
        const double pitch = d * (1 + opt.pair_gap_frac + 2 * opt.jitter_frac);
        // z layers spread evenly between the covers, as for equal balls (filling.cpp)
        const double z_lo = r + wall_gap + jitter, z_hi = L - z_lo;
        if (z_hi < z_lo)
            throw Error(fmt::format("fill: {} do not fit between the covers, {} m apart", class_name(cl), L));
        const int n_layers = 1 + static_cast<int>(std::floor((z_hi - z_lo) / pitch));
        const double dz = n_layers > 1 ? (z_hi - z_lo) / (n_layers - 1) : 0;
        const int half = static_cast<int>(std::ceil(R / pitch));
        std::uniform_real_distribution<double> u(-jitter, jitter);
        int placed = 0;
        for (int row = 0; placed < cl.count; ++row) {
            const double y = -R + r + wall_gap + jitter + row * pitch;
            if (y > R - r)
                throw Error(fmt::format(
                    "fill: the charge does not fit in the drum: {} of {} {} found room, with every larger "
                    "class placed; lower operating.fill_frac (or operating.charge_mass_kg), or check the "
                    "shares of [[operating.charge]] (volume_fraction_of_mill, mass_fraction) and "
                    "operating.bulk_porosity",
                    placed, cl.count, class_name(cl)));
            row_sites.clear();
            for (int col = -half; col <= half; ++col)
                if (std::hypot(col * pitch, y) + r <= R + jitter) // else no jitter brings it inside the ring
                    for (int l = 0; l < n_layers; ++l)
                        row_sites.push_back({col, l});
            // a seeded order within the row: the class's last, partial row is spread across it
            for (std::size_t i = row_sites.size(); i > 1; --i)
                std::swap(row_sites[i - 1], row_sites[static_cast<std::size_t>(rng() % i)]);
            for (const Site& s : row_sites) {
                const double z = n_layers > 1 ? z_lo + s.layer * dz : L / 2;
                const double jx = u(rng), jy = u(rng), jz = u(rng);
                const Vec3 p{s.col * pitch + jx, y + jy, z + jz};
                if (!liner(p, r + wall_gap) || !grid.clear(p, r, gap)) continue;
                grid.insert(p, r);
                out.push_back({p, static_cast<int>(k)});
                if (++placed == cl.count) break;
            }
        }
    }
    return out;
}

} // namespace ms::mill
