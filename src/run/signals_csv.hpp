#pragma once
// signals.csv of a mill run: the virtual sensors' samples (sensors/
// virtual_sensors.hpp), one row per sample interval, held until committed.
#include <cstdint>

#include "run/held_csv.hpp"
#include "run/observer.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::run {

class SignalsCsv final : public Observer {
  public:
    SignalsCsv(sensors::SensorLayout layout, double interval_s, const dem::Kinematics& mill_motion);
    std::string name() const override { return "signals"; }
    void begin(RunContext& ctx) override;
    /// Throws RunFailure when a sample is not finite.
    void after_step(RunContext& ctx) override;
    void commit(RunContext&) override { csv_.commit(); }
    std::string discard(RunContext&) override;
    void close(RunContext&) override { csv_.close(); }
    void finish(RunContext&, nlohmann::json& summary) override;
    void report(nlohmann::json& summary) const override;
    void save(std::ostream& o) const override;
    void restore(std::istream& i) override;
    const sensors::SignalRecorder& recorder() const { return rec_; }

  private:
    sensors::SignalRecorder rec_;
    HeldCsv csv_;
    std::uint64_t restored_rows_ = 0;
    std::vector<double> row_;
};

} // namespace ms::run
