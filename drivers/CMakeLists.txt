# Robot and F/T sensor drivers, the cell runner (`loadcomp run`) and the emulators of the hardware
# (`loadcomp emulate`): leaf targets on top of the core, the configuration and, for the
# emulators, the simulator. POSIX sockets and threads; protobuf for ABB EGM (LOADCOMP_BUILD_EGM).
find_package(Threads REQUIRED)

add_library(loadcomp_drivers
  src/netft_protocol.cpp src/rsi_protocol.cpp src/kuka_frames.cpp src/udp.cpp
  src/netft_sensor.cpp src/kuka_rsi_robot.cpp src/realtime.cpp src/cell_runner.cpp
  src/recorder.cpp src/cell.cpp)
add_library(loadcomp::drivers ALIAS loadcomp_drivers)
target_include_directories(loadcomp_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(loadcomp_drivers PUBLIC loadcomp::loadcomp loadcomp::io Threads::Threads
                      PRIVATE loadcomp_warnings)

# ABB EGM: the messages of proto/egm.proto. The driver's codec takes the field numbers from the
# generated header and never calls libprotobuf; the emulated controller and the tests use
# libprotobuf itself.
if(LOADCOMP_BUILD_EGM)
  loadcomp_find(LOADCOMP_BUILD_EGM "libprotobuf-dev protobuf-compiler" Protobuf)
  if(NOT Protobuf_PROTOC_EXECUTABLE)
    message(FATAL_ERROR "LOADCOMP_BUILD_EGM needs protoc: install the Debian package "
                        "protobuf-compiler (tools/install-deps), or configure with "
                        "-DLOADCOMP_BUILD_EGM=OFF.")
  endif()
  protobuf_generate_cpp(egm_proto_sources egm_proto_headers proto/egm.proto)
  add_library(loadcomp_egm_proto STATIC ${egm_proto_sources} ${egm_proto_headers})
  add_library(loadcomp::egm_proto ALIAS loadcomp_egm_proto)
  set_target_properties(loadcomp_egm_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(loadcomp_egm_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(loadcomp_egm_proto PUBLIC protobuf::libprotobuf)

  target_sources(loadcomp_drivers PRIVATE src/egm_protocol.cpp src/abb_egm_robot.cpp)
  target_compile_definitions(loadcomp_drivers PUBLIC LOADCOMP_WITH_ABB_EGM)
  target_link_libraries(loadcomp_drivers PRIVATE loadcomp_egm_proto)
endif()

# The emulated cell: a KUKA RSI or ABB EGM controller and an ATI Net F/T around the simulator
# (built with the simulator, LOADCOMP_BUILD_SIM).
if(TARGET loadcomp::sim)
  add_library(loadcomp_emulators emulators/src/cell_emulator.cpp)
  add_library(loadcomp::emulators ALIAS loadcomp_emulators)
  target_include_directories(loadcomp_emulators PUBLIC
                             ${CMAKE_CURRENT_SOURCE_DIR}/emulators/include)
  target_link_libraries(loadcomp_emulators PUBLIC loadcomp_drivers loadcomp::sim
                        PRIVATE loadcomp_warnings)
  if(TARGET loadcomp_egm_proto)
    target_link_libraries(loadcomp_emulators PUBLIC loadcomp_egm_proto)
  endif()
endif()
