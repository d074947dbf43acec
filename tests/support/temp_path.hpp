#pragma once
/// @file A file name in the system's temporary folder, unique to a test program and its process.

#include <filesystem>
#include <string>

#include <unistd.h>

namespace loadcomp::test {

/// <tmp>/loadcomp_<program>_<pid>_<name>.
inline std::string temp_path(const std::string& program, const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("loadcomp_" + program + "_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

}  // namespace loadcomp::test
