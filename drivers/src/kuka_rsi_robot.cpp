#include "loadcomp/drivers/kuka_rsi_robot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

namespace loadcomp::drivers {
namespace {

constexpr double kDegree = M_PI / 180.0;

/// x as the robot reads it after it was written with `precision` decimals.
double as_written(double x, int precision) noexcept {
  std::array<char, 64> text{};
  const auto [end, ec] =
      std::to_chars(text.data(), text.data() + text.size(), x, std::chars_format::fixed, precision);
  if (ec != std::errc()) return x;
  double y = x;
  std::from_chars(text.data(), end, y);
  return y;
}

}  // namespace

KukaRsiRobot::KukaRsiRobot(const io::KukaRsiConfig& config)
    : config_(config), socket_(config.address, config.port) {
  format_.type = config_.sen_type;
  format_.correction_tag = config_.correction_tag;
  format_.stop_tag = config_.stop_tag;
  format_.precision = config_.precision;
}

std::string KukaRsiRobot::describe() const {
  return "KUKA RSI, listening on " + socket_.local().to_string() + ", " +
         (config_.correction == io::RsiCorrection::kAbsolute ? "absolute" : "relative") +
         " corrections, Sen Type \"" + config_.sen_type + "\"";
}

RobotRead KukaRsiRobot::read(RobotCycle& cycle) noexcept {
  Received received;
  if (!socket_.receive(std::span<std::uint8_t>(buffer_.data(), buffer_.size() - 1), received))
    return RobotRead::kNone;
  if (have_robot_ && !(received.from == robot_)) {
    ++stats_.foreign;
    return RobotRead::kIgnored;
  }
  rsi::RobotMessage message;
  const rsi::ParseError error =
      received.truncated
          ? rsi::ParseError::kTooLong
          : rsi::parse_robot_message(
                std::string_view(reinterpret_cast<const char*>(buffer_.data()), received.size),
                message);
  if (error != rsi::ParseError::kNone || !message.has_rist) {
    ++stats_.malformed;
    stats_.last_error = error != rsi::ParseError::kNone
                            ? rsi::to_string(error)
                            : "no RIst (add DEF_RIst to the SEND list of the ETHERNET configuration)";
    return RobotRead::kIgnored;
  }
  const Pose pose = pose_from_kuka(message.rist);
  const Pose programmed = message.has_rsol ? pose_from_kuka(message.rsol) : pose;
  const std::uint64_t ipoc = message.ipoc.value;
  std::uint32_t skipped = 0;
  if (!have_robot_) {
    have_robot_ = true;
    robot_ = received.from;
    ipoc_first_ = ipoc;
    start_ = pose;
    commanded_ = pose;
  } else if (ipoc <= ipoc_last_) {
    ++stats_.stale;
    return RobotRead::kIgnored;
  } else {
    const std::uint64_t cycle_ms = std::max<std::uint64_t>(1, std::llround(config_.cycle * 1e3));
    const std::uint64_t steps = (ipoc - ipoc_last_ + cycle_ms / 2) / cycle_ms;
    skipped = steps > 1 ? static_cast<std::uint32_t>(std::min<std::uint64_t>(steps - 1, 1u << 30)) : 0;
    stats_.skipped += skipped;
  }
  if (message.has_rsol && !have_program_) {  // the programmed pose the corrections start from
    have_program_ = true;
    program_start_ = programmed;
  }
  ipoc_last_ = ipoc;
  message_ = message;
  pending_ = true;
  ++stats_.cycles;
  cycle.sequence = ++sequence_;
  cycle.t = static_cast<double>(ipoc - ipoc_first_) * 1e-3;
  cycle.t_received = received.t_kernel;
  cycle.pose.t = cycle.t;
  cycle.pose.p_base_flange = pose.p;
  cycle.pose.q_base_flange = pose.q;
  cycle.has_program = message.has_rsol && have_program_;
  cycle.program = {program_start_, programmed};
  cycle.late_replies = message.has_delay ? message.delay : -1;
  cycle.skipped = skipped;
  return RobotRead::kCycle;
}

bool KukaRsiRobot::reply(const Pose* ref) noexcept {
  if (!pending_) return false;
  pending_ = false;
  // The total correction wanted: to ref, or the one sent so far (hold).
  Eigen::Vector3d p_total = total_p_;
  Eigen::Quaterniond q_total = total_q_;
  if (ref != nullptr && ref->p.allFinite() && ref->q.coeffs().allFinite() && ref->q.norm() > 0.5) {
    p_total = ref->p - start_.p;
    q_total = (ref->q.normalized() * start_.q.conjugate()).normalized();
  }
  Eigen::Vector3d abc = math::zyx_angles(q_total);
  clamped_ = false;
  for (int i = 0; i < 3; ++i) {
    const double p_max = config_.max_correction(i), a_max = config_.max_correction(i + 3);
    if (std::abs(p_total(i)) > p_max) p_total(i) = std::clamp(p_total(i), -p_max, p_max), clamped_ = true;
    if (std::abs(abc(i)) > a_max) abc(i) = std::clamp(abc(i), -a_max, a_max), clamped_ = true;
  }
  if (clamped_) {
    q_total = math::from_zyx_angles(abc);
    ++stats_.clamped;
  }
  const int precision = config_.precision;
  if (config_.correction == io::RsiCorrection::kAbsolute) {
    for (int i = 0; i < 3; ++i) {
      sent_[i] = as_written(p_total(i) * 1e3, precision);
      sent_[i + 3] = as_written(abc(i) / kDegree, precision);
    }
    total_p_ = Eigen::Vector3d(sent_[0], sent_[1], sent_[2]) * 1e-3;
    total_q_ = math::from_zyx_angles(Eigen::Vector3d(sent_[3], sent_[4], sent_[5]) * kDegree);
  } else {
    const Eigen::Vector3d step_p = p_total - total_p_;
    const Eigen::Vector3d step_abc = math::zyx_angles(q_total * total_q_.conjugate());
    for (int i = 0; i < 3; ++i) {
      sent_[i] = as_written(step_p(i) * 1e3, precision);
      sent_[i + 3] = as_written(step_abc(i) / kDegree, precision);
    }
    total_p_ += Eigen::Vector3d(sent_[0], sent_[1], sent_[2]) * 1e-3;
    total_q_ = (math::from_zyx_angles(Eigen::Vector3d(sent_[3], sent_[4], sent_[5]) * kDegree) * total_q_)
                   .normalized();
  }
  commanded_.p = start_.p + total_p_;
  commanded_.q = (total_q_ * start_.q).normalized();

  const std::size_t n = rsi::encode_sensor_message(format_, sent_, stop_, message_.ipoc, reply_);
  const bool sent = n > 0 && socket_.send_to(
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(reply_.data()), n), robot_);
  if (sent) ++stats_.replies;
  else ++stats_.send_errors;
  return sent;
}

}  // namespace loadcomp::drivers
