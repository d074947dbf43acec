cmake_minimum_required(VERSION 3.25)
project(loadcomp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Payload dynamics compensation for admittance-controlled hand guiding")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CMakeDependentOption)
include(cmake/Checks.cmake)  # LOADCOMP_RT_CHECKS, LOADCOMP_SANITIZE
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The core, io and identification are always built (and installed); the other parts are
# optional. An option whose prerequisite is off is off too (cmake_dependent_option).
option(LOADCOMP_WERROR "Treat warnings as errors" OFF)
option(LOADCOMP_BUILD_SIM "Build the simulator and the log generator (sim/)" ON)
option(LOADCOMP_BUILD_BASELINE "Build the paper's KDL baseline (baseline/; orocos KDL)" ON)
cmake_dependent_option(LOADCOMP_BUILD_DEMO
  "Build the demo report's experiments (demo/; needs the simulator and the baseline)" ON
  "LOADCOMP_BUILD_SIM;LOADCOMP_BUILD_BASELINE" OFF)
cmake_dependent_option(LOADCOMP_BUILD_APPS
  "Build the command-line tool (apps/; CLI11; needs the demo)" ON "LOADCOMP_BUILD_DEMO" OFF)
cmake_dependent_option(LOADCOMP_BUILD_BENCH
  "Build the benchmarks (bench/; Google Benchmark, orocos BFL; needs the simulator and the baseline)"
  ON "LOADCOMP_BUILD_SIM;LOADCOMP_BUILD_BASELINE" OFF)
option(LOADCOMP_BUILD_DRIVERS "Build the sensor and robot drivers (drivers/, when present)" ON)
cmake_dependent_option(LOADCOMP_BUILD_EGM
  "Build the ABB EGM robot driver (needs protobuf: libprotobuf-dev, protobuf-compiler)" ON
  "LOADCOMP_BUILD_DRIVERS" OFF)
option(LOADCOMP_BUILD_TESTS "Build the tests (tests/; GoogleTest) of the parts that are built" ON)
option(LOADCOMP_FUZZ "Build the libFuzzer targets of the parsers (fuzz/; needs clang)" OFF)

# loadcomp_find(<what> <debian package> <find_package arguments...>): finds a dependency of
# <what> (a part or an LOADCOMP_BUILD_* option) or stops, naming the package to install.
macro(loadcomp_find what debian package)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    set(_loadcomp_hint "")
    if("${what}" MATCHES "^LOADCOMP_BUILD_")
      set(_loadcomp_hint ", or configure with -D${what}=OFF")
    endif()
    message(FATAL_ERROR "${what} needs ${package}: install the Debian package ${debian} "
                        "(tools/install-deps installs every dependency)${_loadcomp_hint}.")
  endif()
endmacro()

loadcomp_find("loadcomp's core" libeigen3-dev Eigen3 3.4 NO_MODULE)

# Warning flags shared by every target of the project (libraries take them as private compile
# options, so that nothing of them reaches the installed package).
set(loadcomp_warning_flags -Wall -Wextra -Wpedantic $<$<BOOL:${LOADCOMP_WERROR}>:-Werror>)
add_library(loadcomp_warnings INTERFACE)
target_compile_options(loadcomp_warnings INTERFACE ${loadcomp_warning_flags})

# loadcomp_add_library(<name> [INTERFACE] [BASE_DIR dir] SOURCES ... PUBLIC ... PRIVATE ...):
# the target loadcomp_<name> (alias and export name loadcomp::<name>) whose public headers, the
# file set HEADERS, are <BASE_DIR>/loadcomp/<name>/*.hpp (BASE_DIR: ./include).
function(loadcomp_add_library name)
  cmake_parse_arguments(ARG "INTERFACE" "BASE_DIR" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  if(NOT ARG_BASE_DIR)
    set(ARG_BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  file(GLOB headers CONFIGURE_DEPENDS ${ARG_BASE_DIR}/loadcomp/${name}/*.hpp)
  set(target loadcomp_${name})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(${target} ${ARG_SOURCES})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${target} PRIVATE ${loadcomp_warning_flags})
    if(ARG_PRIVATE)
      target_link_libraries(${target} PRIVATE ${ARG_PRIVATE})
    endif()
    set(scope PUBLIC)
  endif()
  add_library(loadcomp::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_sources(${target} ${scope} FILE_SET HEADERS BASE_DIRS ${ARG_BASE_DIR} FILES ${headers})
  target_link_libraries(${target} ${scope} ${ARG_PUBLIC})
endfunction()

# loadcomp_add_core_library(<area> [INTERFACE] SOURCES ... DEPENDS ...): one core target per
# area, headers in include/loadcomp/<area>/, Eigen only, exported as loadcomp::<area>.
function(loadcomp_add_core_library area)
  cmake_parse_arguments(ARG "INTERFACE" "" "SOURCES;DEPENDS" ${ARGN})
  set(interface "")
  if(ARG_INTERFACE)
    set(interface INTERFACE)
  endif()
  loadcomp_add_library(${area} ${interface} BASE_DIR ${PROJECT_SOURCE_DIR}/include
                       SOURCES ${ARG_SOURCES} PUBLIC Eigen3::Eigen ${ARG_DEPENDS})
  set_property(GLOBAL APPEND PROPERTY LOADCOMP_CORE_TARGETS loadcomp_${area})
endfunction()

# The core (pure Eigen), one target per area, and the umbrella target loadcomp::loadcomp.
add_subdirectory(src)
get_property(core_targets GLOBAL PROPERTY LOADCOMP_CORE_TARGETS)
add_library(loadcomp INTERFACE)
add_library(loadcomp::loadcomp ALIAS loadcomp)
target_link_libraries(loadcomp INTERFACE ${core_targets})

# Leaf targets: adapters at the edges, each depending on the core, never the other way round.
set(parts core)
add_subdirectory(io)              # configuration, CSV logs, replay of a log
add_subdirectory(identification)  # offline payload identification, its excitation
list(APPEND parts io identification)
foreach(part IN ITEMS sim baseline drivers demo apps)
  string(TOUPPER ${part} option)
  if(LOADCOMP_BUILD_${option} AND EXISTS ${PROJECT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
    list(APPEND parts ${part})
  endif()
endforeach()
if(LOADCOMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  list(APPEND parts tests)
endif()
if(LOADCOMP_BUILD_BENCH)
  add_subdirectory(bench)
  list(APPEND parts bench)
endif()
list(JOIN parts ", " parts_text)
message(STATUS "loadcomp builds: ${parts_text}")

# Install the core, io and identification as components of the package loadcomp (the
# configuration's default.yaml beside them). Each component has its own export set, so that
# find_package(loadcomp COMPONENTS ...) finds only the dependencies of what it loads.
set(install_destinations
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS loadcomp ${core_targets} EXPORT loadcompCoreTargets ${install_destinations})
install(TARGETS loadcomp_io EXPORT loadcompIoTargets ${install_destinations})
install(TARGETS loadcomp_identification EXPORT loadcompIdentificationTargets
        ${install_destinations})
foreach(component IN ITEMS Core Io Identification)
  install(EXPORT loadcomp${component}Targets NAMESPACE loadcomp::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadcomp)
endforeach()
# What a static loadcomp::io makes its users link (shared, the library carries it).
set(LOADCOMP_IO_DEPENDENCIES "")
if(NOT BUILD_SHARED_LIBS)
  set(LOADCOMP_IO_DEPENDENCIES "find_dependency(yaml-cpp)\n    find_dependency(Threads)")
endif()
configure_package_config_file(cmake/loadcompConfig.cmake.in
  ${PROJECT_BINARY_DIR}/loadcompConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadcomp)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/loadcompConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/loadcompConfig.cmake
              ${PROJECT_BINARY_DIR}/loadcompConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadcomp)
install(FILES config/default.yaml config/paper.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/loadcomp)
if(LOADCOMP_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)  # libFuzzer targets of the parsers (a clang build, see fuzz/)
endif()
