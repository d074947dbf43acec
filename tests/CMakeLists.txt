loadcomp_find(LOADCOMP_BUILD_TESTS libgtest-dev GTest)
include(GoogleTest)

# loadcomp_add_test(<name> <source> [LIBS ...]): one executable per test file, mirroring src/.
# A test that needs a part which is not built (LOADCOMP_BUILD_*=OFF) is left out.
# loadcomp_add_test(<name> <source> [SERIAL] [LIBS ...]): SERIAL runs each of its tests alone
# (ctest RUN_SERIAL): they keep a robot's cycle over UDP, which other tests' load would delay.
function(loadcomp_add_test name source)
  cmake_parse_arguments(ARG "SERIAL" "" "LIBS" ${ARGN})
  foreach(lib IN LISTS ARG_LIBS)
    if(NOT TARGET ${lib})
      set_property(GLOBAL APPEND PROPERTY LOADCOMP_TESTS_LEFT_OUT ${name})
      return()
    endif()
  endforeach()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE loadcomp::loadcomp loadcomp_test_support GTest::gtest_main
                        ${ARG_LIBS} loadcomp_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL ${ARG_SERIAL})
endfunction()

add_library(loadcomp_test_support STATIC support/allocation_counter.cpp)
target_include_directories(loadcomp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(loadcomp_test_support PUBLIC loadcomp::loadcomp GTest::gtest)
loadcomp_add_test(allocation_counter_test support/allocation_counter_test.cpp)
loadcomp_add_test(types_test core/types_test.cpp)

loadcomp_add_test(quaternion_test math/quaternion_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(so3_test estimation/so3_test.cpp)
loadcomp_add_test(kinematic_chain_test estimation/kinematic_chain_test.cpp)
loadcomp_add_test(steady_state_test estimation/steady_state_test.cpp)
loadcomp_add_test(linear_kalman_filter_test estimation/linear_kalman_filter_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(error_state_quaternion_filter_test estimation/error_state_quaternion_filter_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(quaternion_ekf_test estimation/quaternion_ekf_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(pose_differentiator_test estimation/pose_differentiator_test.cpp LIBS loadcomp::sim loadcomp::demo)
loadcomp_add_test(frequency_response_test estimation/frequency_response_test.cpp)
loadcomp_add_test(smoother_test estimation/smoother_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(imu_fusion_test estimation/imu_fusion_test.cpp LIBS loadcomp::sim loadcomp::demo)
loadcomp_add_test(servo_model_test estimation/servo_model_test.cpp LIBS loadcomp::sim loadcomp::demo)
loadcomp_add_test(pose_differentiator_sim_test estimation/pose_differentiator_sim_test.cpp LIBS loadcomp::sim loadcomp::demo)
loadcomp_add_test(kdl_differentiator_test baseline/kdl_differentiator_test.cpp LIBS loadcomp::baseline loadcomp::sim)
loadcomp_add_test(config_test io/config_test.cpp LIBS loadcomp::io)
target_compile_definitions(config_test PRIVATE LOADCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(yaml-cpp REQUIRED)
loadcomp_add_test(configuration_docs_test io/configuration_docs_test.cpp LIBS yaml-cpp)
target_compile_definitions(configuration_docs_test PRIVATE LOADCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Installs the build tree into a temporary prefix and builds examples/consumer against it.
# The consumer is compiled with the checked build's flags (cmake/Checks.cmake), if any.
add_test(NAME installed_package_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/examples/consumer "${LOADCOMP_CHECK_FLAGS}")
set_tests_properties(installed_package_consumer PROPERTIES TIMEOUT 600 RESOURCE_LOCK install)
loadcomp_add_test(inertial_parameters_test load/inertial_parameters_test.cpp)
loadcomp_add_test(regressor_test load/regressor_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(compensation_test load/compensation_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(dead_zone_test contact/dead_zone_test.cpp)
loadcomp_add_test(uncertainty_threshold_test contact/uncertainty_threshold_test.cpp)
loadcomp_add_test(butterworth_test contact/butterworth_test.cpp)
loadcomp_add_test(low_pass_test contact/low_pass_test.cpp)
loadcomp_add_test(running_median_test contact/running_median_test.cpp)
loadcomp_add_test(rate_limiter_test contact/rate_limiter_test.cpp)
loadcomp_add_test(sliding_max_test contact/sliding_max_test.cpp)
loadcomp_add_test(contact_filter_test contact/contact_filter_test.cpp)
loadcomp_add_test(offset_estimator_test contact/offset_estimator_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(threshold_calibration_test contact/threshold_calibration_test.cpp LIBS loadcomp::demo)
loadcomp_add_test(detection_chain_test contact/detection_chain_test.cpp LIBS loadcomp::demo)
loadcomp_add_test(free_motion_test contact/free_motion_test.cpp LIBS loadcomp::sim loadcomp::demo)
loadcomp_add_test(csv_test io/csv_test.cpp LIBS loadcomp::io)
loadcomp_add_test(log_format_test io/log_format_test.cpp LIBS loadcomp::io)
loadcomp_add_test(config_writer_test io/config_writer_test.cpp LIBS loadcomp::io)
loadcomp_add_test(replay_test io/replay_test.cpp LIBS loadcomp::io loadcomp::sim)
loadcomp_add_test(generate_test sim/generate_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(imu_test sim/imu_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(rt_check_test sim/rt_check_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(excitation_file_test identification/excitation_file_test.cpp
                  LIBS loadcomp::identification loadcomp::sim)
loadcomp_add_test(log_identification_test identification/log_identification_test.cpp
                  LIBS loadcomp::identification loadcomp::sim)
loadcomp_add_test(servo_identification_test identification/servo_identification_test.cpp
                  LIBS loadcomp::identification loadcomp::sim)
loadcomp_add_test(replay_score_test demo/replay_score_test.cpp LIBS loadcomp::demo)
loadcomp_add_test(scoring_test demo/scoring_test.cpp LIBS loadcomp::demo)
loadcomp_add_test(report_summary_test demo/report_summary_test.cpp LIBS loadcomp::demo)
# The loadcomp command-line tool (apps/loadcomp) end to end, and the report folder its demo
# writes (loadcomp_demo_report checks what loadcomp_demo wrote).
if(TARGET loadcomp_app)
  add_test(NAME loadcomp_cli_end_to_end
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_test.sh $<TARGET_FILE:loadcomp_app>
                   ${CMAKE_CURRENT_BINARY_DIR}/scratch/cli)
  add_test(NAME loadcomp_cli_contract
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_contract_test.sh
                   $<TARGET_FILE:loadcomp_app> ${CMAKE_CURRENT_BINARY_DIR}/scratch/cli_contract)
  add_test(NAME loadcomp_log_checks
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/apps/log_checks_test.sh
                   $<TARGET_FILE:loadcomp_app> ${CMAKE_CURRENT_BINARY_DIR}/scratch/log_checks)
  # The demo with --json: exit 0, one JSON object on stdout saying it passed.
  add_test(NAME loadcomp_demo
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/apps/demo_json_test.sh $<TARGET_FILE:loadcomp_app>
                   ${CMAKE_CURRENT_BINARY_DIR}/demo_report)
  set_tests_properties(loadcomp_cli_end_to_end loadcomp_cli_contract loadcomp_log_checks
                       loadcomp_demo PROPERTIES TIMEOUT 120)
  set_tests_properties(loadcomp_demo PROPERTIES FIXTURES_SETUP demo_report)
  add_executable(demo_report_test demo/report_test.cpp)
  target_link_libraries(demo_report_test PRIVATE loadcomp::io GTest::gtest_main loadcomp_warnings)
  target_compile_definitions(demo_report_test PRIVATE
                             LOADCOMP_DEMO_REPORT_DIR="${CMAKE_CURRENT_BINARY_DIR}/demo_report")
  add_test(NAME loadcomp_demo_report COMMAND demo_report_test)
  set_tests_properties(loadcomp_demo_report PROPERTIES FIXTURES_REQUIRED demo_report TIMEOUT 60)
endif()
loadcomp_add_test(contact_estimator_test contact/contact_estimator_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(remez_test baseline/remez_test.cpp LIBS loadcomp::baseline)
loadcomp_add_test(admittance_controller_test control/admittance_controller_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(batch_identification_test identification/batch_identification_test.cpp LIBS loadcomp::identification loadcomp::sim)
loadcomp_add_test(recursive_identification_test load/recursive_identification_test.cpp LIBS loadcomp::identification loadcomp::sim)
loadcomp_add_test(pipeline_test control/pipeline_test.cpp)
# Real-time paths on every branch under the allocation counter (and Eigen's malloc guard in the
# LOADCOMP_RT_CHECKS build, cmake/Checks.cmake).
loadcomp_add_test(pose_differentiator_realtime_test estimation/pose_differentiator_realtime_test.cpp)
loadcomp_add_test(contact_estimator_realtime_test contact/contact_estimator_realtime_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(admittance_controller_realtime_test control/admittance_controller_realtime_test.cpp)
loadcomp_add_test(recursive_identification_realtime_test load/recursive_identification_realtime_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(pipeline_realtime_test control/pipeline_realtime_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(closed_loop_test control/closed_loop_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(robot_test sim/robot_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(payload_test sim/payload_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(random_test sim/random_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(rigid_body_test sim/rigid_body_test.cpp LIBS loadcomp::sim)
loadcomp_add_test(scenario_test sim/scenario_test.cpp LIBS loadcomp::sim)
if(TARGET scenario_test)
  target_compile_definitions(scenario_test PRIVATE LOADCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# `loadcomp rt-check`: exit code and report format (not timing values).
if(TARGET loadcomp_app)
  add_test(NAME loadcomp_rt_check
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/apps/rt_check_test.sh $<TARGET_FILE:loadcomp_app>
                   ${CMAKE_CURRENT_BINARY_DIR}/scratch/rt_check)
  set_tests_properties(loadcomp_rt_check PROPERTIES TIMEOUT 120)
endif()
# Drivers, cell runner and emulators (drivers/).
if(TARGET loadcomp_drivers)
  add_subdirectory(drivers)
endif()

get_property(left_out GLOBAL PROPERTY LOADCOMP_TESTS_LEFT_OUT)
if(left_out)
  list(JOIN left_out ", " left_out)
  message(STATUS "loadcomp tests left out (their part is not built): ${left_out}")
endif()
