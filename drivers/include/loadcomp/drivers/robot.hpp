#pragma once
/// @file The robot as the cell runner sees it: a position-controlled arm that reports its actual
/// flange pose once per interpolation cycle and takes one flange reference in answer. A robot
/// protocol (KUKA RSI, ABB EGM) implements it; nothing protocol-specific crosses it.

#include <cstdint>
#include <string>

#include "loadcomp/control/pipeline.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"

namespace loadcomp::drivers {

/// What the robot reported at the start of one of its cycles.
struct RobotCycle {
  std::uint64_t sequence = 0;  ///< cycles read since start, 1 for the first
  double t = 0.0;              ///< s, the robot's own clock since its first cycle (pose.t = t)
  double t_received = 0.0;     ///< s, host monotonic clock: kernel receipt of the datagram
  /// The actual flange pose in the robot base frame (feedback, never the setpoint).
  estimation::FlangePoseSample pose;
  /// The robot's own programmed motion under the corrections (KUKA: RSol, when the robot sends
  /// it), valid when has_program; the pipeline then tracks and re-anchors relative to it.
  bool has_program = false;
  control::ProgramMotion program;
  std::int64_t late_replies = -1;  ///< the robot's own count of late replies; −1 if not reported
  std::uint32_t skipped = 0;       ///< robot cycles between this one and the previous one read
  /// The robot follows the replies now. False while it cannot (ABB: motors off, RAPID stopped or
  /// EGM not running): the driver then answers with the robot's own pose, whatever is asked.
  bool follows = true;
  const char* why_not = "";  ///< when !follows: the robot's states, for the user
};

enum class RobotRead {
  kNone,     ///< nothing pending
  kCycle,    ///< a new cycle: answer it with reply() before the robot's next cycle
  kIgnored,  ///< a datagram that is not a new cycle (malformed, stale, another sender): counted
};

struct RobotStats {
  std::uint64_t cycles = 0;       ///< new cycles read
  std::uint64_t replies = 0;      ///< replies sent
  std::uint64_t malformed = 0;    ///< datagrams that did not parse or lacked the pose
  std::uint64_t stale = 0;        ///< datagrams whose cycle stamp was not newer
  std::uint64_t foreign = 0;      ///< datagrams from another sender than the robot
  std::uint64_t skipped = 0;      ///< robot cycles never read (lost, or two arrived at once)
  std::uint64_t clamped = 0;      ///< replies whose correction was clamped to its limit
  std::uint64_t send_errors = 0;  ///< replies the kernel refused
  std::uint64_t not_following = 0;  ///< cycles in which the robot did not follow (RobotCycle::follows)
  const char* last_error = "";    ///< why the last malformed datagram was refused
};

/// A robot paced by its own cycle: read() the cycle, compute, reply() before the next one.
/// read() and reply() are real-time safe: no allocation, no exceptions, no blocking.
class Robot {
 public:
  virtual ~Robot() = default;

  /// The socket to wait on for the robot's datagrams.
  virtual int fd() const noexcept = 0;
  /// Reads one pending datagram.
  virtual RobotRead read(RobotCycle& cycle) noexcept = 0;
  /// Answers the last cycle read: move the flange to base_flange_ref (base frame). nullptr
  /// holds: the robot stays at what loadcomp last commanded (the first cycle's pose if it never
  /// commanded anything). The driver clamps to its correction limits; returns false when there
  /// is no cycle to answer or the reply could not be sent.
  virtual bool reply(const Pose* base_flange_ref) noexcept = 0;
  /// From now on the replies ask the robot to leave external control (when the protocol and
  /// its configuration can; otherwise the robot stops when the replies stop).
  virtual void request_stop() noexcept = 0;
  /// True when request_stop() reaches the robot (KUKA: a stop tag is configured).
  virtual bool can_request_stop() const noexcept = 0;

  /// The flange pose the last reply commanded (after clamping), base frame.
  virtual const Pose& commanded() const noexcept = 0;
  /// True when the last reply's correction was clamped.
  virtual bool clamped() const noexcept = 0;
  /// The robot's nominal cycle, s.
  virtual double cycle_time() const noexcept = 0;
  virtual const RobotStats& stats() const noexcept = 0;
  /// "KUKA RSI, listening on 0.0.0.0:59152, absolute corrections" (not real-time safe).
  virtual std::string describe() const = 0;
};

}  // namespace loadcomp::drivers
