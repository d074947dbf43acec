# Offline payload identification: the excitation motion to run on the robot (and its file), the
# batch fit of the load, and the fit from a logged CSV file. A leaf target on top of the core
# (estimation's smoother, load's regressor) and io (CSV logs, the configuration's load
# section); installed and exported as loadcomp::identification.
loadcomp_add_library(identification
  SOURCES src/batch_identification.cpp src/excitation.cpp src/excitation_file.cpp
          src/log_identification.cpp src/servo_identification.cpp
  PUBLIC loadcomp::load loadcomp::estimation loadcomp::trajectory loadcomp::io)
