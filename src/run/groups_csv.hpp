#pragma once
// groups.csv of a generic run: per wall group the force and axial torque the
// particles exert, each row the mean over the steps since the previous row,
// one row every output.groups_csv_interval_s, held until committed.
#include <cstdint>
#include <vector>

#include "run/held_csv.hpp"
#include "run/observer.hpp"

namespace ms::run {

class GroupsCsv final : public Observer {
  public:
    GroupsCsv(double interval_s, double dt_s, std::size_t n_groups)
        : rows_(Trigger::sim_time(interval_s, dt_s)), sum_(4 * n_groups, 0.0) {}
    std::string name() const override { return "groups"; }
    void begin(RunContext& ctx) override;
    void after_step(RunContext& ctx) override;
    void commit(RunContext&) override { csv_.commit(); }
    std::string discard(RunContext&) override;
    void close(RunContext&) override { csv_.close(); }
    /// The last partial interval becomes a row.
    void finish(RunContext& ctx, nlohmann::json& summary) override;
    void save(std::ostream& o) const override;
    void restore(std::istream& i) override;

  private:
    void hold_row(double t_s);
    Trigger rows_;
    std::vector<double> sum_;
    std::uint64_t steps_ = 0;
    HeldCsv csv_;
    std::uint64_t restored_rows_ = 0;
    std::vector<double> row_;
};

} // namespace ms::run
