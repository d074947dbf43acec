#include "loadcomp/drivers/netft_sensor.hpp"

#include <algorithm>

namespace loadcomp::drivers {
namespace {
/// A sequence this far behind the last accepted one is a new stream, not a reordered record.
constexpr std::int32_t kRestartGap = -1000;
}  // namespace

NetFtSensor::NetFtSensor(const io::NetFtConfig& config)
    : config_(config),
      socket_("0.0.0.0", 0),
      sensor_(Endpoint::parse(config.address, config.port)) {}

NetFtSensor::~NetFtSensor() {
  if (link_ != SensorLink::kIdle) stop();
}

std::string NetFtSensor::describe() const {
  return "ATI Net F/T at " + sensor_.to_string() +
         (config_.streaming == io::NetFtStreaming::kBuffered ? " (buffered RDT)" : " (RDT)");
}

void NetFtSensor::send(netft::Command command) noexcept {
  std::array<std::uint8_t, netft::kRequestSize> request{};
  netft::encode_request(command, 0, request);
  socket_.send_to(request, sensor_);
}

void NetFtSensor::request_start(double now) noexcept {
  send(config_.streaming == io::NetFtStreaming::kBuffered ? netft::Command::kStartBuffered
                                                          : netft::Command::kStartRealtime);
  ++stats_.start_requests;
  t_request_ = now;
}

void NetFtSensor::start(double now) noexcept {
  request_start(now);
  attempts_ = 1;
  if (link_ != SensorLink::kStreaming) link_ = SensorLink::kStarting;
}

void NetFtSensor::bias() noexcept { send(netft::Command::kSetSoftwareBias); }

void NetFtSensor::stop() noexcept {
  // UDP has no acknowledgement: the stop is sent twice, so that one lost datagram does not
  // leave the sensor streaming at a host that no longer listens.
  send(netft::Command::kStop);
  send(netft::Command::kStop);
  link_ = SensorLink::kIdle;
}

void NetFtSensor::accept(const netft::Record& record, double t) noexcept {
  if (have_sequence_) {
    const std::int32_t d = netft::sequence_difference(record.rdt_sequence, last_sequence_);
    if (d == 0) {
      ++stats_.duplicated;
      return;
    }
    if (d < 0 && d >= kRestartGap) {
      ++stats_.out_of_order;
      return;
    }
    if (d < kRestartGap) ++stats_.restarts;
    else stats_.lost += static_cast<std::uint64_t>(d - 1);
  }
  have_sequence_ = true;
  last_sequence_ = record.rdt_sequence;
  ++stats_.samples;
  t_last_sample_ = t;
  for (std::size_t i = 0; i < 6; ++i) sum_counts_[i] += record.counts[i];
  sum_t_ += t;
  ++window_samples_;
  window_status_ |= record.status;
  switch (netft::classify_status(record.status)) {
    case netft::StatusClass::kHealthy:
    case netft::StatusClass::kWarning: break;
    case netft::StatusClass::kSaturated:
      ++stats_.unhealthy;
      stats_.last_bad_status = record.status;
      if (window_health_ == ReadingHealth::kOk) window_health_ = ReadingHealth::kSaturated;
      break;
    case netft::StatusClass::kFault:
      ++stats_.unhealthy;
      stats_.last_bad_status = record.status;
      window_health_ = ReadingHealth::kFault;
      break;
  }
}

void NetFtSensor::service(double now) noexcept {
  Received received;
  while (socket_.receive(buffer_, received)) {
    ++stats_.datagrams;
    if (!(received.from == sensor_)) {
      ++stats_.foreign;
      continue;
    }
    const std::size_t n = received.truncated ? 0 : netft::decode_records(
        std::span<const std::uint8_t>(buffer_.data(), received.size), records_);
    if (n == 0) {
      ++stats_.malformed;
      continue;
    }
    for (std::size_t r = 0; r < n; ++r) accept(records_[r], received.t_kernel);
    if (link_ != SensorLink::kIdle) link_ = SensorLink::kStreaming;
  }
  if (link_ == SensorLink::kStreaming && now - t_last_sample_ > config_.start_wait) {
    link_ = SensorLink::kSilent;
    have_sequence_ = false;
  }
  const bool due = now - t_request_ >= config_.start_wait;
  if (link_ == SensorLink::kStarting && due) {
    if (attempts_ >= config_.start_attempts) {
      link_ = SensorLink::kFailed;
    } else {
      request_start(now);
      ++attempts_;
    }
  } else if (link_ == SensorLink::kSilent && due) {
    request_start(now);
  }
}

const WrenchReading& NetFtSensor::take() noexcept {
  reading_.samples = window_samples_;
  if (window_samples_ > 0) {
    const double n = window_samples_;
    for (int i = 0; i < 3; ++i) {
      reading_.wrench_sensor(i) = sum_counts_[i] / n / config_.counts_per_force;
      reading_.wrench_sensor(i + 3) = sum_counts_[i + 3] / n / config_.counts_per_torque;
    }
    reading_.t = sum_t_ / n;
    reading_.health = window_health_;
    reading_.status = window_status_;
  }
  sum_counts_.fill(0.0);
  sum_t_ = 0.0;
  window_samples_ = 0;
  window_status_ = 0;
  window_health_ = ReadingHealth::kOk;
  return reading_;
}

}  // namespace loadcomp::drivers
