#pragma once
// The one checkpoint container of every run (RUN_DIR/checkpoint.bin):
//   a text header (format, kind of scene, millsense version, physics digest,
//   case fingerprint, time, step, wall time, section names, end_header),
//   the World's exact binary state (particles, contact histories, lists,
//   energy counters, triangle force sums),
//   one section per observer (name, size, bytes: its save()),
//   a trailer that says the file is complete.
// It holds everything to continue bit for bit, so it is refused when any of
// version, physics digest, case or scene kind differs, and when an observer's
// section is missing or left unread. `head -12 checkpoint.bin` says what it is.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/world.hpp"
#include "io/case_spec.hpp"
#include "run/observer.hpp"

namespace ms::run {

inline constexpr const char* kCheckpointFormat = "millsense-checkpoint 2";

std::string checkpoint_path(const std::string& run_dir);

/// FNV-1a 64 of the resolved case without its source line: identifies the
/// case a checkpoint belongs to, whichever file it was read from.
std::uint64_t case_fingerprint(const io::CaseSpec& c);

struct CheckpointIdentity {
    std::string kind;          // Scene::kind()
    std::uint64_t case_fp = 0; // case_fingerprint()
    double wall_s = 0;         // wall-clock seconds of every sitting up to this state
};

/// Write run_dir/checkpoint.bin atomically (temporary name, fsync, rename):
/// a kill at any moment leaves the previous checkpoint or the new one.
void write_checkpoint(const std::string& run_dir, const CheckpointIdentity& id, const dem::World& w,
                      const std::vector<Observer*>& observers);

/// Read run_dir/checkpoint.bin into w (set up from the same case, not yet
/// stepped) and the observers; returns the wall time of the earlier sittings.
/// Throws ms::Error saying what to do when the file is absent, truncated, of
/// an older format, another version, physics, case or kind of scene.
double read_checkpoint(const std::string& run_dir, const CheckpointIdentity& expect, dem::World& w,
                       const std::vector<Observer*>& observers);

/// Only the World of run_dir/checkpoint.bin (`bench`): the header is checked
/// as by read_checkpoint, the observers' sections are not read. any_physics:
/// a state of another build is accepted, stepped by another engine or for a
/// case another build resolved with other keys (`bench --from` times two
/// builds on the very same state; nothing is continued as a run); the World's
/// own consistency checks still apply.
void read_checkpoint_world(const std::string& run_dir, const CheckpointIdentity& expect, dem::World& w,
                           bool any_physics = false);

/// The wall-clock seconds in run_dir/checkpoint.bin's header (all sittings so
/// far); 0 when there is no readable checkpoint. For estimates only: nothing
/// is validated.
double checkpoint_wall_s(const std::string& run_dir);

} // namespace ms::run
