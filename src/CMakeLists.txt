loadcomp_add_core_library(math SOURCES math/quaternion.cpp)
loadcomp_add_core_library(estimation
  SOURCES estimation/linear_kalman_filter.cpp estimation/quaternion_ekf.cpp
          estimation/pose_differentiator.cpp
  DEPENDS loadcomp_math)
loadcomp_add_core_library(load
  SOURCES load/inertial_parameters.cpp load/regressor.cpp load/compensation.cpp
          load/identification.cpp load/recursive_identification.cpp
  DEPENDS loadcomp_math loadcomp_estimation)
loadcomp_add_core_library(contact
  SOURCES contact/uncertainty_threshold.cpp contact/butterworth.cpp
          contact/offset_estimator.cpp contact/contact_estimator.cpp
  DEPENDS loadcomp_load loadcomp_estimation)
loadcomp_add_core_library(control
  SOURCES control/admittance_controller.cpp control/pipeline.cpp
  DEPENDS loadcomp_contact loadcomp_estimation)
