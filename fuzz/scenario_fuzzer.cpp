// libFuzzer target: sim::parse_scenario on arbitrary text. The text either parses or throws
// std::invalid_argument whose message starts with the source name; a scenario that parses has
// validated closed-loop parameters.

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "loadcomp/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const loadcomp::sim::Scenario scenario = loadcomp::sim::parse_scenario(text, "fuzz.yaml");
    try {
      scenario.loop.validate();
    } catch (...) {
      std::abort();  // parse_scenario validated the parameters
    }
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("fuzz.yaml", 0) != 0) std::abort();
  }
  return 0;
}
