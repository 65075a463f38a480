#pragma once
// Time-averaged front view of the load (x-y plane): solid fraction and mean
// velocity per cell, the field the load-shape angles (toe, shoulder, impact)
// are read from, and the data behind the particle-disposition figures.
#include <string>
#include <vector>

#include "dem/particles.hpp"

namespace ms::sensors {

class FrontViewGrid {
  public:
    FrontViewGrid(double half_width_m, double cell_m, double length_m);
    void add(const dem::Particles& p);
    /// CSV: x_m,y_m,occupancy,vx_m_s,vy_m_s,speed_m_s (cell centres, every cell).
    std::string to_csv() const;
    std::size_t samples() const { return samples_; }
    /// The sums, exactly (checkpoints): samples, then the five per-cell arrays.
    std::vector<double> state() const;
    void set_state(const std::vector<double>& s);

  private:
    double lo_, cell_, length_;
    int n_;
    std::size_t samples_ = 0;
    std::vector<double> vol_, vx_, vy_, sp_, cnt_;
};

} // namespace ms::sensors
