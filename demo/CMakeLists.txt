# The demo (`loadcomp demo`): the paper's experiments on the simulator with the KDL baseline,
# payload identification, the replay of the bundled log, their scores against the simulator's
# truth, the figures of merit and the report folder (report.md). A leaf target; not installed.
loadcomp_add_library(demo
  SOURCES src/scoring.cpp src/replay_score.cpp src/experiments.cpp src/merits.cpp
          src/markdown.cpp src/report.cpp src/payload_scenarios.cpp
  PUBLIC loadcomp::loadcomp loadcomp::io loadcomp::sim
  PRIVATE loadcomp::baseline loadcomp::identification)
