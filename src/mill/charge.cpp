#include "mill/charge.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/vec3.hpp"

namespace ms::mill {

namespace {

// Hand-written fractions (a Bond table rounded to three digits) may miss 1 by
// this much; they are normalised. Further off is a typo.
constexpr double kSumTolerance = 1e-3;

std::optional<ChargeProblem> problem(std::size_t i, std::string key, std::string msg) {
    return ChargeProblem{i, std::move(key), std::move(msg)};
}

std::optional<ChargeProblem> fractions_problem(std::size_t i, const char* key, const std::vector<double>& f,
                                               std::size_t n, const char* of) {
    if (f.size() != n) return problem(i, key, fmt::format("has {} values but {} has {}", f.size(), of, n));
    double sum = 0;
    for (double v : f) {
        if (!(v >= 0) || !std::isfinite(v)) return problem(i, key, fmt::format("{} must be >= 0", v));
        sum += v;
    }
    if (std::abs(sum - 1) > kSumTolerance) return problem(i, key, fmt::format("adds up to {}, not 1", sum));
    return std::nullopt;
}

std::optional<ChargeProblem> classes_problem(const ChargeComponentSpec& c, std::size_t i) {
    const bool by_class = !c.diameters_m.empty(), by_table = !c.sizes_m.empty();
    if (by_class && by_table)
        return problem(i, "sizes_m",
                       "give either diameters_m (size classes) or sizes_m (a size distribution "
                       "table), not both");
    if (!by_class && !by_table)
        return problem(i, "diameters_m",
                       "missing: give diameters_m with mass_fractions or number_fractions, or sizes_m with "
                       "passing_fractions");
    if (by_class) {
        if (!c.passing_fractions.empty())
            return problem(i, "passing_fractions", "applies only to sizes_m (a size distribution table)");
        for (std::size_t k = 0; k < c.diameters_m.size(); ++k) {
            const double d = c.diameters_m[k];
            if (!(d > 0) || !std::isfinite(d))
                return problem(i, "diameters_m", fmt::format("{} must be > 0", d));
            for (std::size_t l = 0; l < k; ++l)
                if (c.diameters_m[l] == d)
                    return problem(i, "diameters_m", fmt::format("{} m is given twice", d));
        }
        const bool by_mass = !c.mass_fractions.empty(), by_number = !c.number_fractions.empty();
        if (by_mass && by_number)
            return problem(i, "number_fractions", "give either mass_fractions or number_fractions, not both");
        if (!by_mass && !by_number) {
            if (c.diameters_m.size() == 1) return std::nullopt; // one size: all of the component
            return problem(i, "mass_fractions",
                           fmt::format("missing: {} diameters need mass_fractions or number_fractions",
                                       c.diameters_m.size()));
        }
        return by_mass ? fractions_problem(i, "mass_fractions", c.mass_fractions, c.diameters_m.size(),
                                           "diameters_m")
                       : fractions_problem(i, "number_fractions", c.number_fractions, c.diameters_m.size(),
                                           "diameters_m");
    }
    const char* only_for_classes =
        "applies only to diameters_m (size classes); sizes_m takes passing_fractions";
    if (!c.mass_fractions.empty()) return problem(i, "mass_fractions", only_for_classes);
    if (!c.number_fractions.empty()) return problem(i, "number_fractions", only_for_classes);
    const auto& s = c.sizes_m;
    const auto& p = c.passing_fractions;
    if (s.size() < 2) return problem(i, "sizes_m", "needs at least 2 sizes (the bounds of one class)");
    if (p.size() != s.size())
        return problem(i, "passing_fractions",
                       fmt::format("has {} values but sizes_m has {}", p.size(), s.size()));
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (!(s[k] > 0) || !std::isfinite(s[k]))
            return problem(i, "sizes_m", fmt::format("{} must be > 0", s[k]));
        if (k > 0 && !(s[k] > s[k - 1])) return problem(i, "sizes_m", "must increase strictly");
        if (!(p[k] >= 0 && p[k] <= 1))
            return problem(i, "passing_fractions", fmt::format("{} is not in [0, 1]", p[k]));
        if (k > 0 && p[k] < p[k - 1])
            return problem(i, "passing_fractions", "is cumulative: it must not decrease");
    }
    if (p.front() != 0)
        return problem(
            i, "passing_fractions",
            fmt::format("starts at {}: the first must be 0 (material finer than sizes_m[0] would not "
                        "be simulated; give the table over the simulated sizes)",
                        p.front()));
    if (p.back() != 1)
        return problem(
            i, "passing_fractions",
            fmt::format("ends at {}: the last must be 1 (the top size passes everything)", p.back()));
    return std::nullopt;
}

} // namespace

double ChargeClass::particle_mass_kg() const {
    return density_kg_m3 * kPi * diameter_m * diameter_m * diameter_m / 6;
}

std::string ChargeProblem::text() const {
    const std::string where = component ? fmt::format("operating.charge[{}].", *component) : "operating.";
    return fmt::format("key '{}{}': {}", where, key, message);
}

std::optional<ChargeProblem> charge_component_problem(const ChargeComponentSpec& c, std::size_t i) {
    if (c.material.empty()) return problem(i, "material", "missing: a name from [[materials]]");
    if (!(c.density_kg_m3 > 0))
        return problem(i, "material", fmt::format("'{}' has no positive density", c.material));
    if (auto p = classes_problem(c, i)) return p;
    if (c.volume_fraction_of_mill < 0 || c.volume_fraction_of_mill >= 1)
        return problem(i, "volume_fraction_of_mill",
                       fmt::format("{} is not in (0, 1)", c.volume_fraction_of_mill));
    if (c.mass_fraction < 0 || c.mass_fraction > 1)
        return problem(i, "mass_fraction", fmt::format("{} is not in (0, 1]", c.mass_fraction));
    if (c.volume_fraction_of_mill > 0 && c.mass_fraction > 0)
        return problem(i, "mass_fraction", "give either volume_fraction_of_mill or mass_fraction, not both");
    return std::nullopt;
}

std::optional<ChargeProblem> charge_shares_problem(const OperatingSpec& op) {
    const auto& ch = op.charge;
    std::optional<std::size_t> rest, by_volume, by_mass;
    double vf_sum = 0, mf_sum = 0;
    for (std::size_t i = 0; i < ch.size(); ++i) {
        if (ch[i].volume_fraction_of_mill > 0)
            by_volume = by_volume.value_or(i), vf_sum += ch[i].volume_fraction_of_mill;
        else if (ch[i].mass_fraction > 0)
            by_mass = by_mass.value_or(i), mf_sum += ch[i].mass_fraction;
        else if (rest)
            return problem(
                i, "mass_fraction",
                fmt::format("operating.charge[{}] and [{}] both give no share of the load; only one "
                            "component may take the rest: give the others volume_fraction_of_mill "
                            "or mass_fraction",
                            *rest, i));
        else
            rest = i;
    }
    if (by_volume && by_mass)
        // reported at the later of the two entries, with the key it gives
        return problem(
            std::max(*by_volume, *by_mass),
            *by_mass > *by_volume ? "mass_fraction" : "volume_fraction_of_mill",
            fmt::format("operating.charge[{}] gives volume_fraction_of_mill and [{}] mass_fraction: "
                        "share the load by one of them",
                        *by_volume, *by_mass));
    if (by_mass) {
        if (rest && mf_sum >= 1)
            return problem(
                *by_mass, "mass_fraction",
                fmt::format("the mass fractions add up to {}: nothing is left for operating.charge[{}]",
                            mf_sum, *rest));
        if (!rest && std::abs(mf_sum - 1) > kSumTolerance)
            return problem(*by_mass, "mass_fraction",
                           fmt::format("the mass fractions add up to {}, not 1", mf_sum));
    }
    if (by_volume) {
        if (op.charge_mass_kg > 0 && !rest)
            return ChargeProblem{
                std::nullopt, "charge_mass_kg",
                "fixes the total mass, while every [[operating.charge]] entry fixes its own by "
                "volume_fraction_of_mill: leave one entry without a share to take the rest"};
        if (op.charge_mass_kg == 0 && rest && !(vf_sum < op.fill_frac))
            return ChargeProblem{std::nullopt, "fill_frac",
                                 fmt::format("{} leaves nothing for operating.charge[{}]: the other entries' "
                                             "volume_fraction_of_mill add up to {}",
                                             op.fill_frac, *rest, vf_sum)};
        if (op.charge_mass_kg == 0 && !rest && std::abs(vf_sum - op.fill_frac) > 1e-9)
            return ChargeProblem{
                std::nullopt, "fill_frac",
                fmt::format("is {} but the entries' volume_fraction_of_mill add up to {}: set "
                            "fill_frac to their sum, or leave one entry without a share to "
                            "fill the rest",
                            op.fill_frac, vf_sum)};
    }
    return std::nullopt;
}

std::vector<std::pair<double, double>> component_classes(const ChargeComponentSpec& c, std::size_t i) {
    if (auto p = classes_problem(c, i)) throw Error(p->text());
    std::vector<std::pair<double, double>> out;
    if (!c.diameters_m.empty()) {
        const std::size_t n = c.diameters_m.size();
        for (std::size_t k = 0; k < n; ++k) {
            const double d = c.diameters_m[k];
            // a number fraction weighs as nu d^3 (one material: one density)
            const double w = !c.mass_fractions.empty()     ? c.mass_fractions[k]
                             : !c.number_fractions.empty() ? c.number_fractions[k] * d * d * d
                                                           : 1.0;
            out.emplace_back(d, w);
        }
    } else {
        for (std::size_t k = 1; k < c.sizes_m.size(); ++k)
            out.emplace_back(std::sqrt(c.sizes_m[k - 1] * c.sizes_m[k]),
                             c.passing_fractions[k] - c.passing_fractions[k - 1]);
    }
    std::erase_if(out, [](const auto& cl) { return !(cl.second > 0); });
    double sum = 0;
    for (const auto& cl : out)
        sum += cl.second;
    if (!(sum > 0))
        throw Error(fmt::format("key 'operating.charge[{}]': every class has a zero fraction", i));
    for (auto& cl : out)
        cl.second /= sum;
    return out;
}

std::vector<double> component_masses_kg(const OperatingSpec& op, double internal_volume_m3) {
    const auto& ch = op.charge;
    for (std::size_t i = 0; i < ch.size(); ++i)
        if (auto p = charge_component_problem(ch[i], i)) throw Error(p->text());
    if (auto p = charge_shares_problem(op)) throw Error(p->text());
    if (!(internal_volume_m3 > 0))
        throw Error(fmt::format("charge: internal volume {} m3", internal_volume_m3));
    if (!(op.bulk_porosity >= 0 && op.bulk_porosity < 1))
        throw Error(fmt::format("key 'operating.bulk_porosity': {} is not in [0, 1)", op.bulk_porosity));
    if (!(op.mass_scale > 0))
        throw Error(fmt::format("key 'operating.mass_scale': {} must be > 0", op.mass_scale));
    const double solid_per_fill = internal_volume_m3 * (1 - op.bulk_porosity); // m3 of solid per unit fill
    std::vector<double> mass(ch.size(), 0);
    std::optional<std::size_t> rest;
    double fixed = 0, vf_sum = 0, mf_sum = 0, inv_density_mf = 0;
    bool by_volume = false;
    for (std::size_t i = 0; i < ch.size(); ++i) {
        const ChargeComponentSpec& c = ch[i];
        if (c.volume_fraction_of_mill > 0) {
            by_volume = true;
            vf_sum += c.volume_fraction_of_mill;
            mass[i] = c.volume_fraction_of_mill * solid_per_fill * c.density_kg_m3;
            fixed += mass[i];
        } else if (c.mass_fraction > 0) {
            mf_sum += c.mass_fraction;
            inv_density_mf += c.mass_fraction / c.density_kg_m3;
        } else {
            rest = i;
        }
    }
    if (by_volume) {
        if (rest)
            mass[*rest] = op.charge_mass_kg > 0
                              ? op.charge_mass_kg - fixed
                              : (op.fill_frac - vf_sum) * solid_per_fill * ch[*rest].density_kg_m3;
        if (rest && !(mass[*rest] > 0))
            throw Error(
                fmt::format("key 'operating.charge_mass_kg': {} kg is less than the {:.6g} kg that the "
                            "entries with volume_fraction_of_mill take: nothing is left for "
                            "operating.charge[{}]",
                            op.charge_mass_kg, fixed, *rest));
    } else {
        // shares by mass (or one component taking it all): the total fills
        // the bulk's solid volume, each component at its own density
        const double rest_f = rest ? 1 - mf_sum : 0;
        const double norm_f = rest ? 1.0 : mf_sum;
        if (rest) inv_density_mf += rest_f / ch[*rest].density_kg_m3;
        const double total = op.charge_mass_kg > 0
                                 ? op.charge_mass_kg
                                 : op.fill_frac * solid_per_fill / (inv_density_mf / norm_f);
        for (std::size_t i = 0; i < ch.size(); ++i)
            mass[i] = total * (rest && i == *rest ? rest_f : ch[i].mass_fraction) / norm_f;
    }
    for (double& m : mass)
        m *= op.mass_scale;
    return mass;
}

std::vector<ChargeClass> resolve_charge(const OperatingSpec& op, double internal_volume_m3) {
    if (op.charge.empty()) throw Error("charge: no [[operating.charge]] entries");
    const std::vector<double> mass = component_masses_kg(op, internal_volume_m3);
    std::vector<ChargeClass> out;
    long long total = 0;
    for (std::size_t i = 0; i < op.charge.size(); ++i) {
        const ChargeComponentSpec& c = op.charge[i];
        for (const auto& [d, f] : component_classes(c, i)) {
            ChargeClass cl{c.material, d, c.density_kg_m3, mass[i] * f, 0, static_cast<int>(i)};
            const double n = std::round(cl.requested_mass_kg / cl.particle_mass_kg());
            if (n > 1e8)
                throw Error(fmt::format("key 'operating.charge[{}]': {} particles of {} mm is too many", i, n,
                                        d * 1e3));
            cl.count = static_cast<int>(n);
            total += cl.count;
            out.push_back(cl);
        }
    }
    if (total == 0) throw Error("key 'operating.charge': the load is less than one particle of any class");
    if (total > 100'000'000)
        throw Error(fmt::format("key 'operating.charge': {} particles is too many", total));
    return out;
}

double mass_mean_diameter_m(const std::vector<ChargeClass>& classes) {
    double m = 0, md = 0;
    for (const auto& c : classes)
        m += c.mass_kg(), md += c.mass_kg() * c.diameter_m;
    return m > 0 ? md / m : 0;
}

} // namespace ms::mill
