# Drivers, cell runner and emulators (drivers/): codecs against hand-made datagrams, the drivers
# against test peers on 127.0.0.1, and the whole cell over UDP against the emulators. Every
# socket is on 127.0.0.1 with a port the system picks, every wait is bounded. The tests that keep
# a robot's cycle run alone (SERIAL).
loadcomp_add_test(netft_protocol_test netft_protocol_test.cpp LIBS loadcomp::drivers)
loadcomp_add_test(rsi_protocol_test rsi_protocol_test.cpp LIBS loadcomp::drivers)
loadcomp_add_test(kuka_frames_test kuka_frames_test.cpp LIBS loadcomp::drivers)
loadcomp_add_test(netft_sensor_test netft_sensor_test.cpp LIBS loadcomp::drivers)
loadcomp_add_test(kuka_rsi_robot_test kuka_rsi_robot_test.cpp LIBS loadcomp::drivers)
loadcomp_add_test(cell_runner_test cell_runner_test.cpp SERIAL LIBS loadcomp::drivers)
loadcomp_add_test(cell_emulator_test cell_emulator_test.cpp SERIAL LIBS loadcomp::emulators)
# The recording of a run is read back by `loadcomp replay` (io::replay).
loadcomp_add_test(cell_test cell_test.cpp SERIAL LIBS loadcomp::emulators loadcomp::io)
if(TARGET loadcomp_app)
  # `loadcomp run` against `loadcomp emulate`, as a user starts them.
  add_test(NAME loadcomp_run_emulate
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_emulate_test.sh $<TARGET_FILE:loadcomp_app>
                   ${CMAKE_CURRENT_BINARY_DIR}/run_emulate_test)
  set_tests_properties(loadcomp_run_emulate PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  if(TARGET loadcomp_egm_proto)
    add_test(NAME loadcomp_run_emulate_egm
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_emulate_test.sh $<TARGET_FILE:loadcomp_app>
                     ${CMAKE_CURRENT_BINARY_DIR}/run_emulate_egm_test abb_egm)
    set_tests_properties(loadcomp_run_emulate_egm PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  endif()
endif()
if(TARGET loadcomp_egm_proto)
  # ABB EGM: the codec against hand-made bytes and libprotobuf, the driver against a controller
  # played with libprotobuf.
  loadcomp_add_test(egm_protocol_test egm_protocol_test.cpp LIBS loadcomp::drivers loadcomp_egm_proto)
endif()
if(TARGET loadcomp_egm_proto)
  loadcomp_add_test(abb_egm_robot_test abb_egm_robot_test.cpp LIBS loadcomp::drivers loadcomp_egm_proto)
endif()
