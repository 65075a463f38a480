#pragma once
// Checkpoints of a mill run (RUN_DIR/checkpoint.bin). A checkpoint holds
// everything the run loop needs to continue bit for bit: the World's exact
// binary state (particles, contact histories, lists, energy counters,
// triangle force sums), the partial sample interval of the virtual sensors,
// the loop state (revolution boundary and torque integral, steady-state
// means, window flags and sums, front-view sums) and the number of rows of
// signals.csv it belongs to. A text header names the format, the millsense
// version and the case fingerprint: anything else is refused.
#include <cstdint>
#include <string>
#include <vector>

#include "common/version.hpp" // kMillsenseVersion, written into checkpoints
#include "dem/world.hpp"

namespace ms::sensors {

struct MillLoopState {
    double next_boundary_s = 0; // next whole-revolution boundary after the ramp
    double rev_torque_nms = 0;  // integral of the ring torque over the current revolution, N m s
    double rev_time_s = 0;      // time integrated into rev_torque_nms
    bool in_window = false;
    double window_start_s = 0, window_end_s = 0;
    std::uint64_t signal_rows = 0; // rows of signals.csv written when the state was taken
    // state() of SignalRecorder, SteadyStateDetector, WindowSums, FrontViewGrid
    std::vector<double> recorder, detector, window, front;
    // wall-clock seconds the run has taken up to this state, over all sittings
    // (a header line: checkpoints without it read as 0)
    double wall_s = 0;
};

std::string checkpoint_path(const std::string& run_dir);

/// Write run_dir/checkpoint.bin atomically (temporary name, fsync, rename):
/// a kill at any moment leaves the previous checkpoint or the new one.
void write_mill_checkpoint(const std::string& run_dir, std::uint64_t case_fingerprint, const MillLoopState& s,
                           const dem::World& w);

/// Read run_dir/checkpoint.bin into w (set up from the same case) and return
/// the loop state. Throws ms::Error, saying what to do, when the file is
/// absent, truncated, of another format or version, or of another case.
/// The wall-clock seconds recorded in run_dir/checkpoint.bin's header (all
/// sittings so far); 0 when there is no readable checkpoint. For progress
/// estimates only: nothing is validated.
double checkpoint_wall_s(const std::string& run_dir);

MillLoopState read_mill_checkpoint(const std::string& run_dir, std::uint64_t case_fingerprint, dem::World& w);

} // namespace ms::sensors
