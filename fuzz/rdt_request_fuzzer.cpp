// libFuzzer target: drivers::netft::decode_request (the emulated sensor's side) on arbitrary
// bytes. A request that decodes is re-encoded and must give back the same bytes.

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "loadcomp/drivers/netft_protocol.hpp"

using namespace loadcomp::drivers::netft;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Request request;
  if (!decode_request(std::span<const std::uint8_t>(data, size), request)) return 0;
  if (size != kRequestSize) std::abort();
  std::array<std::uint8_t, kRequestSize> bytes{};
  encode_request(static_cast<Command>(request.command), request.sample_count, bytes);
  if (std::memcmp(bytes.data(), data, kRequestSize) != 0) std::abort();
  return 0;
}
