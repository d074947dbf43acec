# libFuzzer targets of the parsers of data from sockets and files, in a build of their own:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DLOADCOMP_FUZZ=ON ...   (or `make fuzz`)
# Each target compiles the sources it fuzzes with coverage instrumentation and AddressSanitizer /
# UndefinedBehaviorSanitizer, and is a ctest (label `fuzz`) that runs for LOADCOMP_FUZZ_SECONDS
# from its committed corpus fuzz/corpus/<target>/ (new inputs go to the build tree, never to the
# source). Another parser gets a target with one loadcomp_add_fuzzer() line.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LOADCOMP_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()
set(LOADCOMP_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs as a test")
math(EXPR fuzz_test_timeout "${LOADCOMP_FUZZ_SECONDS} * 3 + 60")
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

# loadcomp_add_fuzzer(<name> SOURCES <files>... [INCLUDES <dirs>...] [LIBS <targets>...]):
# fuzz/<name>_fuzzer.cpp with the sources under test.
function(loadcomp_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;INCLUDES;LIBS" ${ARGN})
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp ${ARG_SOURCES})
  target_compile_options(${name}_fuzzer PRIVATE ${fuzz_flags} -Wall -Wextra)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(${name}_fuzzer PRIVATE ${ARG_INCLUDES})
  target_link_libraries(${name}_fuzzer PRIVATE ${ARG_LIBS})
  set(found ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${found})
  add_test(NAME fuzz_${name}
           COMMAND ${name}_fuzzer -max_total_time=${LOADCOMP_FUZZ_SECONDS} -timeout=10
                   -print_final_stats=1 ${found} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT ${fuzz_test_timeout})
  add_dependencies(loadcomp_fuzzers ${name}_fuzzer)
endfunction()

add_custom_target(loadcomp_fuzzers)
set(drivers ${PROJECT_SOURCE_DIR}/drivers)
loadcomp_add_fuzzer(rsi_robot_message SOURCES ${drivers}/src/rsi_protocol.cpp
                    INCLUDES ${drivers}/include)
loadcomp_add_fuzzer(rsi_sensor_message SOURCES ${drivers}/src/rsi_protocol.cpp
                    INCLUDES ${drivers}/include)
loadcomp_add_fuzzer(rdt_records SOURCES ${drivers}/src/netft_protocol.cpp
                    INCLUDES ${drivers}/include)
loadcomp_add_fuzzer(rdt_request SOURCES ${drivers}/src/netft_protocol.cpp
                    INCLUDES ${drivers}/include)
loadcomp_add_fuzzer(csv_reader SOURCES ${PROJECT_SOURCE_DIR}/io/src/csv.cpp
                    INCLUDES ${PROJECT_SOURCE_DIR}/io/include LIBS Eigen3::Eigen)
# The YAML readers: the parser's own source instrumented, the rest of the project as built.
loadcomp_add_fuzzer(configuration SOURCES ${PROJECT_SOURCE_DIR}/io/src/config.cpp
                    LIBS loadcomp::io loadcomp::loadcomp yaml-cpp)
if(TARGET loadcomp::sim)
  loadcomp_add_fuzzer(scenario SOURCES ${PROJECT_SOURCE_DIR}/sim/src/scenario.cpp
                      LIBS loadcomp::sim loadcomp::loadcomp yaml-cpp)
endif()

# ABB EGM: the codec against libprotobuf on the same bytes (differential), with the messages of
# drivers/proto/egm.proto.
# (The fuzz build leaves the drivers off; protobuf is one of tools/install-deps' packages.)
find_package(Protobuf)
if(Protobuf_FOUND AND Protobuf_PROTOC_EXECUTABLE)
  protobuf_generate_cpp(egm_fuzz_sources egm_fuzz_headers ${drivers}/proto/egm.proto)
  loadcomp_add_fuzzer(egm_robot_message SOURCES ${drivers}/src/egm_protocol.cpp ${egm_fuzz_sources}
                      INCLUDES ${drivers}/include ${CMAKE_CURRENT_BINARY_DIR}
                               ${PROJECT_SOURCE_DIR}/tests/drivers
                      LIBS protobuf::libprotobuf)
endif()
