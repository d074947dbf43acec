# The simulator and its test trajectories: a leaf target, never a dependency of the core.
add_library(loadcomp_sim src/trajectory.cpp src/pose_noise.cpp src/ft_sensor.cpp)
add_library(loadcomp::sim ALIAS loadcomp_sim)
target_include_directories(loadcomp_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(loadcomp_sim PUBLIC loadcomp::loadcomp PRIVATE loadcomp_warnings)
