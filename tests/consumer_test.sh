#!/usr/bin/env bash
# Install.ConsumerRendersAGoldenToTheBit: `cmake --install` turf into a
# prefix under the build tree, build tests/consumer against it with
# find_package(turf), and render the flat_top golden to the bit.
set -euo pipefail
build=$1 src=$2
prefix=$build/consumer-prefix
rm -rf "$prefix" "$build/consumer"
cmake --install "$build" --prefix "$prefix" >/dev/null
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$src/tests/consumer" -B "$build/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" "${launcher[@]}" >/dev/null
ninja -C "$build/consumer" >/dev/null
# The installed built-in scene, with its installed asset (share/turf/data).
"$build/consumer/render_golden" "$prefix/share/turf/scenes/flat_top.json" "$src/reference_images/flat_top.exr"
test -f "$prefix/lib/cmake/turf/turfConfig.cmake"
test -x "$prefix/bin/turf"
echo "1 passed, 0 failed"
