#!/usr/bin/env bash
# Installs a loadcomp build tree into a temporary prefix, builds examples/consumer against the
# installed package alone and runs it with the installed default configuration.
# Usage: run.sh <loadcomp build dir> <consumer source dir>
set -euo pipefail
build_dir=$1
consumer_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build_dir" --prefix "$work/prefix"
cmake -S "$consumer_dir" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
# The package must come from the prefix, not from a build tree.
loadcomp_dir=$(sed -n 's/^loadcomp_DIR:PATH=//p' "$work/build/CMakeCache.txt")
if [[ $loadcomp_dir != "$work/prefix/"* ]]; then
  echo "loadcomp was found at '$loadcomp_dir', not in $work/prefix" >&2
  exit 1
fi
cmake --build "$work/build" -j2
"$work/build/app"
"$work/build/app" "$work/prefix/share/loadcomp/default.yaml"
