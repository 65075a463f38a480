#pragma once
// Pulse separation result -> average pulse and random part (paper §4.1-4.2).
// Used unchanged for virtual sensors and for measured (instrumented-lifter)
// signals, so both are processed by one code path.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace ms::analysis {

inline constexpr double kTwoPi = 6.283185307179586;

/// Uniform grid over one revolution; bin j is centred on j * bin_rad and
/// covers [centre - bin/2, centre + bin/2).
struct AngularGrid {
    double bin_rad = 0;
    std::size_t n = 0;
    double centre_rad(std::size_t j) const { return static_cast<double>(j) * bin_rad; }
    std::vector<double> centres_deg() const;
};
/// ms::Error unless 360 / bin_deg is a whole number of bins (>= 8).
AngularGrid make_grid(double bin_deg);

/// One sampled signal and the unwrapped, non-decreasing angle of the face it
/// was measured on, at the same instants: face angle = angle_rad[i] + offset
/// (the offset lets all faces of all sensors share one drum-angle series).
struct Channel {
    std::span<const double> angle_rad;
    std::span<const double> value;
    double angle_offset_rad = 0;
    double angle(std::size_t i) const { return angle_rad[i] + angle_offset_rad; }
};

/// One pulse: the revolution of `channel` whose face angle runs from
/// start_rad to start_rad + 2 pi.
struct PulseSource {
    Channel channel;
    double start_rad = 0;
    std::string label; // e.g. "vs2_p3"
};

struct PulseAverage {
    std::vector<double> mean;                // average pulse on the grid
    std::vector<double> random_rms;          // RMS of (signal - mean) per bin
    std::vector<std::vector<double>> pulses; // accepted pulses on the grid
    std::vector<std::string> labels;         // label of each accepted pulse
    std::vector<std::string> rejected;       // "label: reason" for each pulse left out
};

/// Each pulse is put on the grid as the bin mean of the piecewise-linear
/// interpolant through its finite samples (impulse preserving, second-order
/// accurate for samples sparser or denser than the bins). A pulse with a hole
/// wider than max_gap_rad (time gap, NaN run) is rejected with its reason,
/// never interpolated across. The random part is evaluated per sample:
/// value - mean(angle), its RMS pooled per bin over all pulses.
PulseAverage average_pulses(const std::vector<PulseSource>& sources, const AngularGrid& grid,
                            double max_gap_rad);

/// Linear interpolation of a grid function, periodic in 2 pi.
double interpolate_periodic(const std::vector<double>& on_grid, const AngularGrid& grid, double angle_rad);

/// Largest hole a pulse may have: 3 bins or 4 typical sample spacings.
double default_max_gap_rad(std::span<const double> angle_rad, const AngularGrid& grid);

/// Wrap an angle into [0, 2 pi).
double wrap_2pi(double a);

} // namespace ms::analysis
