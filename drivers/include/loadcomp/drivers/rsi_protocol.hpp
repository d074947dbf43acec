#pragma once
/// @file KUKA RobotSensorInterface, Ethernet RSI: the XML datagrams exchanged once per
/// interpolation cycle (docs/drivers.md, "KUKA RSI", lists the sources and decisions).
///
///   robot → PC  <Rob Type="KUKA"><RIst X=".." Y=".." Z=".." A=".." B=".." C=".."/>
///                 [<RSol …/>] [<AIPos A1=".." … A6=".."/>] [<Delay D="n"/>] [<Digin>n</Digin>]
///                 <IPOC>n</IPOC></Rob>
///   PC → robot  <Sen Type="ImFree"><RKorr X=".." … C=".."/>[<Stop>0</Stop>]<IPOC>n</IPOC></Sen>
///
/// Positions are in mm, angles in degrees (A about z, B about y′, C about x″), decimal point.
/// IPOC is the robot's cycle stamp in ms; it exceeds 2³² and must be echoed byte for byte, so
/// the parser keeps its text. The parsers accept elements and attributes in any order, either
/// quote, an XML declaration, comments and unknown elements (skipped), and reject anything that is
/// not well-formed. Codecs never allocate and never throw (fixed arrays, std::from_chars and
/// std::to_chars); a document is at most kMaxDatagramSize bytes, kMaxElements elements.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace loadcomp::drivers::rsi {

inline constexpr std::size_t kMaxDatagramSize = 8192;
inline constexpr std::size_t kMaxElements = 64;
inline constexpr std::size_t kMaxIpocDigits = 20;  ///< 2⁶⁴ − 1 has 20 digits

/// X, Y, Z (mm) and A, B, C (deg), in this order.
using Cartesian = std::array<double, 6>;
/// A1 … A6 (deg).
using Axes = std::array<double, 6>;

/// The IPOC as received: its value and its exact text.
struct Ipoc {
  std::uint64_t value = 0;
  std::array<char, kMaxIpocDigits> digits{};
  std::uint8_t length = 0;

  std::string_view text() const noexcept { return {digits.data(), length}; }
  /// The decimal text of value.
  static Ipoc from_value(std::uint64_t value) noexcept;
};

/// A <Rob> datagram. An element the robot's SEND list leaves out has has_* false.
struct RobotMessage {
  Ipoc ipoc;
  bool has_rist = false;
  Cartesian rist{};  ///< actual TCP pose in the base frame (feedback)
  bool has_rsol = false;
  Cartesian rsol{};  ///< programmed TCP pose (never includes the corrections)
  bool has_aipos = false;
  Axes aipos{};      ///< actual axis angles
  bool has_delay = false;
  std::int64_t delay = 0;  ///< the robot's count of late replies
  bool has_digin = false;
  std::int64_t digin = 0;  ///< <Digin>: digital inputs as an integer
};

/// A <Sen> datagram as the robot reads it.
struct SensorMessage {
  Ipoc ipoc;
  std::array<char, 32> type{};  ///< the Type attribute, truncated to 31 characters
  std::uint8_t type_length = 0;
  bool has_correction = false;
  Cartesian correction{};
  bool has_stop = false;
  bool stop = false;

  std::string_view type_text() const noexcept { return {type.data(), type_length}; }
};

enum class ParseError : std::uint8_t {
  kNone,
  kTooLong,           ///< more than kMaxDatagramSize bytes
  kSyntax,            ///< not well-formed XML (or an entity, CDATA, DOCTYPE)
  kTooManyElements,   ///< more than kMaxElements elements, or nested deeper than 8
  kWrongRoot,         ///< the root element is not <Rob> (robot) / <Sen> (sensor)
  kDuplicateElement,  ///< a known element twice
  kMissingAttribute,  ///< a known element without one of its attributes
  kBadNumber,         ///< a value that is not a finite number (or an integer where one is due)
  kMissingIpoc,       ///< no <IPOC>
  kBadIpoc,           ///< an IPOC that is not 1 to 20 digits or exceeds 2⁶⁴ − 1
};

const char* to_string(ParseError error) noexcept;

/// Parses a robot datagram; on error `out` is unspecified.
ParseError parse_robot_message(std::string_view xml, RobotMessage& out) noexcept;

/// The shape of the replies, from the robot's ETHERNET configuration.
struct SenFormat {
  std::string_view type = "ImFree";           ///< SENTYPE
  std::string_view correction_tag = "RKorr";  ///< RECEIVE tags <tag>.X … <tag>.C
  std::string_view stop_tag;                  ///< "" none, "Stop" → <Stop>0</Stop>, "Stop.S" → <Stop S="0"/>
  int precision = 4;                          ///< decimals of the correction, 1…9
};

/// Writes a <Sen> reply and returns its length, or 0 when `out` is too small or a correction is
/// not finite. A value that rounds to zero is written without sign.
std::size_t encode_sensor_message(const SenFormat& format, const Cartesian& correction,
                                  bool stop, const Ipoc& ipoc, std::span<char> out) noexcept;

/// Parses a reply as the robot does: the root must be <Sen>; the correction is read from
/// correction_tag's X … C attributes and the stop flag from stop_tag (when not empty).
ParseError parse_sensor_message(std::string_view xml, std::string_view correction_tag,
                                std::string_view stop_tag, SensorMessage& out) noexcept;

/// Writes a <Rob> datagram with the elements whose has_* is set, values with `precision`
/// decimals (the ETHERNET object's Precision). Returns its length, 0 when `out` is too small.
std::size_t encode_robot_message(const RobotMessage& message, int precision,
                                 std::span<char> out) noexcept;

}  // namespace loadcomp::drivers::rsi
