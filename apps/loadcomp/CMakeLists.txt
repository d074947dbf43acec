# The loadcomp command-line tool: CLI11 options → library calls (io, identification, sim,
# report) → printed summaries. The target is loadcomp_app (the name `loadcomp` is the umbrella
# library's); the program it builds is `loadcomp`.
loadcomp_find(LOADCOMP_BUILD_APPS libcli11-dev CLI11)

add_executable(loadcomp_app src/main.cpp src/contract.cpp src/json_summaries.cpp)
set_target_properties(loadcomp_app PROPERTIES OUTPUT_NAME loadcomp)
target_link_libraries(loadcomp_app PRIVATE loadcomp::io loadcomp::identification loadcomp::sim
                      loadcomp::demo CLI11::CLI11 loadcomp_warnings)
# `loadcomp demo`'s bundled log and plot script: installed in <prefix>/share/loadcomp, found
# there relative to the installed binary, else in the source tree the binary was built from.
file(RELATIVE_PATH data_from_bin "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_DATADIR}/loadcomp")
target_compile_definitions(loadcomp_app PRIVATE LOADCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LOADCOMP_DATA_FROM_BIN="${data_from_bin}"
                           LOADCOMP_VERSION="${PROJECT_VERSION}")
install(FILES ${PROJECT_SOURCE_DIR}/data/example_log.csv ${PROJECT_SOURCE_DIR}/tools/plot_report.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/loadcomp)

# run and emulate: the cell runner and the emulated cell (drivers/), when built.
if(TARGET loadcomp::drivers AND TARGET loadcomp::emulators)
  target_sources(loadcomp_app PRIVATE src/cell_commands.cpp)
  target_link_libraries(loadcomp_app PRIVATE loadcomp::drivers loadcomp::emulators loadcomp::sim)
  target_compile_definitions(loadcomp_app PRIVATE LOADCOMP_WITH_DRIVERS)
endif()

install(TARGETS loadcomp_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
