#pragma once
// Steady-state detection on whole revolutions of the drive: the mean ring
// torque of each revolution after the ramp is compared with the previous one;
// the load is steady once two consecutive means agree within a tolerance.
#include <vector>

namespace ms::sensors {

class SteadyStateDetector {
  public:
    /// tolerance: relative difference of consecutive revolution means;
    /// max_transient: revolutions after which the window starts anyway.
    /// Defaults: at least 2 revolutions of transient after the ramp, then two
    /// consecutive revolution means within 3 % (with 1 revolution, the
    /// reduced case started its window while its power still drifted by ~4 %).
    SteadyStateDetector(double tolerance = 0.03, int min_transient = 2, int max_transient = 6)
        : tol_(tolerance), min_(min_transient), max_(max_transient) {}
    /// Add the mean ring torque of one completed revolution. Returns true when
    /// the next revolution may start the analysis window.
    bool add_revolution(double mean_torque);
    bool forced() const { return forced_; }
    /// Revolution means before the first that may start the window.
    int min_transient() const { return min_; }
    const std::vector<double>& means() const { return means_; }
    /// forced flag, then the means (checkpoints).
    std::vector<double> state() const;
    void set_state(const std::vector<double>& s);

  private:
    double tol_;
    int min_, max_;
    bool forced_ = false;
    std::vector<double> means_;
};

} // namespace ms::sensors
