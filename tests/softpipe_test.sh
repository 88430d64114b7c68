#!/usr/bin/env bash
# turf parity on Mesa's softpipe, the second GL implementation the suite
# checks (docs/parity.md, "On softpipe"): a rasterizer independent of
# llvmpipe's, whose clipper and interpolation the oracle does not copy. On
# every scene of tests/scenes, fragment replay must be bit-identical and no
# step may leave GLSL's precision, except on the scenes listed in `known`
# below, which must still differ (so that a change on either side shows),
# and on those with fractional coverage (softpipe's quad fault, below);
# the whole pipeline's differences are printed per scene. softpipe is GL 3.3 core; turf needs 4.5 (docs/parity.md
# says which features), so Mesa's version override is set. Its EGL device
# refuses a 4.5 context: the context comes from GLFW on the X display that
# scripts/test starts. Usage: softpipe_test.sh TURF SOURCE_DIR; 77 = skipped.
set -euo pipefail
turf="$1" src="$2"
# scripts/test names its display TURF_SOFTPIPE_DISPLAY: the other GL tests
# beside this one run without DISPLAY (EGL's device platform).
if [ -n "${TURF_SOFTPIPE_DISPLAY:-}" ]; then export DISPLAY="$TURF_SOFTPIPE_DISPLAY"; fi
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
# test requires parity to say so of each one. Fractional coverage, the
# default wherever silhouettes are on, does the same on every scene that has
# it: its passes stop some fragments of a quad early (grassSteps), in both
# passes' replays, and the whole pipeline then has pixels outside GL's rules
# (the neighbours' doing, which the per-pixel verdict cannot tell), as many
# as at most the fragments the fault changes in the two replays. Measured
# on Mesa 22.3.6: 20-130 fragments in pass 1's replay and 57-229 in pass
# 2's per fractional scene; the frame's outside pixels 0.2-0.8 of their sum.
known=" far_field_lod pyramid_far parallax_samples "
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
failed=0
printf '%-18s %8s %6s %9s %7s %7s %7s %7s %7s %7s %7s %7s %7s\n' scene fragments replay steps_out differ interp stage edge outside clipped depth occl stage? ms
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
  # The pixels without a verdict a scene may have (measured on Mesa 22.3.6,
  # then about 20 % more): occluder pixels (Lambert's inputs are not
  # captured), grass against an occluder (the depth test) and against the
  # background where a grass triangle is clipped.
  case "$name" in
    ball_close_up) bound=3200 ;; occluders) bound=950 ;; tall_shadow) bound=260 ;; low_sun) bound=120 ;;
    lawn_turned) bound=360 ;;  # its rock: 294 occluder pixels
    shadow_behind) bound=60 ;;  # 46 of pass 2's stage without a verdict (the quad fault's values)
    *) bound=10 ;;
  esac
  python3 - "$out/$name/summary.json" "$name" "$expect" "$bound" "$out/quad-fault.txt" <<'PY' || failed=1
import json, sys
j = json.load(open(sys.argv[1])); name, expect, bound = sys.argv[2], sys.argv[3], sys.argv[4]
p, r, s = j["pipeline"], j["replay"], j["steps"]
bad = []
r2 = j.get("replay_pass2")  # fractional coverage: pass 2's replay
quad = r["differing"] + (r2["differing"] if r2 else 0)
listed = expect == "known"
if r2 is not None and quad > 0:
    expect = "fractional"
    open(sys.argv[5], "a").write(name + "\n")
# A listed scene's own fault (a loop's trip count) shows in pass 1's replay
# whatever its coverage.
if listed and r["differing"] == 0:
    bad.append('a known softpipe difference is gone: take the scene off the list (tests/softpipe_test.sh)')
v = j.get("pipeline_verdict")
absent = j.get("pipeline_verdict_absent")
if v is None:  # supersampled: no capture of its passes, and summary.json says so
    v = {"differing": p["color_differing"], "within_interpolation": 0, "within_stage_precision": 0, "outside": 0,
         "ms": 0, "no_verdict": {"occluder": 0, "stage_without_verdict": 0, "whole_frame": p["color_differing"]}}
nv = v["no_verdict"]
print(f'{name:18s} {r["pixels"]:8d} {r["differing"]:6d} {s["precision"]["outside_glsl"]:9d} '
      f'{v["differing"]:7d} {v["within_interpolation"]:7d} {v["within_stage_precision"]:7d} '
      f'{v.get("within_coverage_at_an_edge", 0):7d} {v["outside"]:7d} '
      f'{nv.get("coverage_of_a_clipped_triangle", 0):7d} {nv.get("depth_order_against_an_occluder", 0):7d} '
      f'{nv["occluder"]:7d} {nv["stage_without_verdict"]:7d} {v["ms"]:7.0f}')
if j["renderer"] != "softpipe": bad.append(f'ran on {j["renderer"]}, not softpipe')
if r["pixels"] < 1000: bad.append(f'only {r["pixels"]} grass fragments replayed')
outside = s["precision"]["outside_glsl"]
unjudged = sum(nv.values())
if "whole_frame" in nv:
    print(f'  ({unjudged} pixels without a verdict: {absent})')
    # Only the scene built so: a frame of another scene without a verdict
    # is a regression of the verdict.
    if name != "parallax_samples" or not absent:
        bad.append(f'no per-pixel verdict ({absent})')
elif unjudged > int(bound):
    bad.append(f'{unjudged} pixels without a verdict, more than the {bound} this scene allows: {nv}')
if expect == "clean":
    if r["differing"] != 0: bad.append(f'replay: {r["differing"]} fragments differ (max {r["max_ulp"]} ULP)')
    if outside != 0: bad.append(f'steps: {outside} outside GLSL\'s precision')
    if v["outside"] != 0: bad.append(f'pipeline: {v["outside"]} pixels outside GL\'s rules: {v["first_outside"]}')
else:
    if expect == "fractional" and v["outside"] > quad:
        bad.append(f'pipeline: {v["outside"]} pixels outside GL\'s rules, more than the {quad} fragments the quad '
                   f'fault changes in the replays: {v["first_outside"]}')
    if expect == "fractional" and outside > quad:
        bad.append(f'steps: {outside} outside GLSL\'s precision, more than the {quad} fragments the quad fault '
                   f'changes in the replays')
    alone = r["alone_in_quad"]
    if r["differing"] == 0: pass
    elif alone["checked"] != r["differing"] or alone["identical"] != r["differing"]:
        bad.append(f'of {r["differing"]} differing fragments {alone["identical"]} are the oracle\'s bits alone '
                   f'in a quad ({alone["checked"]} checked): not all the neighbours\' doing')
    else: print(f'  (softpipe\'s fault: {r["differing"]} fragments differ beside their neighbours, all identical alone '
          f'in a 2x2 quad)')
# Fractional coverage: pass 2's replay on the same fragments, alike.
if r2 is not None and r2["differing"] != 0:
    alone = r2["alone_in_quad"]
    if expect == "clean" or alone["checked"] != r2["differing"] or alone["identical"] != r2["differing"]:
        bad.append(f'pass 2\'s replay: of {r2["differing"]} differing fragments {alone["identical"]} are the '
                   f'oracle\'s bits alone in a quad ({alone["checked"]} checked)')
    else: print(f'  (softpipe\'s fault in pass 2\'s replay: {r2["differing"]} fragments, all identical alone in a 2x2 quad)')
for b in bad: print(f'FAIL: {name}: {b}')
sys.exit(1 if bad else 0)
PY
done
# Not stale: fractional coverage's quad fault shows on softpipe somewhere
# (else softpipe changed, and the rule above should go).
if [ ! -s "$out/quad-fault.txt" ]; then
  echo "FAIL: no fractional scene shows softpipe's quad fault: tighten tests/softpipe_test.sh"; failed=1
else
  echo "fractional coverage's quad fault on $(wc -l <"$out/quad-fault.txt") scenes, every fragment the oracle's bits alone in its quad"
fi
# The verdict can say "outside" here too: each deliberate fault of the GL
# side (gpu/gl_program.cpp kGlMutations) on crest with the paper's discard,
# clean here without one (fractional crest has the quad fault's outside
# pixels already), must put pixels outside.
for mutation in varying coefficient coverage ycbcr; do
  rc=0
  TURF_GL_MUTATION=$mutation "$turf" parity "$src/tests/scenes/crest_discard.json" -o "$out/m-$mutation" >"$out/m-$mutation.txt" 2>&1 || rc=$?
  line=$(grep -o "[0-9]* of the [0-9]* differing pixels are OUTSIDE[^;]*" "$out/m-$mutation.txt" || true)
  if [ $rc != 2 ] || [ -z "$line" ]; then
    echo "FAIL: mutation $mutation: exit $rc, not reported outside: $(head -c 600 "$out/m-$mutation.txt")"; failed=1
  else
    echo "mutation $mutation: $line"
  fi
done
[ $failed = 0 ] || exit 1
echo "softpipe: replay bit-identical, every step within GLSL's precision and no pixel outside GL's rules on every scene but the listed ones and those with fractional coverage, where every replayed difference is its neighbours' doing; every mutation outside"
