#pragma once
// The state the mill run loop carries from step to step besides the World:
// virtual sensors, revolution bookkeeping, steady-state detection, window
// sums and the front view. Exactly what a checkpoint has to hold.
#include <cstdint>
#include <string>

#include "dem/world.hpp"
#include "io/case_spec.hpp"
#include "sensors/front_view.hpp"
#include "sensors/mill_checkpoint.hpp"
#include "sensors/mill_output.hpp"
#include "sensors/mill_scene.hpp"
#include "sensors/steady_state.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::sensors {

struct MillLoop {
    MillLoop(const MillScene& scene, const io::MillCaseSpec& mill, dem::World& world);

    const MillScene& sc;
    const io::MillCaseSpec& m;
    dem::World& w;
    SignalRecorder rec;
    SteadyStateDetector detector;
    FrontViewGrid front;
    WindowSums win;
    MillLoopState st; // scalars; the objects above keep their own state
    int revs;         // revolutions in the window
    bool done = false;

    /// Continue from a checkpoint's state.
    void restore(MillLoopState s);
    /// The state to checkpoint, with the committed signal row count.
    MillLoopState snapshot(std::uint64_t signal_rows) const;
    /// Revolution bookkeeping after one World::step() (the sensors have
    /// already read it); returns a log line when the window starts.
    std::string after_step();
    /// Simulated time the run is expected to end at (progress display).
    double end_estimate_s() const;
};

} // namespace ms::sensors
