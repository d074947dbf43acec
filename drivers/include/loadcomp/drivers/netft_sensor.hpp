#pragma once
/// @file ATI Net F/T (Axia80, NetBox) over RDT: the ForceTorqueSensor of the cell runner.

#include <array>
#include <cstdint>
#include <string>

#include "loadcomp/drivers/ft_sensor.hpp"
#include "loadcomp/drivers/netft_protocol.hpp"
#include "loadcomp/drivers/udp.hpp"
#include "loadcomp/io/drivers_config.hpp"

namespace loadcomp::drivers {

/// Streams RDT records from the sensor at config.address:port to a socket on an ephemeral port.
///
/// Sequence numbers (per record, d = int32(rdt_sequence − last accepted)): d ≥ 1 is accepted and
/// d − 1 records are counted lost; d = 0 is a duplicate and d < 0 an older record (reordered),
/// both dropped; d < −1000 means the device started a new stream (after a repeated start
/// request) and is accepted. Buffered datagrams (36·N bytes) give N records.
///
/// Reading (take()): the mean of the records accepted since the previous take, scaled by
/// counts_per_force / counts_per_torque: a boxcar over one control period T, whose first zero is
/// at 1/T (250 Hz for KUKA's 4 ms) and whose delay is T/2 when the sensor streams much faster
/// than the loop (7 kHz: 28 records per 4 ms). Its time is the mean kernel arrival time of the
/// datagrams. Health: a record whose status classifies as saturated makes the reading
/// kSaturated, one with a fault kFault (netft::classify_status); a threshold-monitor warning
/// alone is healthy.
///
/// Link: start() sends the start command (0x0002, or 0x0003 when buffered); without a record
/// within start_wait it is sent again, start_attempts times in all, then the link is kFailed.
/// A streaming sensor that stays silent for start_wait is kSilent and the start request is
/// repeated every start_wait until records return. stop() sends the stop command (0x0000).
class NetFtSensor final : public ForceTorqueSensor {
 public:
  /// Opens the socket; throws std::runtime_error / std::invalid_argument naming the endpoint.
  explicit NetFtSensor(const io::NetFtConfig& config);
  ~NetFtSensor() override;  ///< sends stop if streaming

  int fd() const noexcept override { return socket_.fd(); }
  void start(double now) noexcept override;
  void service(double now) noexcept override;
  const WrenchReading& take() noexcept override;
  void bias() noexcept override;
  void stop() noexcept override;

  SensorLink link() const noexcept override { return link_; }
  double last_sample_time() const noexcept override { return t_last_sample_; }
  const SensorStats& stats() const noexcept override { return stats_; }
  std::string describe() const override;
  const char* describe_status(std::uint32_t status) const noexcept override {
    return netft::describe_status(status);
  }

 private:
  void send(netft::Command command) noexcept;
  void request_start(double now) noexcept;
  void accept(const netft::Record& record, double t) noexcept;

  io::NetFtConfig config_;
  UdpSocket socket_;
  Endpoint sensor_;
  SensorLink link_ = SensorLink::kIdle;
  int attempts_ = 0;
  double t_request_ = 0.0;
  double t_last_sample_ = 0.0;
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
  // The window since the last take: sums of counts and of arrival times.
  std::array<double, 6> sum_counts_{};
  double sum_t_ = 0.0;
  std::uint32_t window_samples_ = 0;
  std::uint32_t window_status_ = 0;
  ReadingHealth window_health_ = ReadingHealth::kOk;
  WrenchReading reading_;
  SensorStats stats_;
  std::array<std::uint8_t, netft::kMaxDatagramSize + 1> buffer_{};
  std::array<netft::Record, netft::kMaxRecordsPerDatagram> records_{};
};

}  // namespace loadcomp::drivers
