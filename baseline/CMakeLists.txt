# The paper's baseline (Sec. V): numerical differentiation of the pose with KDL's diff(), and
# the Parks–McClellan FIR that smooths it. A leaf target: it depends on the core, never the other
# way round, and is not installed.
loadcomp_find(LOADCOMP_BUILD_BASELINE liborocos-kdl-dev orocos_kdl)

loadcomp_add_library(baseline SOURCES src/kdl_differentiator.cpp src/remez.cpp
                     PUBLIC loadcomp::loadcomp ${orocos_kdl_LIBRARIES})
# orocos_kdl's package config defines no imported target, only the library name orocos-kdl.
target_include_directories(loadcomp_baseline PUBLIC ${orocos_kdl_INCLUDE_DIRS})
