#pragma once
// Small statistics shared by the analysis steps.
#include <algorithm>
#include <vector>

namespace ms::analysis {

/// Median (the upper one of an even count: element n/2 of the sorted values);
/// 0 for no values. Takes a copy: nth_element reorders it.
inline double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

} // namespace ms::analysis
