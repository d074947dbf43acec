#include "loadcomp/drivers/netft_protocol.hpp"

#include <array>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace loadcomp::drivers::netft {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes request_bytes(Command command, std::uint32_t count) {
  std::array<std::uint8_t, kRequestSize> out{};
  encode_request(command, count, out);
  return Bytes(out.begin(), out.end());
}

TEST(NetFtProtocol, RequestsAreEightBigEndianBytes) {
  EXPECT_EQ(request_bytes(Command::kStartRealtime, 0),
            (Bytes{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(request_bytes(Command::kStop, 0),
            (Bytes{0x12, 0x34, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(request_bytes(Command::kSetSoftwareBias, 0),
            (Bytes{0x12, 0x34, 0x00, 0x42, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(request_bytes(Command::kStartBuffered, 0),
            (Bytes{0x12, 0x34, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00}));
  // Every byte of the sample count (a known driver packs bits 15..0 twice).
  EXPECT_EQ(request_bytes(Command::kStartRealtime, 0x01020304u),
            (Bytes{0x12, 0x34, 0x00, 0x02, 0x01, 0x02, 0x03, 0x04}));
}

TEST(NetFtProtocol, DecodesRequestsAndRefusesOthers) {
  Request r;
  const Bytes start{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x01, 0x00};
  ASSERT_TRUE(decode_request(start, r));
  EXPECT_EQ(r.command, 0x0002);
  EXPECT_EQ(r.sample_count, 256u);
  EXPECT_FALSE(decode_request(Bytes{0x12, 0x35, 0, 2, 0, 0, 0, 0}, r));  // header
  EXPECT_FALSE(decode_request(Bytes{0x12, 0x34, 0, 2, 0, 0, 0}, r));     // length
  EXPECT_FALSE(decode_request(Bytes{0x12, 0x34, 0, 2, 0, 0, 0, 0, 0}, r));
}

/// A record written by hand: rdt 1, ft 0xABCD, status 0x80020000, Fx −1, Fy 1 000 000,
/// Fz INT32_MIN, Tx INT32_MAX, Ty 0x01020304, Tz −2.
const Bytes kRecord = {
    0x00, 0x00, 0x00, 0x01,  0x00, 0x00, 0xAB, 0xCD,  0x80, 0x02, 0x00, 0x00,
    0xFF, 0xFF, 0xFF, 0xFF,  0x00, 0x0F, 0x42, 0x40,  0x80, 0x00, 0x00, 0x00,
    0x7F, 0xFF, 0xFF, 0xFF,  0x01, 0x02, 0x03, 0x04,  0xFF, 0xFF, 0xFF, 0xFE,
};

TEST(NetFtProtocol, DecodesAHandMadeRecord) {
  std::array<Record, kMaxRecordsPerDatagram> out{};
  ASSERT_EQ(decode_records(kRecord, out), 1u);
  EXPECT_EQ(out[0].rdt_sequence, 1u);
  EXPECT_EQ(out[0].ft_sequence, 0xABCDu);
  EXPECT_EQ(out[0].status, 0x80020000u);
  EXPECT_EQ(out[0].counts, (std::array<std::int32_t, 6>{-1, 1000000, INT32_MIN, INT32_MAX,
                                                         0x01020304, -2}));
}

TEST(NetFtProtocol, EncodesTheSameBytes) {
  Record r;
  r.rdt_sequence = 1;
  r.ft_sequence = 0xABCD;
  r.status = 0x80020000u;
  r.counts = {-1, 1000000, INT32_MIN, INT32_MAX, 0x01020304, -2};
  std::array<std::uint8_t, kRecordSize> out{};
  encode_record(r, out);
  EXPECT_EQ(Bytes(out.begin(), out.end()), kRecord);
}

TEST(NetFtProtocol, BufferedDatagramsCarryNRecords) {
  Bytes datagram;
  for (int i = 0; i < 3; ++i) datagram.insert(datagram.end(), kRecord.begin(), kRecord.end());
  datagram[36 + 3] = 2;  // the second record's rdt_sequence
  datagram[72 + 3] = 3;
  std::array<Record, kMaxRecordsPerDatagram> out{};
  ASSERT_EQ(decode_records(datagram, out), 3u);
  EXPECT_EQ(out[0].rdt_sequence, 1u);
  EXPECT_EQ(out[1].rdt_sequence, 2u);
  EXPECT_EQ(out[2].rdt_sequence, 3u);
  EXPECT_EQ(out[2].counts[1], 1000000);
}

TEST(NetFtProtocol, RefusesLengthsThatAreNotWholeRecords) {
  std::array<Record, kMaxRecordsPerDatagram> out{};
  out[0].rdt_sequence = 77;
  for (const std::size_t n : {std::size_t{0}, std::size_t{35}, std::size_t{37}, std::size_t{71},
                              kRecordSize * (kMaxRecordsPerDatagram + 1)}) {
    const Bytes datagram(n, 0xAA);
    EXPECT_EQ(decode_records(datagram, out), 0u) << n;
  }
  EXPECT_EQ(out[0].rdt_sequence, 77u);  // untouched
  EXPECT_EQ(decode_records(Bytes(kRecordSize * kMaxRecordsPerDatagram, 0), out),
            kMaxRecordsPerDatagram);
}

TEST(NetFtProtocol, SequenceDifferenceIsSignedAndWraps) {
  EXPECT_EQ(sequence_difference(5, 4), 1);
  EXPECT_EQ(sequence_difference(4, 5), -1);  // reordered: not 4294967295
  EXPECT_EQ(sequence_difference(4, 4), 0);
  EXPECT_EQ(sequence_difference(2, 0xFFFFFFFFu), 3);  // across the wrap
  EXPECT_EQ(sequence_difference(0xFFFFFFFFu, 2), -3);
}

TEST(NetFtProtocol, StatusWordsAreClassified) {
  EXPECT_EQ(classify_status(0), StatusClass::kHealthy);
  EXPECT_EQ(classify_status(0x00010000u), StatusClass::kWarning);  // threshold monitor
  EXPECT_EQ(classify_status(0x80010000u), StatusClass::kWarning);
  EXPECT_EQ(classify_status(0x00020000u), StatusClass::kSaturated);
  EXPECT_EQ(classify_status(0x80020000u), StatusClass::kSaturated);
  EXPECT_EQ(classify_status(0x80030000u), StatusClass::kSaturated);
  EXPECT_EQ(classify_status(0x80000000u), StatusClass::kFault);  // summary without detail
  EXPECT_EQ(classify_status(0x40000000u), StatusClass::kFault);  // CPU / RAM
  EXPECT_EQ(classify_status(0x80020004u), StatusClass::kFault);  // saturation and temperature
  EXPECT_EQ(classify_status(0x00000002u), StatusClass::kFault);  // HTTP
  EXPECT_STREQ(describe_status(0), "healthy");
  EXPECT_STREQ(describe_status(0x80020000u), "transducer saturation or A/D error");
  EXPECT_STREQ(describe_status(0x80010000u), "threshold monitor latched");
  EXPECT_STREQ(describe_status(0x80000000u), "error summary");
  EXPECT_STREQ(describe_status(0xC0000004u), "CPU or RAM");
}

}  // namespace
}  // namespace loadcomp::drivers::netft
