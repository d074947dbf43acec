// libFuzzer target: drivers::rsi::parse_robot_message on arbitrary bytes. A datagram that parses
// is written back (encode_robot_message) and must parse to the same message.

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
template <std::size_t N>
void check_close(const std::array<double, N>& a, const std::array<double, N>& b) {
  for (std::size_t i = 0; i < N; ++i) check(std::abs(a[i] - b[i]) <= 1e-9 + 1e-15 * std::abs(a[i]));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  RobotMessage m;
  if (parse_robot_message(std::string_view(reinterpret_cast<const char*>(data), size), m) !=
      ParseError::kNone)
    return 0;
  check(m.ipoc.length > 0 && m.ipoc.length <= kMaxIpocDigits);
  std::array<char, 4096> out{};
  const std::size_t n = encode_robot_message(m, 9, out);
  if (n == 0) return 0;  // values too long for the buffer at 9 decimals
  RobotMessage back;
  check(parse_robot_message(std::string_view(out.data(), n), back) == ParseError::kNone);
  check(back.ipoc.value == m.ipoc.value && back.ipoc.text() == m.ipoc.text());
  check(back.has_rist == m.has_rist && back.has_rsol == m.has_rsol &&
        back.has_aipos == m.has_aipos && back.has_delay == m.has_delay &&
        back.has_digin == m.has_digin);
  if (m.has_rist) check_close(m.rist, back.rist);
  if (m.has_rsol) check_close(m.rsol, back.rsol);
  if (m.has_aipos) check_close(m.aipos, back.aipos);
  if (m.has_delay) check(m.delay == back.delay);
  if (m.has_digin) check(m.digin == back.digin);
  return 0;
}
