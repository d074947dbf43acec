# loadcomp::io: the configuration (YAML, parse and write), CSV logs, and the replay of a log
# through the differentiator and the contact estimator. A leaf target, never a dependency of the
# core; installed and exported. yaml-cpp stays private.
loadcomp_find("loadcomp::io (the YAML configuration)" libyaml-cpp-dev yaml-cpp)
find_package(Threads REQUIRED)

loadcomp_add_library(io
  SOURCES src/config.cpp src/config_writer.cpp src/csv.cpp src/log_format.cpp src/replay.cpp
  PUBLIC loadcomp::loadcomp
  PRIVATE yaml-cpp Threads::Threads)
