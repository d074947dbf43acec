# Per-step latency of the differentiators, of the pipeline and its blocks, of the KDL baseline
# and of a BFL peer of the linear KF.
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
# orocos-bfl.pc ends its Cflags with a dangling -I; pkg_check_modules drops it.
pkg_check_modules(BFL REQUIRED IMPORTED_TARGET orocos-bfl)

# differentiator_bench.cpp provides main(): it checks the BFL peer against LinearKalmanFilter
# before any benchmark runs.
# pipeline_bench.cpp: the contact estimator, the admittance controller and the whole pipeline.
# contact_bench.cpp: the contact filter chains and thresholds, the paper's against the default.
add_executable(loadcomp_bench differentiator_bench.cpp pipeline_bench.cpp contact_bench.cpp)
target_link_libraries(loadcomp_bench PRIVATE loadcomp::loadcomp loadcomp::baseline loadcomp::sim
                      PkgConfig::BFL benchmark::benchmark loadcomp_warnings)
# replay_bench.cpp belongs to the command-line tool's engineer; the EXISTS guard keeps configure
# working while the target exists but the file does not yet.
if(TARGET loadcomp_cli AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/replay_bench.cpp)
  target_sources(loadcomp_bench PRIVATE replay_bench.cpp)
  target_link_libraries(loadcomp_bench PRIVATE loadcomp_cli)
endif()
