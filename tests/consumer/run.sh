#!/usr/bin/env bash
# Installs a loadcomp build tree into a temporary prefix, builds examples/consumer against the
# installed package alone and runs it with the installed default configuration; then moves the
# prefix and runs the installed `loadcomp demo`, which must take its bundled files from there.
# Usage: run.sh <loadcomp build dir> <consumer source dir> [compiler and linker flags]
# The flags are those of a checked build (sanitizers, Eigen's malloc guard), so that the consumer
# is compiled and linked as the package was.
set -euo pipefail
build_dir=$1
consumer_dir=$2
flags=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build_dir" --prefix "$work/prefix"
cmake -S "$consumer_dir" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
      -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags"
# The package must come from the prefix, not from a build tree.
loadcomp_dir=$(sed -n 's/^loadcomp_DIR:PATH=//p' "$work/build/CMakeCache.txt")
if [[ $loadcomp_dir != "$work/prefix/"* ]]; then
  echo "loadcomp was found at '$loadcomp_dir', not in $work/prefix" >&2
  exit 1
fi
cmake --build "$work/build" -j2
"$work/build/app"
"$work/build/app" "$work/prefix/share/loadcomp/default.yaml"
"$work/build/app" "$work/prefix/share/loadcomp/paper.yaml"

# The installed command line finds its bundled files beside itself, wherever the prefix is.
if [[ -x "$work/prefix/bin/loadcomp" ]]; then
  mv "$work/prefix" "$work/moved"
  "$work/moved/bin/loadcomp" demo --quick --out-dir "$work/report" >"$work/demo.out" 2>&1 || {
    cat "$work/demo.out" >&2; exit 1; }
  for file in example_log.csv plot_report.py; do
    grep -q "$work/moved/share/loadcomp/$file" "$work/demo.out" || {
      echo "the installed demo does not use $work/moved/share/loadcomp/$file:" >&2
      cat "$work/demo.out" >&2; exit 1; }
  done
fi
