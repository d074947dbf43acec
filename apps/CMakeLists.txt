# The loadcomp command-line tool (replay, generate, demo): a leaf target.
add_subdirectory(loadcomp)
