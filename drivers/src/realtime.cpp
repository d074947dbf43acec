#include "loadcomp/drivers/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace loadcomp::drivers {

std::string RealtimeStatus::describe() const {
  if (!requested) return "normal scheduling (no real-time priority requested)";
  std::string s = fifo ? "SCHED_FIFO priority " + std::to_string(priority)
                       : "normal scheduling (SCHED_FIFO refused: " + fifo_error +
                             "; grant CAP_SYS_NICE or an rtprio limit)";
  s += locked ? ", memory locked" : ", memory not locked (mlockall: " + lock_error + ")";
  return s;
}

RealtimeStatus make_realtime(int priority) {
  RealtimeStatus status;
  if (priority <= 0) return status;
  status.requested = true;
  status.priority = priority;
  sched_param param{};
  param.sched_priority = priority;
  const int error = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
  status.fifo = error == 0;
  if (!status.fifo) status.fifo_error = std::strerror(error);
  status.locked = ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!status.locked) status.lock_error = std::strerror(errno);
  return status;
}

}  // namespace loadcomp::drivers
