// libFuzzer target: drivers::netft::decode_records on arbitrary bytes. A datagram that decodes
// is re-encoded record by record and must give back the same bytes.

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "loadcomp/drivers/netft_protocol.hpp"

using namespace loadcomp::drivers::netft;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::array<Record, kMaxRecordsPerDatagram> records{};
  const std::size_t n = decode_records(std::span<const std::uint8_t>(data, size), records);
  if (n == 0) {
    if (size != 0 && size % kRecordSize == 0 && size / kRecordSize <= kMaxRecordsPerDatagram)
      std::abort();  // a whole number of records must decode
    return 0;
  }
  if (n * kRecordSize != size) std::abort();
  for (std::size_t r = 0; r < n; ++r) {
    std::array<std::uint8_t, kRecordSize> bytes{};
    encode_record(records[r], bytes);
    if (std::memcmp(bytes.data(), data + r * kRecordSize, kRecordSize) != 0) std::abort();
    classify_status(records[r].status);
    if (describe_status(records[r].status) == nullptr) std::abort();
  }
  return 0;
}
