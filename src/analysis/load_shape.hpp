#pragma once
// Load-shape angles (paper Fig. 1b) from the time-averaged front view:
// toe theta_T, shoulder theta_S and impact point phi_E. Definitions in
// docs/analysis.md ("Load-shape angles").
#include <string>
#include <vector>

#include "analysis/csv_table.hpp"

namespace ms::analysis {

struct LoadShapeOptions {
    double dense_fraction = 0.5;  // dense load: occupancy >= this x the 95th-percentile occupancy
    double impact_fraction = 0.1; // impact: inward flux >= this x its peak on the free shell
};

struct LoadShape {
    bool computed = false;
    double toe_deg = 0, shoulder_deg = 0, impact_deg = 0; // from +x, counter-clockwise, [0, 360)
    bool impact_is_toe = false; // no cataract reaches the free shell: impact taken at the toe
    double dense_threshold = 0; // occupancy threshold used
    double band_inner_m = 0, band_outer_m = 0, bin_deg = 0;
    std::vector<std::string> warnings;
};

/// `front_view` has columns x_m, y_m, occupancy, vx_m_s, vy_m_s on a regular
/// grid. Problems (no dense load, centrifuging, no velocity) come back as
/// warnings with computed = false or the affected angle explained.
LoadShape load_shape_from_front_view(const CsvTable& front_view, double radius_m, double lifter_height_m,
                                     double omega_rad_s, const LoadShapeOptions& opt = {});

} // namespace ms::analysis
