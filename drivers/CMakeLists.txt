# Robot and F/T sensor drivers, the cell runner (`loadcomp run`) and the emulators of the hardware
# (`loadcomp emulate`): leaf targets on top of the core, the configuration and, for the
# emulators, the simulator. POSIX sockets and threads.
find_package(Threads REQUIRED)

add_library(loadcomp_drivers
  src/netft_protocol.cpp src/rsi_protocol.cpp src/kuka_frames.cpp src/udp.cpp
  src/netft_sensor.cpp src/kuka_rsi_robot.cpp src/realtime.cpp src/cell_runner.cpp
  src/recorder.cpp src/cell.cpp)
add_library(loadcomp::drivers ALIAS loadcomp_drivers)
target_include_directories(loadcomp_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(loadcomp_drivers PUBLIC loadcomp::loadcomp loadcomp::io Threads::Threads
                      PRIVATE loadcomp_warnings)

# The emulated cell: a KUKA RSI controller and an ATI Net F/T around the simulator (built with
# the simulator, LOADCOMP_BUILD_SIM).
if(TARGET loadcomp::sim)
  add_library(loadcomp_emulators emulators/src/cell_emulator.cpp)
  add_library(loadcomp::emulators ALIAS loadcomp_emulators)
  target_include_directories(loadcomp_emulators PUBLIC
                             ${CMAKE_CURRENT_SOURCE_DIR}/emulators/include)
  target_link_libraries(loadcomp_emulators PUBLIC loadcomp_drivers loadcomp::sim
                        PRIVATE loadcomp_warnings)
endif()
