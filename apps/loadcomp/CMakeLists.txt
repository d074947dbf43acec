# The loadcomp command-line tool. loadcomp_cli holds the testable pieces (CSV logs, replay,
# generate, demo; it uses loadcomp::io for the configuration's defaults, e.g. the default load);
# the executable is only the CLI11 front end. The target is loadcomp_app
# (the name `loadcomp` is the umbrella library's); the program it builds is `loadcomp`.
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_library(loadcomp_cli STATIC src/csv.cpp src/replay.cpp src/generate.cpp src/demo.cpp
            src/report.cpp src/report_experiments.cpp)
target_include_directories(loadcomp_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(loadcomp_cli PUBLIC loadcomp::loadcomp loadcomp::io
                      PRIVATE loadcomp::sim loadcomp::baseline Threads::Threads loadcomp_warnings)
# excite and identify (payload identification); identify.hpp exposes identification::ExcitationParams.
target_sources(loadcomp_cli PRIVATE src/identify.cpp)
target_link_libraries(loadcomp_cli PUBLIC loadcomp::sim loadcomp::identification)

# rt-check: the pipeline in a periodic real-time loop, fed by the simulator.
target_sources(loadcomp_cli PRIVATE src/rt_check.cpp)

add_executable(loadcomp_app src/main.cpp)
set_target_properties(loadcomp_app PROPERTIES OUTPUT_NAME loadcomp)
target_link_libraries(loadcomp_app PRIVATE loadcomp_cli loadcomp::io CLI11::CLI11
                      loadcomp_warnings)
# `loadcomp demo` finds the bundled log here unless --in says otherwise.
target_compile_definitions(loadcomp_app PRIVATE LOADCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# run and emulate: the cell runner and the emulated cell (drivers/), when built.
if(TARGET loadcomp::drivers)
  target_sources(loadcomp_app PRIVATE src/cell_commands.cpp)
  target_link_libraries(loadcomp_app PRIVATE loadcomp::drivers loadcomp::emulators loadcomp::sim)
  target_compile_definitions(loadcomp_app PRIVATE LOADCOMP_WITH_DRIVERS)
endif()

install(TARGETS loadcomp_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
