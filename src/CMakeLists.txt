loadcomp_add_core_library(math SOURCES math/quaternion.cpp)
loadcomp_add_core_library(estimation
  SOURCES estimation/linear_kalman_filter.cpp estimation/quaternion_ekf.cpp
          estimation/pose_differentiator.cpp
  DEPENDS loadcomp_math)
