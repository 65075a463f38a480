#pragma once
// A polydisperse charge ([[operating.charge]]) as classes of equal spheres:
// how each component splits into size classes, how the load is shared among
// the components, and how many particles each class gets. The model is in
// docs/charge.md.
#include <optional>
#include <string>
#include <vector>

#include "mill/mill_spec.hpp"

namespace ms::mill {

/// Equal spheres of one material and one size, with the mass the charge asks
/// for and the whole number of particles closest to it.
struct ChargeClass {
    std::string material;
    double diameter_m = 0;
    double density_kg_m3 = 0;
    double requested_mass_kg = 0;
    int count = 0;     // round(requested_mass_kg / particle_mass_kg())
    int component = 0; // index in OperatingSpec::charge (0 for the SetupD100 route)

    double particle_mass_kg() const;
    double mass_kg() const { return count * particle_mass_kg(); } // what is loaded
};

/// Something wrong in the charge description: the key (relative to its
/// [[operating.charge]] entry, or to [operating] when `component` is empty)
/// and what is wrong with it.
struct ChargeProblem {
    std::optional<std::size_t> component;
    std::string key;
    std::string message;
    /// "operating.charge[1].mass_fractions: ..." for messages without a file.
    std::string text() const;
};

/// The first problem with one component's classes or its share keys, or none.
std::optional<ChargeProblem> charge_component_problem(const ChargeComponentSpec& c, std::size_t index);

/// The first problem with how the components share the load (which of them
/// give volume_fraction_of_mill, mass_fraction or no share), or none.
std::optional<ChargeProblem> charge_shares_problem(const OperatingSpec& op);

/// A component's size classes: (diameter, mass fraction) with the fractions
/// normalised to 1 and classes of zero fraction dropped. A size distribution
/// table gives one class per interval of non-zero mass, at the geometric mean
/// of its bounds. Throws ms::Error (naming the key) on a bad description.
std::vector<std::pair<double, double>> component_classes(const ChargeComponentSpec& c, std::size_t index);

/// The mass of each component, in the order of op.charge: shares from
/// volume_fraction_of_mill (bulk volume, porosity op.bulk_porosity) or
/// mass_fraction of the total, one component without a share taking the
/// rest; the total is op.fill_frac of the internal volume as a bulk, or
/// op.charge_mass_kg when that is > 0; times op.mass_scale. Throws ms::Error
/// naming the keys when the shares do not add up.
std::vector<double> component_masses_kg(const OperatingSpec& op, double internal_volume_m3);

/// Every class of the charge, component by component, each class with its
/// count. Throws ms::Error naming the keys on a bad charge, and when no class
/// holds a whole particle.
std::vector<ChargeClass> resolve_charge(const OperatingSpec& op, double internal_volume_m3);

/// Mass-weighted mean diameter of the loaded classes (the front view's cell).
double mass_mean_diameter_m(const std::vector<ChargeClass>& classes);

} // namespace ms::mill
