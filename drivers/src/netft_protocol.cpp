#include "loadcomp/drivers/netft_protocol.hpp"

namespace loadcomp::drivers::netft {
namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}

void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

/// Meaning of each status bit, indexed by bit (netft/netft-cpp test/test_status.cpp).
constexpr const char* kBitNames[32] = {
    "reserved (bit 0)",
    "HTTP",
    "temperature",
    "reference voltage",
    "serial link data unavailable",
    "supply low",
    "supply high",
    "analog ground",
    "excitation current low",
    "excitation current high",
    "analog watchdog",
    "flash",
    "EEPROM",
    "stack check",
    "watchdog",
    "reserved (bit 15)",
    "threshold monitor latched",
    "transducer saturation or A/D error",
    "DeviceNet",
    "EtherNet/IP",
    "RDT",
    "CAN",
    "network",
    "configuration incompatible with calibration",
    "settings validation",
    "halted (configuration error)",
    "program memory",
    "serial link",
    "analog board",
    "digital board",
    "CPU or RAM",
    "error summary",
};

}  // namespace

void encode_request(Command command, std::uint32_t sample_count,
                    std::span<std::uint8_t, kRequestSize> out) noexcept {
  put_u16(out.data(), kCommandHeader);
  put_u16(out.data() + 2, static_cast<std::uint16_t>(command));
  put_u32(out.data() + 4, sample_count);
}

bool decode_request(std::span<const std::uint8_t> datagram, Request& out) noexcept {
  if (datagram.size() != kRequestSize || get_u16(datagram.data()) != kCommandHeader) return false;
  out.command = get_u16(datagram.data() + 2);
  out.sample_count = get_u32(datagram.data() + 4);
  return true;
}

void encode_record(const Record& record, std::span<std::uint8_t, kRecordSize> out) noexcept {
  std::uint8_t* p = out.data();
  put_u32(p, record.rdt_sequence);
  put_u32(p + 4, record.ft_sequence);
  put_u32(p + 8, record.status);
  for (std::size_t i = 0; i < 6; ++i)
    put_u32(p + 12 + 4 * i, static_cast<std::uint32_t>(record.counts[i]));
}

std::size_t decode_records(std::span<const std::uint8_t> datagram,
                           std::span<Record, kMaxRecordsPerDatagram> out) noexcept {
  const std::size_t n = datagram.size() / kRecordSize;
  if (n == 0 || n > kMaxRecordsPerDatagram || datagram.size() % kRecordSize != 0) return 0;
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint8_t* p = datagram.data() + r * kRecordSize;
    Record& record = out[r];
    record.rdt_sequence = get_u32(p);
    record.ft_sequence = get_u32(p + 4);
    record.status = get_u32(p + 8);
    for (std::size_t i = 0; i < 6; ++i)
      record.counts[i] = static_cast<std::int32_t>(get_u32(p + 12 + 4 * i));
  }
  return n;
}

StatusClass classify_status(std::uint32_t status) noexcept {
  if (status == 0) return StatusClass::kHealthy;
  const std::uint32_t detail = status & ~(kStatusErrorSummary | kStatusMonitorLatched);
  if (detail == 0)
    return (status & kStatusMonitorLatched) != 0 ? StatusClass::kWarning : StatusClass::kFault;
  return detail == kStatusSaturation ? StatusClass::kSaturated : StatusClass::kFault;
}

const char* describe_status(std::uint32_t status) noexcept {
  if (status == 0) return "healthy";
  // The most severe detail: the highest bit other than the summary and the monitor.
  const std::uint32_t detail = status & ~(kStatusErrorSummary | kStatusMonitorLatched);
  for (int bit = 31; bit >= 0; --bit)
    if ((detail >> bit) & 1u) return kBitNames[bit];
  return (status & kStatusMonitorLatched) != 0 ? kBitNames[16] : kBitNames[31];
}

}  // namespace loadcomp::drivers::netft
