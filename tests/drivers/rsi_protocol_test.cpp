#include "loadcomp/drivers/rsi_protocol.hpp"

#include <array>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace loadcomp::drivers::rsi {
namespace {

/// A datagram as a KR C4 sends it with DEF_RIst, DEF_RSol, DEF_AIPos, DEF_ASPos and DEF_Delay in
/// its SEND list (Precision 4), the IPOC beyond 2³².
const std::string kRob =
    "<Rob Type=\"KUKA\">"
    "<RIst X=\"500.1234\" Y=\"-0.5000\" Z=\"400.0000\" A=\"180.0000\" B=\"-0.0001\" C=\"179.9999\" />"
    "<RSol X=\"500.0000\" Y=\"0.0000\" Z=\"400.0000\" A=\"180.0000\" B=\"0.0000\" C=\"180.0000\" />"
    "<AIPos A1=\"0.0000\" A2=\"-90.0000\" A3=\"90.0000\" A4=\"0.0000\" A5=\"90.0000\" A6=\"0.0000\" />"
    "<ASPos A1=\"0.0000\" A2=\"-90.0000\" A3=\"90.0000\" A4=\"0.0000\" A5=\"90.0000\" A6=\"0.0000\" />"
    "<Delay D=\"3\" />"
    "<IPOC>4294968296</IPOC>"
    "</Rob>";

TEST(RsiProtocol, ParsesARobotDatagram) {
  RobotMessage m;
  ASSERT_EQ(parse_robot_message(kRob, m), ParseError::kNone);
  ASSERT_TRUE(m.has_rist);
  EXPECT_EQ(m.rist, (Cartesian{500.1234, -0.5, 400.0, 180.0, -0.0001, 179.9999}));
  ASSERT_TRUE(m.has_rsol);
  EXPECT_EQ(m.rsol, (Cartesian{500.0, 0.0, 400.0, 180.0, 0.0, 180.0}));
  ASSERT_TRUE(m.has_aipos);
  EXPECT_EQ(m.aipos, (Axes{0.0, -90.0, 90.0, 0.0, 90.0, 0.0}));
  ASSERT_TRUE(m.has_delay);
  EXPECT_EQ(m.delay, 3);
  EXPECT_FALSE(m.has_digin);
  EXPECT_EQ(m.ipoc.value, 4294968296ull);
  EXPECT_EQ(m.ipoc.text(), "4294968296");
}

TEST(RsiProtocol, AcceptsWhatWellFormedSendersVary) {
  // Declaration, comments, attribute order, single quotes, blanks, TYPE spelled by a simulator,
  // nested unknown elements, element text around children, trailing NUL padding, leading zeros
  // and '+' signs.
  const std::string text = std::string(
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<!-- robot -->\n"
      "<Rob TYPE='KUKA'>\n"
      "  <IPOC> 00042 </IPOC>\n"
      "  <Ext><Deep a=\"1\">x</Deep></Ext>\n"
      "  <RIst C='3' B = \"2\" A=\"1\"  Z='+0.5' Y=\"-1e-3\" X=\"7\"/>\n"
      "  <!-- a comment between elements -->\n"
      "  <Digin> 5 </Digin>\n"
      "</Rob>\n") + std::string(2, '\0');
  RobotMessage m;
  ASSERT_EQ(parse_robot_message(text, m), ParseError::kNone);
  EXPECT_EQ(m.rist, (Cartesian{7.0, -1e-3, 0.5, 1.0, 2.0, 3.0}));
  EXPECT_EQ(m.ipoc.value, 42u);
  EXPECT_EQ(m.ipoc.text(), "00042");  // echoed as received
  EXPECT_TRUE(m.has_digin);
  EXPECT_EQ(m.digin, 5);
  EXPECT_FALSE(m.has_aipos);
  EXPECT_FALSE(m.has_delay);
}

TEST(RsiProtocol, LargestIpocIsExact) {
  RobotMessage m;
  ASSERT_EQ(parse_robot_message("<Rob><IPOC>18446744073709551615</IPOC></Rob>", m),
            ParseError::kNone);
  EXPECT_EQ(m.ipoc.value, 18446744073709551615ull);
  EXPECT_EQ(m.ipoc.text(), "18446744073709551615");
}

struct Bad {
  const char* xml;
  ParseError error;
};

class RsiRejects : public testing::TestWithParam<Bad> {};

TEST_P(RsiRejects, NamingWhy) {
  RobotMessage m;
  EXPECT_EQ(parse_robot_message(GetParam().xml, m), GetParam().error) << GetParam().xml;
}

INSTANTIATE_TEST_SUITE_P(
    RsiProtocol, RsiRejects,
    testing::Values(
        Bad{"", ParseError::kSyntax}, Bad{"Rob", ParseError::kSyntax},
        Bad{"<Rob><IPOC>1</IPOC>", ParseError::kSyntax},  // not closed
        Bad{"<Rob><IPOC>1</IPOC></Robot>", ParseError::kSyntax},
        Bad{"<Rob><IPOC>1</IPOC></Rob><Rob/>", ParseError::kSyntax},  // two roots
        Bad{"<Rob><IPOC>1</IPOC></Rob>junk", ParseError::kSyntax},
        Bad{"<Rob X=\"1\" X=\"2\"><IPOC>1</IPOC></Rob>", ParseError::kSyntax},  // attribute twice
        Bad{"<Rob><RIst X=\"1\"Y=\"2\"/><IPOC>1</IPOC></Rob>", ParseError::kSyntax},
        Bad{"<Rob><RIst X=1/><IPOC>1</IPOC></Rob>", ParseError::kSyntax},
        Bad{"<Rob><IPOC>1&amp;</IPOC></Rob>", ParseError::kSyntax},  // no entities
        Bad{"<Rob><![CDATA[x]]><IPOC>1</IPOC></Rob>", ParseError::kSyntax},
        Bad{"<!-- never closed <Rob><IPOC>1</IPOC></Rob>", ParseError::kSyntax},
        Bad{"<Sen Type=\"ImFree\"><IPOC>1</IPOC></Sen>", ParseError::kWrongRoot},
        Bad{"<Rob><a><b><c><d><e><f><g><h/></g></f></e></d></c></b></a><IPOC>1</IPOC></Rob>",
            ParseError::kTooManyElements},
        Bad{"<Rob Type=\"KUKA\"><RIst X=\"1\" Y=\"2\" Z=\"3\" A=\"4\" B=\"5\"/><IPOC>1</IPOC></Rob>",
            ParseError::kMissingAttribute},
        Bad{"<Rob><RIst X=\"1,5\" Y=\"2\" Z=\"3\" A=\"4\" B=\"5\" C=\"6\"/><IPOC>1</IPOC></Rob>",
            ParseError::kBadNumber},  // decimal comma
        Bad{"<Rob><RIst X=\"nan\" Y=\"2\" Z=\"3\" A=\"4\" B=\"5\" C=\"6\"/><IPOC>1</IPOC></Rob>",
            ParseError::kBadNumber},
        Bad{"<Rob><RIst X=\"1e999\" Y=\"2\" Z=\"3\" A=\"4\" B=\"5\" C=\"6\"/><IPOC>1</IPOC></Rob>",
            ParseError::kBadNumber},
        Bad{"<Rob><Delay D=\"1.5\"/><IPOC>1</IPOC></Rob>", ParseError::kBadNumber},
        Bad{"<Rob><IPOC>1</IPOC><IPOC>2</IPOC></Rob>", ParseError::kDuplicateElement},
        Bad{"<Rob><RIst X=\"1\" Y=\"2\" Z=\"3\" A=\"4\" B=\"5\" C=\"6\"/>"
            "<RIst X=\"1\" Y=\"2\" Z=\"3\" A=\"4\" B=\"5\" C=\"6\"/><IPOC>1</IPOC></Rob>",
            ParseError::kDuplicateElement},
        Bad{"<Rob Type=\"KUKA\"></Rob>", ParseError::kMissingIpoc},
        Bad{"<Rob><IPOC></IPOC></Rob>", ParseError::kBadIpoc},
        Bad{"<Rob><IPOC>-4</IPOC></Rob>", ParseError::kBadIpoc},
        Bad{"<Rob><IPOC>12a</IPOC></Rob>", ParseError::kBadIpoc},
        Bad{"<Rob><IPOC>18446744073709551616</IPOC></Rob>", ParseError::kBadIpoc},  // 2⁶⁴
        Bad{"<Rob><IPOC>123456789012345678901</IPOC></Rob>", ParseError::kBadIpoc}));

TEST(RsiProtocol, RefusesADatagramBeyondTheBuffer) {
  const std::string big = "<Rob><IPOC>1</IPOC>" + std::string(kMaxDatagramSize, ' ') + "</Rob>";
  RobotMessage m;
  EXPECT_EQ(parse_robot_message(big, m), ParseError::kTooLong);
}

std::string encode(const SenFormat& format, const Cartesian& c, bool stop, std::uint64_t ipoc) {
  std::array<char, 512> out{};
  const std::size_t n = encode_sensor_message(format, c, stop, Ipoc::from_value(ipoc), out);
  return std::string(out.data(), n);
}

TEST(RsiProtocol, WritesTheReplyByteForByte) {
  EXPECT_EQ(encode({}, {1.23456, -0.00006, -0.00001, 90.0, -45.5, 0.0}, false, 4294968296ull),
            "<Sen Type=\"ImFree\"><RKorr X=\"1.2346\" Y=\"-0.0001\" Z=\"0.0000\" A=\"90.0000\" "
            "B=\"-45.5000\" C=\"0.0000\" /><IPOC>4294968296</IPOC></Sen>");
  SenFormat f{"Loadcomp", "Corr", "Stop", 2};
  EXPECT_EQ(encode(f, {0, 0, 0, 0, 0, -0.0}, true, 7),
            "<Sen Type=\"Loadcomp\"><Corr X=\"0.00\" Y=\"0.00\" Z=\"0.00\" A=\"0.00\" B=\"0.00\" "
            "C=\"0.00\" /><Stop>1</Stop><IPOC>7</IPOC></Sen>");
  f.stop_tag = "Stop.S";
  EXPECT_EQ(encode(f, {0, 0, 0, 0, 0, 0}, false, 7),
            "<Sen Type=\"Loadcomp\"><Corr X=\"0.00\" Y=\"0.00\" Z=\"0.00\" A=\"0.00\" B=\"0.00\" "
            "C=\"0.00\" /><Stop S=\"0\" /><IPOC>7</IPOC></Sen>");
}

TEST(RsiProtocol, EchoesTheIpocText) {
  RobotMessage m;
  ASSERT_EQ(parse_robot_message("<Rob><IPOC>000123</IPOC></Rob>", m), ParseError::kNone);
  std::array<char, 256> out{};
  const std::size_t n = encode_sensor_message({}, {}, false, m.ipoc, out);
  EXPECT_NE(std::string(out.data(), n).find("<IPOC>000123</IPOC>"), std::string::npos);
}

TEST(RsiProtocol, ReplyRefusesTooSmallBuffersAndNonFiniteValues) {
  std::array<char, 40> small{};
  EXPECT_EQ(encode_sensor_message({}, {}, false, Ipoc::from_value(1), small), 0u);
  std::array<char, 512> out{};
  EXPECT_EQ(encode_sensor_message({}, {0, 0, std::numeric_limits<double>::infinity(), 0, 0, 0},
                                  false, Ipoc::from_value(1), out),
            0u);
  EXPECT_EQ(encode_sensor_message({}, {}, false, Ipoc{}, out), 0u);  // no IPOC
}

TEST(RsiProtocol, TheRobotReadsTheReplyBack) {
  const std::string reply = encode({"ImFree", "RKorr", "Stop", 4},
                                   {1.5, -2.25, 0.0001, 0.5, -0.5, 10.0}, true, 4294968300ull);
  SensorMessage m;
  ASSERT_EQ(parse_sensor_message(reply, "RKorr", "Stop", m), ParseError::kNone);
  EXPECT_EQ(m.type_text(), "ImFree");
  ASSERT_TRUE(m.has_correction);
  EXPECT_EQ(m.correction, (Cartesian{1.5, -2.25, 0.0001, 0.5, -0.5, 10.0}));
  EXPECT_TRUE(m.has_stop);
  EXPECT_TRUE(m.stop);
  EXPECT_EQ(m.ipoc.value, 4294968300ull);
  // Without the stop tag the element is unknown, hence skipped; another tag is not read.
  ASSERT_EQ(parse_sensor_message(reply, "RKorr", "", m), ParseError::kNone);
  EXPECT_FALSE(m.has_stop);
  ASSERT_EQ(parse_sensor_message(reply, "AK", "", m), ParseError::kNone);
  EXPECT_FALSE(m.has_correction);
  EXPECT_EQ(parse_sensor_message("<Rob><IPOC>1</IPOC></Rob>", "RKorr", "", m),
            ParseError::kWrongRoot);
  EXPECT_EQ(parse_sensor_message("<Sen><Stop S=\"1\"/><IPOC>1</IPOC></Sen>", "RKorr", "Stop.T", m),
            ParseError::kMissingAttribute);
}

TEST(RsiProtocol, AReplyWithoutTypeParsesWithAnEmptyType) {
  // Found by fuzzing: an absent attribute is an empty view (no copy from it).
  SensorMessage m;
  ASSERT_EQ(parse_sensor_message("<Sen><RKorr X=\"1\" Y=\"2\" Z=\"3\" A=\"4\" B=\"5\" C=\"6\"/>"
                                 "<IPOC>9</IPOC></Sen>",
                                 "RKorr", "", m),
            ParseError::kNone);
  EXPECT_EQ(m.type_text(), "");
  EXPECT_EQ(m.correction, (Cartesian{1, 2, 3, 4, 5, 6}));
  std::array<char, 256> out{};
  const std::size_t n = encode_sensor_message({"", "RKorr", "", 1}, m.correction, false, m.ipoc, out);
  EXPECT_EQ(std::string(out.data(), n),
            "<Sen Type=\"\"><RKorr X=\"1.0\" Y=\"2.0\" Z=\"3.0\" A=\"4.0\" B=\"5.0\" C=\"6.0\" />"
            "<IPOC>9</IPOC></Sen>");
}

TEST(RsiProtocol, RobotDatagramsRoundTrip) {
  RobotMessage m;
  m.ipoc = Ipoc::from_value(4294967296ull + 4);
  m.has_rist = true;
  m.rist = {500.12346, -0.5, 400.0, 179.99999, -0.00004, 0.0};
  m.has_delay = true;
  m.delay = 12;
  std::array<char, 1024> out{};
  const std::size_t n = encode_robot_message(m, 4, out);
  ASSERT_GT(n, 0u);
  EXPECT_EQ(std::string(out.data(), n),
            "<Rob Type=\"KUKA\"><RIst X=\"500.1235\" Y=\"-0.5000\" Z=\"400.0000\" A=\"180.0000\" "
            "B=\"0.0000\" C=\"0.0000\" /><Delay D=\"12\" /><IPOC>4294967300</IPOC></Rob>");
  RobotMessage back;
  ASSERT_EQ(parse_robot_message(std::string_view(out.data(), n), back), ParseError::kNone);
  EXPECT_EQ(back.rist, (Cartesian{500.1235, -0.5, 400.0, 180.0, 0.0, 0.0}));
  EXPECT_EQ(back.delay, 12);
  EXPECT_EQ(back.ipoc.value, m.ipoc.value);
}

}  // namespace
}  // namespace loadcomp::drivers::rsi
