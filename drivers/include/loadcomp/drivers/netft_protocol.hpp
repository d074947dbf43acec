#pragma once
/// @file ATI Net F/T (also Axia80, NetBox) Raw Data Transfer (RDT) over UDP: the byte layout of
/// requests and records, and the meaning of the status word (docs/drivers.md, "ATI Net F/T",
/// lists the sources and the decisions).
///
/// Everything on the wire is big-endian. Codecs take and give bytes, never allocate, never throw.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace loadcomp::drivers::netft {

inline constexpr int kRdtPort = 49152;
inline constexpr std::uint16_t kCommandHeader = 0x1234;
inline constexpr std::size_t kRequestSize = 8;
inline constexpr std::size_t kRecordSize = 36;
/// Most records in one datagram (buffered mode, comrdtbsiz ≤ 40).
inline constexpr std::size_t kMaxRecordsPerDatagram = 40;
inline constexpr std::size_t kMaxDatagramSize = kRecordSize * kMaxRecordsPerDatagram;

/// RDT commands (request bytes 2–3).
enum class Command : std::uint16_t {
  kStop = 0x0000,
  kStartRealtime = 0x0002,   ///< one record per datagram
  kStartBuffered = 0x0003,   ///< comrdtbsiz records per datagram
  kStartMultiUnit = 0x0004,  ///< synchronised streaming of several units
  kResetThresholdLatch = 0x0041,
  kSetSoftwareBias = 0x0042,  ///< the current reading becomes zero
};

/// A request (host → sensor): u16 0x1234, u16 command, u32 sample count (0 = until stopped).
struct Request {
  std::uint16_t command = 0;
  std::uint32_t sample_count = 0;
};

/// One RDT record (sensor → host), 36 bytes: u32 rdt_sequence (counts the records of this
/// request stream: loss and order), u32 ft_sequence (the device's internal sample counter),
/// u32 status, then Fx Fy Fz Tx Ty Tz as i32 counts.
struct Record {
  std::uint32_t rdt_sequence = 0;
  std::uint32_t ft_sequence = 0;
  std::uint32_t status = 0;
  std::array<std::int32_t, 6> counts{};
};

/// Writes the 8-byte request.
void encode_request(Command command, std::uint32_t sample_count,
                    std::span<std::uint8_t, kRequestSize> out) noexcept;
/// Reads a request; false unless exactly 8 bytes starting with 0x1234.
bool decode_request(std::span<const std::uint8_t> datagram, Request& out) noexcept;

/// Writes one record.
void encode_record(const Record& record, std::span<std::uint8_t, kRecordSize> out) noexcept;
/// Decodes a datagram of N records into out[0, N) and returns N; returns 0 (out untouched)
/// unless the length is a positive multiple of 36 of at most 40 records.
std::size_t decode_records(std::span<const std::uint8_t> datagram,
                           std::span<Record, kMaxRecordsPerDatagram> out) noexcept;

/// How far `newer` is after `older` in a wrapping u32 sequence: the int32 difference, so that a
/// reordered (older) record is negative instead of about 4e9.
constexpr std::int32_t sequence_difference(std::uint32_t newer, std::uint32_t older) noexcept {
  return static_cast<std::int32_t>(newer - older);
}

/// Status word bits.
inline constexpr std::uint32_t kStatusErrorSummary = 0x80000000u;  ///< bit 31
inline constexpr std::uint32_t kStatusMonitorLatched = 0x00010000u; ///< bit 16: threshold monitor
inline constexpr std::uint32_t kStatusSaturation = 0x00020000u;    ///< bit 17: saturation or A/D error

/// What a status word means for the sample it comes with.
enum class StatusClass {
  kHealthy,    ///< 0
  kWarning,    ///< only the threshold monitor latched (0x00010000, 0x80010000): the sample is good
  kSaturated,  ///< bit 17 (with or without 31, 16): the sample is not to be trusted; it may pass
  kFault,      ///< any other bit, or bit 31 alone: a hardware or configuration fault
};

StatusClass classify_status(std::uint32_t status) noexcept;
/// The most severe bit's meaning, for messages ("transducer saturation or A/D error", …);
/// "healthy" for 0.
const char* describe_status(std::uint32_t status) noexcept;

}  // namespace loadcomp::drivers::netft
