// libFuzzer target: drivers::egm::parse_robot_message on arbitrary bytes, against libprotobuf's
// EgmRobot::ParseFromArray on the same bytes. Both must accept and reject the same inputs (the
// codec may refuse more values in a repeated field than it keeps) and read the same fields.

#include <cstdint>
#include <cstdlib>
#include <span>

#include "egm.pb.h"
#include "egm_crosscheck.hpp"
#include "loadcomp/drivers/egm_protocol.hpp"

using namespace loadcomp::drivers::egm;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const google::protobuf::LogSilencer quiet;  // libprotobuf logs what it refuses
  RobotMessage m;
  const ParseError e = parse_robot_message(std::span<const std::uint8_t>(data, size), m);
  if (e == ParseError::kTooLong || e == ParseError::kTooManyValues) return 0;  // the codec's bounds
  abb::egm::EgmRobot reference;
  const bool ok = reference.ParseFromArray(data, static_cast<int>(size));
  if ((e == ParseError::kNone) != ok) std::abort();
  if (ok && crosscheck::first_difference(m, reference) != nullptr) std::abort();
  return 0;
}
