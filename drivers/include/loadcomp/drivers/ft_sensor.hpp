#pragma once
/// @file The F/T sensor as the cell runner sees it: a stream of samples, faster than the control
/// loop or not, delivered as one anti-aliased reading per control cycle. A sensor protocol (ATI
/// Net F/T, …) implements it.

#include <cstdint>
#include <string>

#include "loadcomp/core/types.hpp"

namespace loadcomp::drivers {

/// Whether a reading can be used.
enum class ReadingHealth {
  kOk,         ///< every sample healthy (or a warning only)
  kSaturated,  ///< a sample saturated (or an A/D error): do not use it; may clear by itself
  kFault,      ///< a sample reported a hardware or configuration fault: stop for good
};

/// The mean of the samples received since the previous take().
struct WrenchReading {
  /// s, host monotonic: the mean arrival time of the samples, i.e. the centre of the averaging
  /// window (plus the sensor's own delay and the network's).
  double t = 0.0;
  Vector6d wrench_sensor = Vector6d::Zero();  ///< N, N·m, sensor axes, the sensor's own sign
  std::uint32_t samples = 0;  ///< averaged; 0: nothing new, the rest is the previous reading
  ReadingHealth health = ReadingHealth::kOk;
  std::uint32_t status = 0;   ///< the device's status words of the samples, OR-ed
};

/// Where the stream is.
enum class SensorLink {
  kIdle,       ///< start() not called
  kStarting,   ///< start requested, no sample yet (the request is repeated)
  kStreaming,  ///< samples arrive
  kSilent,     ///< samples stopped arriving (the start request is repeated)
  kFailed,     ///< no sample after every start attempt
};

struct SensorStats {
  std::uint64_t datagrams = 0;      ///< received
  std::uint64_t samples = 0;        ///< accepted
  std::uint64_t lost = 0;           ///< missing from the sequence numbers
  std::uint64_t duplicated = 0;     ///< same sequence number again (dropped)
  std::uint64_t out_of_order = 0;   ///< older than one already accepted (dropped)
  std::uint64_t malformed = 0;      ///< datagrams of the wrong size
  std::uint64_t foreign = 0;        ///< datagrams from another sender
  std::uint64_t restarts = 0;       ///< the sequence started over (a new stream)
  std::uint64_t start_requests = 0;
  std::uint64_t unhealthy = 0;      ///< samples with a saturation or fault status
  std::uint32_t last_bad_status = 0;
};

/// Driven from the control thread: service() on every wake-up, take() once per control cycle.
/// start(), service(), take(), bias() and stop() are real-time safe: no allocation, no
/// exceptions, no blocking.
class ForceTorqueSensor {
 public:
  virtual ~ForceTorqueSensor() = default;

  /// The socket to wait on for the sensor's datagrams.
  virtual int fd() const noexcept = 0;
  /// Requests the stream; service() repeats the request until samples arrive.
  virtual void start(double now) noexcept = 0;
  /// Reads every pending datagram and repeats the start request when due.
  virtual void service(double now) noexcept = 0;
  /// The reading of the samples received since the previous take().
  virtual const WrenchReading& take() noexcept = 0;
  /// Zeroes the sensor at its current load (the device's own bias), when it has one.
  virtual void bias() noexcept = 0;
  /// Ends the stream.
  virtual void stop() noexcept = 0;

  virtual SensorLink link() const noexcept = 0;
  /// s, host monotonic time of the newest sample (0 before the first).
  virtual double last_sample_time() const noexcept = 0;
  virtual const SensorStats& stats() const noexcept = 0;
  /// "ATI Net F/T at 192.168.1.1:49152" (not real-time safe).
  virtual std::string describe() const = 0;
  /// The meaning of a status word for messages ("transducer saturation or A/D error").
  virtual const char* describe_status(std::uint32_t status) const noexcept = 0;
};

}  // namespace loadcomp::drivers
