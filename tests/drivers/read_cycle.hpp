#pragma once
/// @file Test helper: waits up to 1 s for a robot driver's next datagram.

#include <array>

#include "loadcomp/drivers/robot.hpp"
#include "loadcomp/drivers/udp.hpp"

namespace loadcomp::drivers::test_support {

/// Reads one pending datagram of `robot` (waits up to 1 s); kNone when none came.
inline RobotRead read_cycle(Robot& robot, RobotCycle& cycle) {
  const double deadline = monotonic_now() + 1.0;
  while (monotonic_now() < deadline) {
    const std::array<int, 1> fds = {robot.fd()};
    wait_readable(fds, 0.01);
    const RobotRead r = robot.read(cycle);
    if (r != RobotRead::kNone) return r;
  }
  return RobotRead::kNone;
}

}  // namespace loadcomp::drivers::test_support
