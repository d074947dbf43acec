# Offline payload identification: the excitation motion to run on the robot and the batch fit of
# the load from the log of it. A leaf target on top of the core (estimation's smoother, load's
# regressor); installed and exported as loadcomp::identification.
add_library(loadcomp_identification src/batch_identification.cpp src/excitation.cpp)
add_library(loadcomp::identification ALIAS loadcomp_identification)
set_target_properties(loadcomp_identification PROPERTIES EXPORT_NAME identification
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(loadcomp_identification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(loadcomp_identification PUBLIC loadcomp::load loadcomp::estimation
                      loadcomp::trajectory PRIVATE $<BUILD_INTERFACE:loadcomp_warnings>)
