// libFuzzer target: io::parse_config on arbitrary text. The text either parses or throws
// std::invalid_argument whose message starts with the source name; a configuration that parses
// builds the real-time pipeline it describes without another error.

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "loadcomp/control/pipeline.hpp"
#include "loadcomp/io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  loadcomp::io::Config config;
  try {
    config = loadcomp::io::parse_config(text, "fuzz.yaml");
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("fuzz.yaml", 0) != 0) std::abort();
    return 0;
  }
  try {
    const loadcomp::control::Pipeline pipeline(config.pipeline_params());
  } catch (...) {
    std::abort();  // parse_config validated every block
  }
  return 0;
}
