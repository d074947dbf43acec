#pragma once
/// @file Real-time scheduling of the calling thread and locked memory, when the system permits.

#include <string>

namespace loadcomp::drivers {

struct RealtimeStatus {
  bool requested = false;     ///< a priority was asked for
  bool fifo = false;          ///< the thread runs SCHED_FIFO at `priority`
  int priority = 0;
  std::string fifo_error;     ///< why SCHED_FIFO was refused (strerror)
  bool locked = false;        ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  std::string lock_error;

  /// "SCHED_FIFO priority 80, memory locked" or what was refused and why.
  std::string describe() const;
};

/// Puts the calling thread under SCHED_FIFO at priority (1…99) and locks the process's memory;
/// priority 0 does neither. Threads started afterwards inherit the policy: start the others
/// first.
RealtimeStatus make_realtime(int priority);

}  // namespace loadcomp::drivers
