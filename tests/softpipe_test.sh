#!/usr/bin/env bash
# turf parity on Mesa's softpipe, the second GL implementation the suite
# checks (docs/parity.md, "On softpipe"): a rasterizer independent of
# llvmpipe's, whose clipper and interpolation the oracle does not copy. On
# every scene of tests/scenes, fragment replay must be bit-identical and no
# step may leave GLSL's precision, except on the scenes listed in `known`
# below, which must still differ (so that a change on either side shows);
# the whole pipeline's differences are printed per scene. softpipe is GL 3.3 core; turf needs 4.5 (docs/parity.md
# says which features), so Mesa's version override is set. Its EGL device
# refuses a 4.5 context: the context comes from GLFW on the X display that
# scripts/test starts. Usage: softpipe_test.sh TURF SOURCE_DIR; 77 = skipped.
set -euo pipefail
turf="$1" src="$2"
if [ -z "${DISPLAY:-}" ]; then
  [ "${TURF_REQUIRE_SOFTPIPE:-0}" = 1 ] && { echo "FAIL: no X display for softpipe"; exit 1; }
  echo "skipped: no X display"; exit 77
fi
export GALLIUM_DRIVER=softpipe MESA_GL_VERSION_OVERRIDE=4.5FC MESA_GLSL_VERSION_OVERRIDE=450
# Where softpipe's replay differs (docs/parity.md, "On softpipe"): the scenes
# whose fragment stage runs loops with a trip count that differs from
# fragment to fragment (level of detail's coefficient groups, the pyramid's
# level walk and blend, parallax's per-view skips); far off (up to 1e9 ULP).
# Every such fragment is the oracle's bits when replayed alone in its 2x2
# quad: softpipe lets a fragment's neighbours change its result, and the
# test requires parity to say so of each one. Measured on Mesa 22.3.6.
known=" far_field_lod pyramid_far parallax_samples "
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
failed=0
printf '%-18s %8s %6s %9s %7s %7s %7s %7s %7s %9s\n' scene fragments replay steps_out colour depth clipped edge other compared
for scene in "$src"/tests/scenes/*.json; do
  name="$(basename "$scene" .json)"
  rc=0
  "$turf" parity "$scene" -o "$out/$name" >"$out/$name.txt" 2>&1 || rc=$?
  # 2: differences (the pipeline's are expected here); anything else is an error.
  if [ $rc != 0 ] && [ $rc != 2 ]; then
    echo "FAIL: $name: turf parity exited $rc: $(cat "$out/$name.txt")"; failed=1; continue
  fi
  expect=clean
  case "$known" in *" $name "*) expect=known ;; esac
  python3 - "$out/$name/summary.json" "$name" "$expect" <<'PY' || failed=1
import json, sys
j = json.load(open(sys.argv[1])); name, expect = sys.argv[2], sys.argv[3]
p, r, s = j["pipeline"], j["replay"], j["steps"]
print(f'{name:18s} {r["pixels"]:8d} {r["differing"]:6d} {s["precision"]["outside_glsl"]:9d} '
      f'{p["color_differing"]:7d} {p["depth_differing"]:7d} {p["differing_clipped_triangle"]:7d} '
      f'{p["differing_triangle_edge"]:7d} {p["differing_other"]:7d} '
      f'{100.0 * p["compared"] / max(1, p["covered"]):8.0f}%')
bad = []
if j["renderer"] != "softpipe": bad.append(f'ran on {j["renderer"]}, not softpipe')
if r["pixels"] < 1000: bad.append(f'only {r["pixels"]} grass fragments replayed')
outside = s["precision"]["outside_glsl"]
if expect == "clean":
    if r["differing"] != 0: bad.append(f'replay: {r["differing"]} fragments differ (max {r["max_ulp"]} ULP)')
    if outside != 0: bad.append(f'steps: {outside} outside GLSL\'s precision')
elif r["differing"] == 0:
    bad.append('a known softpipe difference is gone: take the scene off the list (tests/softpipe_test.sh)')
else:
    alone = r["alone_in_quad"]
    if alone["checked"] != r["differing"] or alone["identical"] != r["differing"]:
        bad.append(f'of {r["differing"]} differing fragments {alone["identical"]} are the oracle\'s bits alone '
                   f'in a quad ({alone["checked"]} checked): not all the neighbours\' doing')
    else: print(f'  (softpipe\'s fault: {r["differing"]} fragments differ beside their neighbours, all identical alone '
          f'in a 2x2 quad)')
for b in bad: print(f'FAIL: {name}: {b}')
sys.exit(1 if bad else 0)
PY
done
[ $failed = 0 ] || exit 1
echo "softpipe: replay bit-identical and every step within GLSL's precision on every scene but the listed ones, where every difference is its neighbours' doing"
