#pragma once
// Broken shared-memory port files of Fast DDS 2.9.1 (docs/FASTDDS_NOTES.md, "A port file
// left half-created").
//
// Each listening SHM port is a file `fastrtps_port<N>` in /dev/shm, N the RTPS port (7400 +
// 250·domain + offset). Debian builds Fast DDS 2.9.1 against Boost 1.74, whose
// managed_open_or_create_impl keeps a 4-byte state at the start of the file (0
// uninitialised, 1 initialising, 2 initialised, 3 corrupted) and, opening an existing file,
// spins with no time-out while the file is empty or not yet initialised. A process killed
// between creating such a file and initialising it (microseconds, while regenerating its
// port) thus leaves a file that makes every later participant of the domain that opens the
// port hang forever in create_participant. `fastdds shm clean` does not see it (it looks at
// the `_el` lock files only).
//
// clear_broken_shm_ports() runs before a participant is created: for every port file of the
// domain that is empty or in state 0, 1 or 3, it watches the file for `settle`; a live
// creator finishes in microseconds, so a file still broken after that is removed (only the
// port file; its lock and mutex files are Fast DDS's own to recover).

#include <chrono>
#include <string>
#include <vector>

namespace shipauto::dds {

struct BrokenPort {
  std::string path;
  std::string state;  // "empty", "uninitialised", "initialising", "corrupted"
  bool removed = false;
  std::string error;  // why it could not be removed
};

// The domain's RTPS ports: [7400 + 250·domain, 7400 + 250·domain + 249].
bool is_domain_port(unsigned port, int domain_id);

// The port files of `domain_id` in `directory` found broken and still broken after
// `settle`, removed. Files that turn initialised while watched are left alone. Never throws.
std::vector<BrokenPort> clear_broken_shm_ports(int domain_id, const std::string& directory = "/dev/shm",
                                               std::chrono::milliseconds settle = std::chrono::milliseconds(2000));

// What a dead process left in the shared-memory directory that this participant would trip on
// (docs/FASTDDS_NOTES.md, "A restarted reader and the port the others regenerated").
//
// A reader holds an exclusive lock on `fastrtps_port<N>_el` (flock) for as long as it listens
// on port N, and each segment `fastrtps_<16 hex digits>` has a lock `_el` its owner holds. When a
// reader stops answering (SIGSTOP, a hung host), the writers of its port mark the port "not
// ok" and regenerate it: they unlink the file and create a new one, which they keep writing to.
// A new reader on port N (the process restarted after the watchdog kill) finds the lock file
// unheld, takes the port for a zombie, unlinks the writers' file and creates its own; the
// writers' file has no listener and never fails again, so they never regenerate it and
// nothing they send reaches the new reader. `fastdds shm clean` does the same unlinking.
//
// release_dead_shm_locks() runs before a participant is created and looks at every lock file
// no process holds (older than `min_age`, so a lock being created this instant is left alone):
// - a port of the domain born after its lock (the writers regenerated it): only the lock file
//   is removed; Fast DDS then opens the writers' port instead of replacing it;
// - a port of the domain its dead reader created: removed with its lock, as `fastdds shm
//   clean` would (Fast DDS would replace it anyway);
// - a segment (any domain: its name has none): removed with its lock, its owner is dead.
// Each removal happens while this process holds the lock, so a live owner can never lose its
// files. Another user's files (unless this process is root) and port mutexes
// (`sem.fastrtps_port<N>_mutex`) are left alone. Never throws.
struct ShmCleanup {
  std::vector<unsigned> released_ports;       // writers' regenerated ports: the dead reader's lock removed
  std::vector<unsigned> removed_ports;        // dead readers' own ports removed with their locks
  std::vector<std::string> removed_segments;  // dead segments removed (file names)
  std::vector<std::string> errors;            // what could not be removed, and why
};
ShmCleanup release_dead_shm_locks(int domain_id, const std::string& directory = "/dev/shm",
                                  std::chrono::milliseconds min_age = std::chrono::milliseconds(500));

}  // namespace shipauto::dds
