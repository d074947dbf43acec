cmake_minimum_required(VERSION 3.25)
project(loadcomp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Payload dynamics compensation for admittance-controlled hand guiding")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LOADCOMP_WERROR "Treat warnings as errors" OFF)
option(LOADCOMP_BUILD_TESTS "Build the tests" ON)
option(LOADCOMP_BUILD_BENCH "Build the benchmarks" ON)
option(LOADCOMP_BUILD_APPS "Build the command-line tool" ON)
include(cmake/Checks.cmake)  # LOADCOMP_RT_CHECKS, LOADCOMP_SANITIZE

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Warning flags shared by every target of the project.
add_library(loadcomp_warnings INTERFACE)
target_compile_options(loadcomp_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${LOADCOMP_WERROR}>:-Werror>)

# loadcomp_add_core_library(<area> [INTERFACE] SOURCES ... DEPENDS ...): one core target per
# area, Eigen only, exported as loadcomp::<area>.
function(loadcomp_add_core_library area)
  cmake_parse_arguments(ARG "INTERFACE" "" "SOURCES;DEPENDS" ${ARGN})
  if(ARG_INTERFACE)
    add_library(loadcomp_${area} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(loadcomp_${area} ${ARG_SOURCES})
    set_target_properties(loadcomp_${area} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_link_libraries(loadcomp_${area} PRIVATE $<BUILD_INTERFACE:loadcomp_warnings>)
    set(scope PUBLIC)
  endif()
  add_library(loadcomp::${area} ALIAS loadcomp_${area})
  set_target_properties(loadcomp_${area} PROPERTIES EXPORT_NAME ${area})
  target_include_directories(loadcomp_${area} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(loadcomp_${area} ${scope} Eigen3::Eigen ${ARG_DEPENDS})
  set_property(GLOBAL APPEND PROPERTY LOADCOMP_CORE_TARGETS loadcomp_${area})
endfunction()

# Core (pure Eigen), one target per area.
add_subdirectory(src)

# Umbrella target.
get_property(core_targets GLOBAL PROPERTY LOADCOMP_CORE_TARGETS)
add_library(loadcomp INTERFACE)
add_library(loadcomp::loadcomp ALIAS loadcomp)
target_link_libraries(loadcomp INTERFACE ${core_targets})

# Leaf targets: adapters at the edges.
add_subdirectory(io)              # YAML configuration, CSV logs
add_subdirectory(identification)  # offline payload identification and its excitation
add_subdirectory(sim)       # test trajectories and the simulator
add_subdirectory(baseline)  # the paper's KDL numerical-differentiation baseline
if(LOADCOMP_BUILD_APPS)
  add_subdirectory(apps)
endif()

# Install and export the core and the configuration loader.
install(DIRECTORY include/ io/include/ identification/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS loadcomp ${core_targets} loadcomp_io loadcomp_identification EXPORT loadcompTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT loadcompTargets NAMESPACE loadcomp::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadcomp)
configure_package_config_file(cmake/loadcompConfig.cmake.in
  ${PROJECT_BINARY_DIR}/loadcompConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadcomp)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/loadcompConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/loadcompConfig.cmake
              ${PROJECT_BINARY_DIR}/loadcompConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/loadcomp)
install(FILES config/default.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/loadcomp)

if(LOADCOMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LOADCOMP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
