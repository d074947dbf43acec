# The paper's baseline (Sec. V): numerical differentiation of the pose with KDL's diff().
# A leaf target: it depends on the core, never the other way round, and is not installed.
find_package(orocos_kdl REQUIRED)

add_library(loadcomp_baseline src/kdl_differentiator.cpp src/remez.cpp)
add_library(loadcomp::baseline ALIAS loadcomp_baseline)
target_include_directories(loadcomp_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${orocos_kdl_INCLUDE_DIRS})
# orocos_kdl's package config defines no imported target, only the library name orocos-kdl.
target_link_libraries(loadcomp_baseline PUBLIC loadcomp::loadcomp ${orocos_kdl_LIBRARIES}
                      PRIVATE loadcomp_warnings)
