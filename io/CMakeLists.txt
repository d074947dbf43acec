# The configuration loader: a leaf target, never a dependency of the core. Installed and exported
# as loadcomp::io; yaml-cpp stays private (the installed package finds it for the link step).
find_package(yaml-cpp REQUIRED)

add_library(loadcomp_io src/config.cpp)
add_library(loadcomp::io ALIAS loadcomp_io)
set_target_properties(loadcomp_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_include_directories(loadcomp_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(loadcomp_io PUBLIC loadcomp::loadcomp
                      PRIVATE yaml-cpp $<BUILD_INTERFACE:loadcomp_warnings>)
