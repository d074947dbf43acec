#include "loadcomp/drivers/udp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

namespace loadcomp::drivers {
namespace {

double seconds(const timespec& ts) noexcept {
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double clock_seconds(clockid_t clock) noexcept {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return seconds(ts);
}

}  // namespace

double monotonic_now() noexcept { return clock_seconds(CLOCK_MONOTONIC); }

Endpoint Endpoint::parse(const std::string& host, int port) {
  if (port < 0 || port > 65535)
    throw std::invalid_argument("port " + std::to_string(port) + " is not 0 to 65535");
  Endpoint e;
  e.address.sin_family = AF_INET;
  e.address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &e.address.sin_addr) != 1)
    throw std::invalid_argument("'" + host + "' is not an IPv4 address");
  return e;
}

bool Endpoint::operator==(const Endpoint& other) const noexcept {
  return address.sin_addr.s_addr == other.address.sin_addr.s_addr &&
         address.sin_port == other.address.sin_port;
}

int Endpoint::port() const noexcept { return ntohs(address.sin_port); }

std::string Endpoint::to_string() const {
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(port());
}

UdpSocket::UdpSocket(const std::string& host, int port) {
  const Endpoint local = Endpoint::parse(host, port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("UDP socket: ") + std::strerror(errno));
  const int on = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local.address), sizeof local.address) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("cannot bind UDP " + local.to_string() + ": " + std::strerror(error));
  }
  socklen_t length = sizeof local_.address;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&local_.address), &length);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), local_(other.local_) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    local_ = other.local_;
  }
  return *this;
}

bool UdpSocket::receive(std::span<std::uint8_t> buffer, Received& out) noexcept {
  iovec iov{buffer.data(), buffer.size()};
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec))> control{};
  msghdr message{};
  message.msg_name = &out.from.address;
  message.msg_namelen = sizeof out.from.address;
  message.msg_iov = &iov;
  message.msg_iovlen = 1;
  message.msg_control = control.data();
  message.msg_controllen = control.size();
  const ssize_t n = ::recvmsg(fd_, &message, MSG_DONTWAIT);
  if (n < 0) return false;
  const double now = monotonic_now();
  out.size = static_cast<std::size_t>(n);
  out.truncated = (message.msg_flags & MSG_TRUNC) != 0;
  out.t_kernel = now;
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
    timespec stamp{};
    std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
    // The stamp is CLOCK_REALTIME: move it to the monotonic clock by the clocks' current offset.
    const double age = clock_seconds(CLOCK_REALTIME) - seconds(stamp);
    if (age >= 0.0 && age < 1.0) out.t_kernel = now - age;
  }
  return true;
}

bool UdpSocket::send_to(std::span<const std::uint8_t> data, const Endpoint& to) noexcept {
  const ssize_t n = ::sendto(fd_, data.data(), data.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&to.address), sizeof to.address);
  return n == static_cast<ssize_t>(data.size());
}

unsigned wait_readable(std::span<const int> sockets, double timeout) noexcept {
  std::array<pollfd, 8> fds{};
  const std::size_t n = std::min(sockets.size(), fds.size());
  for (std::size_t i = 0; i < n; ++i) fds[i] = {sockets[i], POLLIN, 0};
  // ppoll with a timespec: sub-millisecond timeouts.
  const double t = std::max(timeout, 0.0);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t);
  ts.tv_nsec = static_cast<long>((t - std::floor(t)) * 1e9);
  if (::ppoll(fds.data(), n, &ts, nullptr) <= 0) return 0;
  unsigned mask = 0;
  for (std::size_t i = 0; i < n; ++i)
    if ((fds[i].revents & (POLLIN | POLLERR)) != 0) mask |= 1u << i;
  return mask;
}

}  // namespace loadcomp::drivers
