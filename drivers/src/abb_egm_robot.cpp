#include "loadcomp/drivers/abb_egm_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace loadcomp::drivers {
namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr double kUnitTolerance = 0.01;  ///< | |q| − 1 | of a feedback quaternion

/// q in the hemisphere of `reference` (q and −q are the same rotation).
Eigen::Quaterniond near(const Eigen::Quaterniond& q, const Eigen::Quaterniond& reference) noexcept {
  return q.dot(reference) < 0.0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

/// The rotation vector (rad) of the unit quaternion q, in q's own hemisphere made short.
Eigen::Vector3d rotation_vector(Eigen::Quaterniond q) noexcept {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

}  // namespace

AbbEgmRobot::AbbEgmRobot(const io::AbbEgmConfig& config)
    : config_(config), socket_(config.address, config.port), t_created_(monotonic_now()) {}

std::string AbbEgmRobot::describe() const {
  return "ABB EGM (position guidance), listening on " + socket_.local().to_string() +
         ", \\SampleRate " + std::to_string(config_.sample_rate) + " ms" +
         (config_.speed_reference ? ", with speed references" : "");
}

bool AbbEgmRobot::following(const egm::RobotMessage& m) noexcept {
  const bool motors = m.motor_state.has_state && m.motor_state.state == egm::MotorState::kOn;
  const bool rapid = m.rapid_exec_state.has_state && m.rapid_exec_state.state == egm::RapidState::kRunning;
  const bool mci = m.mci_state.has_state && m.mci_state.state == egm::MciState::kRunning;
  if (motors && rapid && mci) return true;
  const auto state = [](bool has, const char* name) { return has ? name : "not sent"; };
  std::snprintf(why_not_.data(), why_not_.size(),
                "motors %s, RAPID %s, EGM %s (EgmRobot motorState, rapidExecState, mciState)",
                state(m.motor_state.has_state, egm::to_string(m.motor_state.state)),
                state(m.rapid_exec_state.has_state, egm::to_string(m.rapid_exec_state.state)),
                state(m.mci_state.has_state, egm::to_string(m.mci_state.state)));
  return false;
}

RobotRead AbbEgmRobot::read(RobotCycle& cycle) noexcept {
  Received received;
  if (!socket_.receive(std::span<std::uint8_t>(buffer_.data(), buffer_.size()), received))
    return RobotRead::kNone;
  if (have_robot_ && !(received.from == robot_)) {
    ++stats_.foreign;
    return RobotRead::kIgnored;
  }
  const egm::ParseError error =
      received.truncated ? egm::ParseError::kTooLong
                         : egm::parse_robot_message(
                               std::span<const std::uint8_t>(buffer_.data(), received.size), message_);
  const egm::RobotMessage& m = message_;
  const egm::PoseMessage& pose = m.feedback.cartesian;
  const char* refused = nullptr;
  if (error != egm::ParseError::kNone) refused = egm::to_string(error);
  else if (!m.header.has_seqno || !m.header.has_tm) refused = "no header.seqno or header.tm";
  else if (!pose.pos.present || !pose.orient.present)
    refused = "no feedBack.cartesian pos and orient (EGMSetupUC with \\Pose, EGMActPose)";
  else if (!m.feedback.time.present)  // what EGM 1.1 added (abb_libegm detects the version so)
    refused = "no feedBack.time: RobotWare before 6.07 (EGM 1.0, other units) is not supported";
  Eigen::Quaterniond q;
  if (refused == nullptr) {
    const auto& u = pose.orient.value;
    q = Eigen::Quaterniond(u[0], u[1], u[2], u[3]);
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kUnitTolerance) || !Eigen::Vector3d(pose.pos.value.data()).allFinite())
      refused = "feedBack.cartesian is not a finite position and unit quaternion";
    else
      q.coeffs() /= norm;
  }
  if (refused != nullptr) {
    ++stats_.malformed;
    stats_.last_error = refused;
    return RobotRead::kIgnored;
  }
  const std::uint32_t tm = m.header.tm, seqno = m.header.seqno;
  std::uint32_t skipped = 0;
  if (!have_robot_) {
    have_robot_ = true;
    robot_ = received.from;
    tm_first_ = tm;
  } else if (static_cast<std::int32_t>(seqno - seqno_last_) <= 0) {
    ++stats_.stale;
    return RobotRead::kIgnored;
  } else {
    const std::uint32_t steps =
        (tm - tm_last_ + static_cast<std::uint32_t>(config_.sample_rate) / 2) /
        static_cast<std::uint32_t>(config_.sample_rate);
    skipped = steps > 1 ? std::min<std::uint32_t>(steps - 1, 1u << 30) : 0;
    stats_.skipped += skipped;
    q = near(q, measured_.q);
  }
  tm_last_ = tm;
  seqno_last_ = seqno;
  measured_ = {Eigen::Vector3d(pose.pos.value[0], pose.pos.value[1], pose.pos.value[2]) * 1e-3, q};
  follows_ = following(m);
  if (!follows_) ++stats_.not_following;
  if (!followed_) start_ = measured_;  // until the first following cycle, included
  followed_ = followed_ || follows_;
  pending_ = true;
  ++stats_.cycles;
  cycle.sequence = ++sequence_;
  cycle.t = static_cast<double>(tm - tm_first_) * 1e-3;
  cycle.t_received = received.t_kernel;
  cycle.pose.t = cycle.t;
  cycle.pose.p_base_flange = measured_.p;
  cycle.pose.q_base_flange = measured_.q;
  cycle.late_replies = -1;
  cycle.skipped = skipped;
  cycle.follows = follows_;
  cycle.why_not = follows_ ? "" : why_not_.data();
  return RobotRead::kCycle;
}

bool AbbEgmRobot::reply(const Pose* ref) noexcept {
  if (!pending_) return false;
  pending_ = false;
  // A hold repeats the last command; without one that the robot followed, its own pose.
  Pose target = follows_ && commanded_followed_ ? commanded_ : measured_;
  clamped_ = false;
  if (follows_ && ref != nullptr && ref->p.allFinite() && ref->q.coeffs().allFinite() &&
      ref->q.norm() > 0.5) {
    Eigen::Vector3d dp = ref->p - start_.p;
    for (int i = 0; i < 3; ++i) {
      const double limit = config_.max_translation(i);
      if (std::abs(dp(i)) > limit) dp(i) = std::clamp(dp(i), -limit, limit), clamped_ = true;
    }
    const Eigen::Quaterniond dq = (ref->q.normalized() * start_.q.conjugate()).normalized();
    Eigen::Vector3d rv = rotation_vector(dq);
    const double angle = rv.norm();
    if (angle > config_.max_rotation) rv *= config_.max_rotation / angle, clamped_ = true;
    const double a = rv.norm();
    const Eigen::Quaterniond dq_limited =
        a > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(a, rv / a)) : Eigen::Quaterniond::Identity();
    target = {start_.p + dp, clamped_ ? (dq_limited * start_.q).normalized() : ref->q.normalized()};
  }
  if (clamped_) ++stats_.clamped;
  target.q = near(target.q, sent_once_ ? commanded_.q : measured_.q);

  egm::SensorMessage& s = sent_;
  s.seqno = seqno_out_++;
  s.tm = static_cast<std::uint32_t>(std::llround((monotonic_now() - t_created_) * 1e3));
  for (int i = 0; i < 3; ++i) s.pos[static_cast<std::size_t>(i)] = target.p(i) * 1e3;
  s.orient = {target.q.w(), target.q.x(), target.q.y(), target.q.z()};
  s.has_speed = config_.speed_reference;
  if (s.has_speed) {
    const bool moving = commanded_followed_ && follows_ && ref != nullptr;
    const double T = config_.cycle();
    const Eigen::Vector3d v = moving ? Eigen::Vector3d((target.p - commanded_.p) / T * 1e3)
                                     : Eigen::Vector3d::Zero();
    const Eigen::Vector3d w = moving ? Eigen::Vector3d(rotation_vector(target.q * commanded_.q.conjugate()) /
                                                       T / kDegree)
                                     : Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      s.speed[static_cast<std::size_t>(i)] = v(i);
      s.speed[static_cast<std::size_t>(i + 3)] = w(i);
    }
  }
  commanded_ = target;
  sent_once_ = true;
  commanded_followed_ = follows_;

  const std::size_t n = egm::encode_sensor_message(s, reply_);
  const bool sent = n > 0 && socket_.send_to(std::span<const std::uint8_t>(reply_.data(), n), robot_);
  if (sent) ++stats_.replies;
  else ++stats_.send_errors;
  return sent;
}

}  // namespace loadcomp::drivers
