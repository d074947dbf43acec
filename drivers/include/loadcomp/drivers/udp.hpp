#pragma once
/// @file IPv4 UDP sockets for the drivers and emulators: non-blocking, with kernel receive
/// timestamps, and a poll() over several of them. Creation throws; sending and receiving return
/// results and never allocate.

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace loadcomp::drivers {

/// s, CLOCK_MONOTONIC.
double monotonic_now() noexcept;

/// An IPv4 address and port.
struct Endpoint {
  sockaddr_in address{};

  /// Throws std::invalid_argument for a host that is not a dotted IPv4 address or a port out of
  /// 0…65535.
  static Endpoint parse(const std::string& host, int port);
  bool operator==(const Endpoint& other) const noexcept;
  int port() const noexcept;
  std::string to_string() const;  ///< "192.168.1.1:49152"
};

/// One received datagram.
struct Received {
  std::size_t size = 0;   ///< bytes (a longer datagram is truncated and flagged)
  bool truncated = false;
  Endpoint from;
  double t_kernel = 0.0;  ///< s, monotonic: when the kernel received it (receipt time if unknown)
};

/// A non-blocking IPv4 UDP socket; owns its descriptor.
class UdpSocket {
 public:
  /// Binds to host:port (port 0: the system picks one; "0.0.0.0": every interface) with kernel
  /// receive timestamps. Throws std::runtime_error naming the endpoint when it cannot.
  UdpSocket(const std::string& host, int port);
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  int fd() const noexcept { return fd_; }
  Endpoint local() const noexcept { return local_; }

  /// Reads one pending datagram into buffer. True when one was read; false when none is
  /// pending (or on an error such as an ICMP port-unreachable report, which is dropped).
  bool receive(std::span<std::uint8_t> buffer, Received& out) noexcept;
  /// Sends one datagram; false when the kernel refused it.
  bool send_to(std::span<const std::uint8_t> data, const Endpoint& to) noexcept;

 private:
  int fd_ = -1;
  Endpoint local_;
};

/// Waits up to `timeout` s (≤ 0: only checks) until one of the sockets is readable and returns
/// a bit mask of the readable ones (bit i for sockets[i]), 0 on timeout or a signal.
unsigned wait_readable(std::span<const int> sockets, double timeout) noexcept;

}  // namespace loadcomp::drivers
