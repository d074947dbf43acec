# The core: pure Eigen, one target per area, each depending only on the areas below it.
#   core (header-only: types, statuses, validation) ← math ← trajectory
#   math ← estimation;  math ← load ← contact;  estimation, contact ← control
loadcomp_add_core_library(core INTERFACE)
loadcomp_add_core_library(math SOURCES math/quaternion.cpp DEPENDS loadcomp_core)
loadcomp_add_core_library(trajectory SOURCES trajectory/trajectory.cpp DEPENDS loadcomp_math)
loadcomp_add_core_library(estimation
  SOURCES estimation/so3.cpp estimation/steady_state.cpp estimation/linear_kalman_filter.cpp
          estimation/quaternion_ekf.cpp estimation/error_state_quaternion_filter.cpp
          estimation/pose_differentiator.cpp estimation/smoother.cpp
          estimation/frequency_response.cpp estimation/servo_model.cpp
          estimation/imu_fusion.cpp
  DEPENDS loadcomp_math)
loadcomp_add_core_library(load
  SOURCES load/inertial_parameters.cpp load/regressor.cpp load/compensation.cpp
          load/recursive_identification.cpp
  DEPENDS loadcomp_math)
loadcomp_add_core_library(contact
  SOURCES contact/uncertainty_threshold.cpp contact/second_order_sections.cpp
          contact/butterworth.cpp contact/low_pass.cpp contact/contact_filter.cpp
          contact/offset_estimator.cpp contact/contact_estimator.cpp
          contact/threshold_calibration.cpp
  DEPENDS loadcomp_load)
loadcomp_add_core_library(control
  SOURCES control/admittance_controller.cpp control/pipeline.cpp
  DEPENDS loadcomp_contact loadcomp_estimation)
