// libFuzzer target: drivers::rsi::parse_sensor_message (the emulated robot's side) on arbitrary
// bytes, with the stop flag as an element and as an attribute. A reply that parses is written
// back (encode_sensor_message) and must parse to the same correction, flag and IPOC.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "loadcomp/drivers/rsi_protocol.hpp"

using namespace loadcomp::drivers::rsi;

namespace {
void check(bool condition) {
  if (!condition) std::abort();
}

void round_trip(std::string_view text, std::string_view stop_tag) {
  SensorMessage m;
  if (parse_sensor_message(text, "RKorr", stop_tag, m) != ParseError::kNone) return;
  check(m.ipoc.length > 0);
  if (!m.has_correction) return;
  std::array<char, 4096> out{};
  const std::size_t n = encode_sensor_message({"ImFree", "RKorr", stop_tag, 9}, m.correction,
                                              m.stop, m.ipoc, out);
  if (n == 0) return;
  SensorMessage back;
  check(parse_sensor_message(std::string_view(out.data(), n), "RKorr", stop_tag, back) ==
        ParseError::kNone);
  check(back.has_correction && back.ipoc.value == m.ipoc.value);
  check(back.has_stop == !stop_tag.empty() && back.stop == (m.stop && !stop_tag.empty()));
  for (std::size_t i = 0; i < 6; ++i)
    check(std::abs(back.correction[i] - m.correction[i]) <= 1e-9 + 1e-15 * std::abs(m.correction[i]));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  round_trip(text, "");
  round_trip(text, "Stop");
  round_trip(text, "Stop.S");
  return 0;
}
