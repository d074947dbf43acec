#pragma once
/// @file ABB Externally Guided Motion (EGM), position guidance in Cartesian space: the Robot of
/// the cell runner. Commissioning: docs/abb_egm.md; controller-side files: drivers/abb/.

#include <array>
#include <cstdint>
#include <string>

#include "loadcomp/drivers/egm_protocol.hpp"
#include "loadcomp/drivers/robot.hpp"
#include "loadcomp/drivers/udp.hpp"
#include "loadcomp/io/drivers_config.hpp"

namespace loadcomp::drivers {

/// Listens on config.address:port for the controller's EgmRobot datagrams (bound at
/// construction, before EGMRunPose starts sending) and answers each with an EgmSensor.
///
/// Cycles: the first sender becomes the robot, datagrams from others are ignored. A cycle's
/// time is t = (tm − tm₀)·1 ms (header.tm, the controller's clock, wrapping at 2³²); a datagram
/// whose header.seqno is not after the last one is stale. The pose is feedBack.cartesian (the TCP
/// of EGMActPose's \Tool, measured, in the correction frame: p = pos/1000, q = (u0, u1, u2, u3)
/// normalised, brought to the previous cycle's hemisphere), never `planned`. A datagram without
/// header.seqno, header.tm, feedBack.cartesian.pos or .orient, or with a quaternion that is not
/// unit within 1 %, is malformed; so is one without feedBack.time, which EGM 1.1 (RobotWare
/// 6.07 and later) always sends and EGM 1.0, whose units differ, never does.
///
/// Following: the robot follows the replies only with motorState ON, rapidExecState RUNNING and
/// mciState RUNNING (RobotCycle::follows). Until then, and whenever it stops, every reply is the
/// robot's measured pose (no motion is commanded), and the start pose P₀ = (p₀, R₀) and the hold
/// move with it; from the first following cycle on they stay.
///
/// Replies: planned.cartesian is the pose P = (p, R) to go to, clamped to
///   |p − p₀|ᵢ ≤ max_translationᵢ per base axis,  angle(R·R₀ᵀ) ≤ max_rotation
/// (the rotation scaled down about its own axis), in mm and with the quaternion in the
/// hemisphere of the previous reply (of the feedback for the first), so that EGM's filter never
/// sees a sign flip. A hold repeats the last pose commanded to the following robot (its measured
/// pose in the first cycle it follows). With speed_reference, speedRef is
/// the velocity of the commanded pose over the last cycle: ((p − p_prev)/T in mm/s,
/// rotation vector of R·R_prevᵀ / T in deg/s, base axes); zero on holds. header: seqno from 0,
/// tm the host's ms since construction, mtype CORRECTION. commanded() is P.
///
/// The controller takes the newest EgmSensor it has when it needs one; loadcomp answers every
/// EgmRobot. EGM has no stop message: can_request_stop() is false, and the controller's
/// \CommTimeout (error 41822, ERR_UDPUC_COMM) follows once the replies stop; the shipped RAPID
/// program catches it and ends with EGM_STOP_HOLD (drivers/abb/loadcomp_egm.mod).
class AbbEgmRobot final : public Robot {
 public:
  /// Binds the socket; throws std::runtime_error / std::invalid_argument naming the endpoint.
  explicit AbbEgmRobot(const io::AbbEgmConfig& config);

  int fd() const noexcept override { return socket_.fd(); }
  RobotRead read(RobotCycle& cycle) noexcept override;
  bool reply(const Pose* base_flange_ref) noexcept override;
  void request_stop() noexcept override {}
  bool can_request_stop() const noexcept override { return false; }

  const Pose& commanded() const noexcept override { return commanded_; }
  bool clamped() const noexcept override { return clamped_; }
  double cycle_time() const noexcept override { return config_.cycle(); }
  const RobotStats& stats() const noexcept override { return stats_; }
  std::string describe() const override;

  /// P₀ (valid once a cycle was read).
  const Pose& start_pose() const noexcept { return start_; }
  /// The last EgmRobot parsed.
  const egm::RobotMessage& last_message() const noexcept { return message_; }
  /// The last EgmSensor written (mm, quaternion, mm/s and deg/s: what the controller reads).
  const egm::SensorMessage& last_reply() const noexcept { return sent_; }
  Endpoint local() const noexcept { return socket_.local(); }

 private:
  /// Whether the robot follows; writes why not into why_not_.
  bool following(const egm::RobotMessage& m) noexcept;

  io::AbbEgmConfig config_;
  UdpSocket socket_;
  double t_created_ = 0.0;
  bool have_robot_ = false;
  Endpoint robot_;
  bool pending_ = false;   ///< a cycle was read and not answered yet
  bool follows_ = false;   ///< the robot follows (the cycle pending)
  bool followed_ = false;  ///< it followed once: P₀ is fixed
  std::uint32_t tm_first_ = 0, tm_last_ = 0, seqno_last_ = 0;
  std::uint64_t sequence_ = 0;
  egm::RobotMessage message_;
  Pose measured_;   ///< this cycle's feedback
  Pose start_;      ///< P₀
  Pose commanded_;  ///< P, last sent
  bool sent_once_ = false;
  bool commanded_followed_ = false;  ///< the last reply went to a following robot
  bool clamped_ = false;
  std::uint32_t seqno_out_ = 0;
  egm::SensorMessage sent_;
  RobotStats stats_;
  std::array<char, 160> why_not_{};
  std::array<std::uint8_t, egm::kMaxDatagramSize + 1> buffer_{};
  std::array<std::uint8_t, egm::kMaxSensorMessageSize> reply_{};
};

}  // namespace loadcomp::drivers
