# Google Benchmark binaries: per-step latency of the differentiators, of the pipeline and its
# blocks, of the KDL baseline and of a BFL peer of the linear KF; the replay's throughput and its
# number formatting.
loadcomp_find(LOADCOMP_BUILD_BENCH libbenchmark-dev benchmark)
loadcomp_find(LOADCOMP_BUILD_BENCH pkg-config PkgConfig)
# orocos-bfl.pc ends its Cflags with a dangling -I; pkg_check_modules drops it.
pkg_check_modules(BFL QUIET IMPORTED_TARGET orocos-bfl)
if(NOT BFL_FOUND)
  message(FATAL_ERROR "LOADCOMP_BUILD_BENCH needs orocos-bfl: install the Debian package "
                      "liborocos-bfl-dev (tools/install-deps installs every dependency), or "
                      "configure with -DLOADCOMP_BUILD_BENCH=OFF.")
endif()

# differentiator_bench.cpp provides main(): it checks the BFL peer against LinearKalmanFilter
# before any benchmark runs.
# pipeline_bench.cpp: the contact estimator, the admittance controller and the whole pipeline.
# replay_bench.cpp: a one-hour log replayed file to file (io::replay), and the CSV number
# formatting it spends its time in.
# contact_bench.cpp: the contact filter chains and thresholds, the paper's against the default.
add_executable(loadcomp_bench differentiator_bench.cpp pipeline_bench.cpp replay_bench.cpp
               contact_bench.cpp)
target_link_libraries(loadcomp_bench PRIVATE loadcomp::loadcomp loadcomp::baseline loadcomp::sim
                      loadcomp::io PkgConfig::BFL benchmark::benchmark loadcomp_warnings)
# egm_codec_bench.cpp: the robot codecs of one cycle, loadcomp's EGM codec beside libprotobuf and
# the RSI codec.
if(TARGET loadcomp_egm_proto)
  target_sources(loadcomp_bench PRIVATE egm_codec_bench.cpp)
  target_link_libraries(loadcomp_bench PRIVATE loadcomp::drivers loadcomp_egm_proto)
endif()

# stdout stays machine-readable under --benchmark_format=json.
if(LOADCOMP_BUILD_TESTS)
  add_test(NAME loadcomp_bench_json_stdout
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/json_stdout_test.sh $<TARGET_FILE:loadcomp_bench>)
  set_tests_properties(loadcomp_bench_json_stdout PROPERTIES TIMEOUT 120)
endif()
