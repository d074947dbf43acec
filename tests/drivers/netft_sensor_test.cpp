#include "loadcomp/drivers/netft_sensor.hpp"

#include <array>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/drivers/udp.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::drivers {
namespace {

/// A Net F/T played by the test: it reads requests and sends the records it is told to.
class FakeSensor {
 public:
  FakeSensor() : socket_("127.0.0.1", 0) {}

  io::NetFtConfig config() const {
    io::NetFtConfig c;
    c.address = "127.0.0.1";
    c.port = socket_.local().port();
    c.counts_per_force = 1000.0;
    c.counts_per_torque = 100.0;
    c.start_attempts = 3;
    c.start_wait = 0.02;
    return c;
  }

  /// Waits up to 1 s for the next request.
  bool next_request(netft::Request& request) {
    const double deadline = monotonic_now() + 1.0;
    std::array<std::uint8_t, 64> buffer{};
    while (monotonic_now() < deadline) {
      const std::array<int, 1> fds = {socket_.fd()};
      wait_readable(fds, 0.01);
      Received r;
      if (socket_.receive(buffer, r)) {
        client_ = r.from;
        return netft::decode_request(std::span<const std::uint8_t>(buffer.data(), r.size), request);
      }
    }
    return false;
  }

  void send(const std::vector<netft::Record>& records) {
    std::vector<std::uint8_t> datagram(records.size() * netft::kRecordSize);
    for (std::size_t i = 0; i < records.size(); ++i)
      netft::encode_record(records[i], std::span<std::uint8_t, netft::kRecordSize>(
                                           datagram.data() + i * netft::kRecordSize, netft::kRecordSize));
    socket_.send_to(datagram, client_);
  }
  void send_bytes(const std::vector<std::uint8_t>& bytes) { socket_.send_to(bytes, client_); }
  const Endpoint& client() const { return client_; }

 private:
  UdpSocket socket_;
  Endpoint client_;
};

netft::Record record(std::uint32_t sequence, std::int32_t fx, std::uint32_t status = 0) {
  netft::Record r;
  r.rdt_sequence = sequence;
  r.ft_sequence = sequence * 7;
  r.status = status;
  r.counts = {fx, 2 * fx, -fx, 10, 20, 30};
  return r;
}

/// A sensor whose start request the fake has received (the stream can be sent).
class NetFtSensorStarted : public testing::Test {
 protected:
  NetFtSensorStarted() : sensor(fake.config()) {}
  void SetUp() override {
    sensor.start(monotonic_now());
    ASSERT_TRUE(fake.next_request(request));
  }
  FakeSensor fake;
  NetFtSensor sensor;
  netft::Request request;
};

/// Services the sensor until `samples` samples have been accepted (at most 1 s).
void service_until(NetFtSensor& sensor, std::uint64_t samples) {
  const double deadline = monotonic_now() + 1.0;
  while (sensor.stats().samples < samples && monotonic_now() < deadline) {
    const std::array<int, 1> fds = {sensor.fd()};
    wait_readable(fds, 0.005);
    sensor.service(monotonic_now());
  }
}

TEST(NetFtSensor, StartsTheStreamAndAveragesTheRecordsOfACycle) {
  FakeSensor fake;
  NetFtSensor sensor(fake.config());
  EXPECT_EQ(sensor.link(), SensorLink::kIdle);
  sensor.start(monotonic_now());
  netft::Request request;
  ASSERT_TRUE(fake.next_request(request));
  EXPECT_EQ(request.command, 0x0002);
  EXPECT_EQ(request.sample_count, 0u);
  EXPECT_EQ(sensor.link(), SensorLink::kStarting);

  fake.send({record(1, 1000)});
  fake.send({record(2, 2000)});
  fake.send({record(3, 6000)});
  service_until(sensor, 3);
  EXPECT_EQ(sensor.link(), SensorLink::kStreaming);
  const WrenchReading& r = sensor.take();
  EXPECT_EQ(r.samples, 3u);
  EXPECT_EQ(r.health, ReadingHealth::kOk);
  // Mean counts 3000, 6000, −3000, 10, 20, 30 over 1000 counts/N and 100 counts/(N·m).
  EXPECT_NEAR(r.wrench_sensor(0), 3.0, 1e-12);
  EXPECT_NEAR(r.wrench_sensor(1), 6.0, 1e-12);
  EXPECT_NEAR(r.wrench_sensor(2), -3.0, 1e-12);
  EXPECT_NEAR(r.wrench_sensor(3), 0.1, 1e-12);
  EXPECT_NEAR(r.wrench_sensor(5), 0.3, 1e-12);
  EXPECT_GT(r.t, 0.0);
  EXPECT_LE(r.t, monotonic_now());
  // Nothing new: samples 0, the previous values kept.
  const WrenchReading& again = sensor.take();
  EXPECT_EQ(again.samples, 0u);
  EXPECT_NEAR(again.wrench_sensor(0), 3.0, 1e-12);
}

TEST_F(NetFtSensorStarted, DropsDuplicatedAndReorderedRecordsAndCountsLostOnes) {
  // 1, 2, 2 (duplicate), 5 (3 and 4 lost), 4 (late: dropped), 6; then a buffered datagram 7, 8, 9.
  for (const std::uint32_t s : {1u, 2u, 2u, 5u, 4u, 6u}) fake.send({record(s, 1000 * static_cast<std::int32_t>(s))});
  fake.send({record(7, 7000), record(8, 8000), record(9, 9000)});
  service_until(sensor, 7);
  const SensorStats& stats = sensor.stats();
  EXPECT_EQ(stats.samples, 7u);  // 1 2 5 6 7 8 9
  EXPECT_EQ(stats.duplicated, 1u);
  EXPECT_EQ(stats.out_of_order, 1u);
  EXPECT_EQ(stats.lost, 2u);
  EXPECT_EQ(stats.datagrams, 7u);
  const WrenchReading& r = sensor.take();
  EXPECT_EQ(r.samples, 7u);
  EXPECT_NEAR(r.wrench_sensor(0), (1 + 2 + 5 + 6 + 7 + 8 + 9) / 7.0, 1e-12);
}

TEST_F(NetFtSensorStarted, AcceptsAStreamThatStartsOver) {
  fake.send({record(50000, 1)});
  fake.send({record(1, 2)});  // a new stream, not a record 49999 places late
  service_until(sensor, 2);
  EXPECT_EQ(sensor.stats().samples, 2u);
  EXPECT_EQ(sensor.stats().restarts, 1u);
  EXPECT_EQ(sensor.stats().out_of_order, 0u);
}

TEST_F(NetFtSensorStarted, StatusWordsDecideTheHealthOfTheReading) {
  fake.send({record(1, 1, 0x80010000u)});  // threshold monitor: a warning, the sample is good
  service_until(sensor, 1);
  EXPECT_EQ(sensor.take().health, ReadingHealth::kOk);
  fake.send({record(2, 1), record(3, 1, 0x80020000u)});  // one saturated sample spoils the mean
  service_until(sensor, 3);
  const WrenchReading& saturated = sensor.take();
  EXPECT_EQ(saturated.health, ReadingHealth::kSaturated);
  EXPECT_EQ(saturated.status, 0x80020000u);
  fake.send({record(4, 1, 0x40000000u)});
  service_until(sensor, 4);
  EXPECT_EQ(sensor.take().health, ReadingHealth::kFault);
  fake.send({record(5, 1)});
  service_until(sensor, 5);
  EXPECT_EQ(sensor.take().health, ReadingHealth::kOk);
  EXPECT_EQ(sensor.stats().unhealthy, 2u);
  EXPECT_EQ(sensor.stats().last_bad_status, 0x40000000u);
}

TEST_F(NetFtSensorStarted, MalformedAndForeignDatagramsAreCountedAndIgnored) {
  fake.send_bytes(std::vector<std::uint8_t>(35, 0));
  UdpSocket stranger("127.0.0.1", 0);
  std::vector<std::uint8_t> one(netft::kRecordSize, 0);
  stranger.send_to(one, fake.client());
  fake.send({record(1, 1000)});
  service_until(sensor, 1);
  const double deadline = monotonic_now() + 0.05;
  while (monotonic_now() < deadline) sensor.service(monotonic_now());
  EXPECT_EQ(sensor.stats().malformed, 1u);
  EXPECT_EQ(sensor.stats().foreign, 1u);
  EXPECT_EQ(sensor.stats().samples, 1u);
}

TEST(NetFtSensor, RetriesTheStartThenGivesUp) {
  FakeSensor fake;  // never answers
  NetFtSensor sensor(fake.config());  // 3 attempts, 20 ms apart
  sensor.start(monotonic_now());
  const double deadline = monotonic_now() + 1.0;
  while (sensor.link() != SensorLink::kFailed && monotonic_now() < deadline) {
    const std::array<int, 1> fds = {sensor.fd()};
    wait_readable(fds, 0.005);
    sensor.service(monotonic_now());
  }
  EXPECT_EQ(sensor.link(), SensorLink::kFailed);
  int starts = 0;
  netft::Request request;
  while (starts < 4 && fake.next_request(request)) {
    EXPECT_EQ(request.command, 0x0002);
    ++starts;
    if (starts == 3) break;
  }
  EXPECT_EQ(starts, 3);
  EXPECT_EQ(sensor.stats().start_requests, 3u);
}

TEST_F(NetFtSensorStarted, ASilentStreamIsRequestedAgain) {
  fake.send({record(1, 1)});
  service_until(sensor, 1);
  ASSERT_EQ(sensor.link(), SensorLink::kStreaming);
  const double deadline = monotonic_now() + 1.0;
  while (sensor.link() == SensorLink::kStreaming && monotonic_now() < deadline)
    sensor.service(monotonic_now());
  EXPECT_EQ(sensor.link(), SensorLink::kSilent);
  // The start is repeated while silent, and the stream resumes with a new sequence.
  ASSERT_TRUE(fake.next_request(request));
  EXPECT_EQ(request.command, 0x0002);
  fake.send({record(1, 1)});
  service_until(sensor, 2);
  EXPECT_EQ(sensor.link(), SensorLink::kStreaming);
  EXPECT_EQ(sensor.stats().samples, 2u);
}

TEST(NetFtSensor, BuffersAreRequestedWhenConfiguredAndTheStreamIsStoppedAtTheEnd) {
  FakeSensor fake;
  io::NetFtConfig config = fake.config();
  config.streaming = io::NetFtStreaming::kBuffered;
  netft::Request request;
  {
    NetFtSensor sensor(config);
    sensor.start(monotonic_now());
    ASSERT_TRUE(fake.next_request(request));
    EXPECT_EQ(request.command, 0x0003);
    sensor.bias();
    ASSERT_TRUE(fake.next_request(request));
    EXPECT_EQ(request.command, 0x0042);
  }  // destroyed while streaming: stop
  ASSERT_TRUE(fake.next_request(request));
  EXPECT_EQ(request.command, 0x0000);
}

TEST_F(NetFtSensorStarted, ServiceAndTakeDoNotAllocate) {
  std::vector<std::uint8_t> datagram(3 * netft::kRecordSize);
  for (std::uint32_t s = 1; s <= 3; ++s)
    netft::encode_record(record(s, 5), std::span<std::uint8_t, netft::kRecordSize>(
                                           datagram.data() + (s - 1) * netft::kRecordSize, netft::kRecordSize));
  fake.send_bytes(datagram);
  const std::array<int, 1> fds = {sensor.fd()};
  wait_readable(fds, 1.0);
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    sensor.service(monotonic_now());
    sensor.take();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(sensor.stats().samples, 3u);
}

}  // namespace
}  // namespace loadcomp::drivers
