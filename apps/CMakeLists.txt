# The loadcomp command-line tool (replay, generate, demo, excite, identify, rt-check).
add_subdirectory(loadcomp)
