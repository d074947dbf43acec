#pragma once
/// @file KUKA RobotSensorInterface (Ethernet RSI, Cartesian POSCORR): the Robot of the cell
/// runner. Commissioning: docs/kuka_rsi.md; controller-side files: drivers/kuka/.

#include <array>
#include <cstdint>
#include <string>

#include "loadcomp/drivers/kuka_frames.hpp"
#include "loadcomp/drivers/robot.hpp"
#include "loadcomp/drivers/rsi_protocol.hpp"
#include "loadcomp/drivers/udp.hpp"
#include "loadcomp/io/drivers_config.hpp"

namespace loadcomp::drivers {

/// Listens on config.address:port for the robot's <Rob> datagrams (the socket is bound at
/// construction: it must exist before the robot's RSI_ON) and answers each with a <Sen>.
///
/// Cycles: the first sender becomes the robot; datagrams from others are ignored. A cycle's time
/// is t = (IPOC − IPOC₀)·1 ms, the robot's clock; a datagram whose IPOC is not above the last
/// one is stale and ignored; the IPOC is echoed with its received text. The pose is RIst (the
/// actual TCP in the base frame, the frames of the active $TOOL and $BASE): loadcomp's "flange"
/// is the robot's TCP frame. A datagram without RIst is malformed.
///
/// Corrections, in the frame given to RSI_ON (#BASE): with P₀ = (p₀, R₀) the pose of the first
/// cycle (the robot at rest at RSI_ON) and P = (p, R) the pose to command,
///   total correction  X Y Z = p − p₀ (mm),  A B C = math::zyx_angles(R·R₀ᵀ) (deg),
/// each component clamped to ±max_correction and written with `precision` decimals. Absolute
/// mode sends the total; relative mode sends the step from the total sent so far (translation
/// difference, rotation math::zyx_angles(R_total·R_sentᵀ)), rounded, and accumulates what was sent so
/// that rounding never drifts. The robot is assumed to apply a correction as
/// p = p₀ + X, R = R(A, B, C)·R₀ (rotation about the TCP, in base axes): check it at
/// commissioning (docs/kuka_rsi.md). commanded() is P₀ composed with the total sent.
///
/// Programmed motion: a KRL motion under the corrections moves the robot to p = p_sol + X,
/// R = R(A, B, C)·R_sol. When the robot sends RSol (its programmed TCP pose, without the
/// corrections), each cycle carries it with the first RSol as the start (RobotCycle::program,
/// control::ProgramMotion), so that the pipeline does not take that motion for a tracking
/// error, nor move a held reference onto it.
///
/// Late replies: the driver never repeats a reply and cannot know which ones the robot counted
/// late, except through <Delay> (reported in RobotCycle::late_replies). In absolute mode HOLDON=1
/// must be set in the RECEIVE list (a late reply then repeats the previous correction instead of
/// resetting it to zero, a jump back to P₀); in relative mode HOLDON=0 (a repeated step would
/// move the robot once more).
class KukaRsiRobot final : public Robot {
 public:
  /// Binds the socket; throws std::runtime_error / std::invalid_argument naming the endpoint.
  explicit KukaRsiRobot(const io::KukaRsiConfig& config);

  int fd() const noexcept override { return socket_.fd(); }
  RobotRead read(RobotCycle& cycle) noexcept override;
  bool reply(const Pose* base_flange_ref) noexcept override;
  void request_stop() noexcept override { stop_ = true; }
  bool can_request_stop() const noexcept override { return !config_.stop_tag.empty(); }

  const Pose& commanded() const noexcept override { return commanded_; }
  bool clamped() const noexcept override { return clamped_; }
  double cycle_time() const noexcept override { return config_.cycle; }
  const RobotStats& stats() const noexcept override { return stats_; }
  std::string describe() const override;

  /// The pose of the first cycle, P₀ (valid once a cycle was read).
  const Pose& start_pose() const noexcept { return start_; }
  /// The last correction written (mm, deg: what the robot reads).
  const rsi::Cartesian& last_correction() const noexcept { return sent_; }
  Endpoint local() const noexcept { return socket_.local(); }

 private:
  io::KukaRsiConfig config_;
  rsi::SenFormat format_;
  UdpSocket socket_;
  bool have_robot_ = false;
  Endpoint robot_;
  bool pending_ = false;  ///< a cycle was read and not answered yet
  std::uint64_t ipoc_first_ = 0, ipoc_last_ = 0;
  std::uint64_t sequence_ = 0;
  rsi::RobotMessage message_;
  Pose start_;
  bool have_program_ = false;  ///< RSol seen
  Pose program_start_;         ///< the first RSol
  Pose commanded_;
  /// Total correction sent so far, as the robot applies it: translation (m) and rotation.
  Eigen::Vector3d total_p_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond total_q_ = Eigen::Quaterniond::Identity();
  rsi::Cartesian sent_{};
  bool clamped_ = false;
  bool stop_ = false;
  RobotStats stats_;
  std::array<std::uint8_t, rsi::kMaxDatagramSize + 1> buffer_{};
  std::array<char, 512> reply_{};
};

}  // namespace loadcomp::drivers
