#!/usr/bin/env bash
# The portable replay kit (docs/parity.md), as a GPU machine would meet it.
#   kit_test.sh TURF SOURCE_DIR PART, PART one of:
#   kit     a kit of one scene, copied into an empty folder, runs with a clean
#           environment from another folder and replays bit-identical, and
#           its whole frame is judged pixel by pixel (a mutated GL side of
#           the runner: outside); its
#           runner needs only the C library (ldd, readelf); `turf parity
#           --compare` reads it back; one changed bit of the oracle's outputs
#           is found; a truncated texture, a bad field, a kit of another
#           version and a folder that is not a kit are refused by name;
#   bundle  scripts/gpu-parity make / run / report over every parity scene:
#           under 38 MB, every scene bit-identical on this machine's GL,
#           replay and the whole frame.
# Exit 77 (skipped) without a GL context unless TURF_REQUIRE_GL=1.
set -euo pipefail
turf="$1"
src="$2"
part="$3"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
unset DISPLAY
# "A clean environment" keeps only the sanitizers' settings (a sanitized
# build's runner reads them).
clean_env=(env -i)
for v in ASAN_OPTIONS LSAN_OPTIONS UBSAN_OPTIONS; do
  [ -n "${!v:-}" ] && clean_env+=("$v=${!v}")
done
if ! "$turf" render "$src/tests/scenes/pole.json" --backend gl -o "$out/probe.png" >/dev/null 2>&1; then
  [ "${TURF_REQUIRE_GL:-0}" = 1 ] && fail "no GL context (TURF_REQUIRE_GL=1)"
  echo "no GL context: skipped"; exit 77
fi

case "$part" in
kit)
  "$turf" parity "$src/tests/scenes/occluders.json" --kit "$out/made/occ" | tee "$out/made.txt"
  grep -q "grass fragments" "$out/made.txt" || fail "no summary line from --kit"
  # The runner: the C library and nothing else (no libstdc++, Embree, TBB,
  # OpenImageIO, GLFW, epoxy; libEGL is opened at run time).
  runner="$out/made/occ/turf-replay"
  if [ -n "${TURF_SANITIZED:-}" ]; then
    echo "a sanitized build links its runtime and libstdc++: the runner's libraries are checked in the Release build"
  else
  needed=$(readelf -d "$runner" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | sort | tr '\n' ' ')
  echo "NEEDED: $needed"
  for lib in $needed; do
    case "$lib" in libc.so.*|libm.so.*|libdl.so.*|libpthread.so.*|ld-linux*) ;;
      *) fail "turf-replay needs $lib" ;; esac
  done
  ldd "$runner" | tee "$out/ldd.txt"
  while read -r lib _; do
    case "$lib" in linux-vdso.so.*|libc.so.*|libm.so.*|libdl.so.*|libpthread.so.*|/lib64/ld-linux*|ld-linux*) ;;
      *) fail "ldd of turf-replay lists $lib" ;; esac
  done <"$out/ldd.txt"
  # The newest C library it needs: 2.34 (RHEL 9, Ubuntu 22.04), with
  # gpu/replay_glibc.cpp standing in for the static runtime's arc4random
  # (2.36) and _dl_find_object (2.35), unexported.
  glibc=$(objdump -T "$runner" | grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -1)
  echo "needs $glibc"
  case "$glibc" in GLIBC_2.[0-9]|GLIBC_2.[0-2][0-9]|GLIBC_2.3[0-4]) ;; *) fail "turf-replay needs $glibc (docs/parity.md says 2.34)" ;; esac
  if objdump -T "$runner" | grep -qE ' (arc4random|_dl_find_object)$'; then
    fail "turf-replay exports its arc4random or _dl_find_object (the driver would call them)"
  fi
  fi
  kb=$(du -sk "$out/made/occ" | cut -f1)
  [ "$kb" -lt 30720 ] || fail "the kit is $kb KB"

  # From an empty folder, with a clean environment, run from elsewhere.
  mkdir -p "$out/empty" "$out/elsewhere"
  cp -r "$out/made/occ" "$out/empty/"
  kit="$out/empty/occ"
  (cd "$out/elsewhere" && "${clean_env[@]}" "$kit/turf-replay") | tee "$out/run.txt"
  grep -q ": 0 of [0-9,]* fragments differ from the oracle's bits (max 0 ULP)" "$out/run.txt" ||
    fail "replay from the kit is not bit-identical"
  [ -f "$kit/gpu/run.json" ] && [ -f "$kit/gpu/color.f32" ] && [ -f "$kit/gpu/depth_keep.f32" ] ||
    fail "turf-replay wrote no outputs into the kit"
  "$turf" parity --compare "$kit" | tee "$out/compare.txt"
  python3 - "$kit/report/summary.json" <<'EOF' || fail "summary.json of --compare"
import json, sys
j = json.load(open(sys.argv[1]))
r = j["replay"]
assert r["pixels"] > 1000 and r["differing"] == 0 and r["max_ulp"] == 0, r
assert r["ulp_histogram"]["0"] == r["pixels"], r
assert j["renderer"] and j["renderer"] != "(unknown)", j
# The whole frame the runner drew: on llvmpipe, clipped as llvmpipe does,
# every pixel the oracle's bits; what `turf render` gives by default
# judged within GL's rules.
pl, v = j["pipeline"], j["pipeline_verdict"]
assert j["clipper"] == "llvmpipe" and pl["pixels"] == 240 * 160, j
assert pl["coverage_differing"] == pl["color_differing"] == pl["depth_differing"] == 0, pl
assert v["differing"] == 0 and v["outside"] == 0 and v["capture_unlike_render"] == 0 and v["subpixel_bits"] > 0, v
d = j["render_default_guard_band"]
# Without a verdict only pass 2's keep on one side at a pixel or two
# (fractional coverage, the default; tests/gl_test.cpp's bound).
assert d["differing"] > 0 and d["outside"] == 0, d
assert d["no_verdict"] == d["no_verdict_silhouette"] and d["no_verdict"] * 4000 <= pl["covered"], d
s = j["steps"]
assert 0 < s["fragments"] <= 4096 and s["stride"] >= 1, s
assert s["first_divergence"]["output"] == 0 and s["max_ulp"]["output"] == 0, s
assert set(s["max_ulp_by_value"]) <= {"exit_distance", "reach_depth", "coverage"}, s
p = s["precision"]
diverging = s["fragments"] - s["first_divergence"]["none"]
assert p["within_glsl"] + p["outside_glsl"] + p["no_verdict"] == diverging and p["outside_glsl"] == 0, s
EOF
  [ -f "$kit/report/replay_ulp.png" ] && [ -f "$kit/report/pipeline_verdict.png" ] || fail "no heat-maps from --compare"
  [ -f "$kit/gpu/pipeline/capture_inputs.f32" ] || fail "turf-replay drew no whole frame"

  # The GL side broken on the machine of the kit (the runner's own program,
  # TURF_GL_MUTATION as in Parity.GlMutationsAreReportedOutside): the
  # per-pixel verdict says outside, and --compare exits 2.
  for m in coverage varying; do
    cp -r "$kit" "$out/mutated-$m"
    (cd "$out/elsewhere" && "${clean_env[@]}" TURF_GL_MUTATION=$m "$out/mutated-$m/turf-replay" --quiet)
    rc=0
    "$turf" parity --compare "$out/mutated-$m" >"$out/mutated-$m.txt" || rc=$?
    [ $rc = 2 ] || fail "--compare of the $m mutation exits $rc, not 2: $(cat "$out/mutated-$m.txt")"
    grep -q "pixels are OUTSIDE GL's rules: the first at pixel" "$out/mutated-$m.txt" ||
      fail "the $m mutation: $(cat "$out/mutated-$m.txt")"
    grep -q "^\*\*Fail" "$out/mutated-$m/report/report.md" || fail "the $m mutation: report.md says no fail"
    echo "mutation $m: $(grep -o "[0-9]* of the [0-9]* differing pixels are OUTSIDE[^;]*" "$out/mutated-$m.txt")"
  done

  # One bit of the oracle's colour flipped: both the runner and --compare see it.
  cp -r "$out/made/occ" "$out/flipped"
  python3 - "$out/flipped/oracle/color.f32" "$out/flipped/pixels.u32" <<'EOF'
import struct, sys
with open(sys.argv[1], "r+b") as f:
    f.seek(4 * 4 * 100)          # fragment 100, red
    v = struct.unpack("<I", f.read(4))[0]
    f.seek(4 * 4 * 100)
    f.write(struct.pack("<I", v ^ 1))
EOF
  "$out/flipped/turf-replay" | tee "$out/flipped.txt"
  grep -q ": 1 of [0-9,]* fragments differ from the oracle's bits (max 1 ULP)" "$out/flipped.txt" ||
    fail "the runner did not see one flipped bit"
  rc=0
  "$turf" parity --compare "$out/flipped" >"$out/flipped-compare.txt" || rc=$?
  [ $rc = 2 ] || fail "--compare of a differing kit exits $rc, not 2"
  grep -q "1/[0-9]* fragments differ (max 1 ULP) from the oracle" "$out/flipped-compare.txt" || fail "--compare: $(cat "$out/flipped-compare.txt")"

  # The precision verdict: a GPU's step value moved to the edge of its
  # allowance is within GLSL's precision, one ULP past it outside.
  cp -r "$kit" "$out/moved"
  python3 - "$out/moved" <<'EOF' || fail "no step value with an allowance to move"
import struct, sys, json, os
d = sys.argv[1]
n = json.load(open(os.path.join(d, "kit.json")))["steps"]["values"]
allow = open(os.path.join(d, "oracle", "steps_allowance.u16"), "rb").read()
oracle = open(os.path.join(d, "oracle", "steps.f32"), "rb").read()
gpu = bytearray(open(os.path.join(d, "gpu", "steps.f32"), "rb").read())
def u16(i): return struct.unpack_from("<H", allow, 2 * i)[0]
def move(k, j, ulps):  # away from zero by `ulps` ULP
    bits = struct.unpack_from("<I", oracle, 4 * (k * n + j))[0]
    struct.pack_into("<I", gpu, 4 * (k * n + j), bits + ulps)
found = []
for k in range(len(allow) // (4 * n)):
    for j in range(n):
        bits = struct.unpack_from("<I", oracle, 4 * (k * n + j))[0]
        away = u16(2 * (k * n + j) + (1 if bits >> 31 == 0 else 0))  # above for +, below for -
        if 0 < away < 1000 and bits & 0x7F800000 not in (0, 0x7F800000):
            found.append((k, j, away))
            break
    if len(found) == 2: break
assert len(found) == 2, found
(k0, j0, a0), (k1, j1, a1) = found
move(k0, j0, a0)      # at the edge: allowed
move(k1, j1, a1 + 1)  # one past it
open(os.path.join(d, "gpu", "steps.f32"), "wb").write(gpu)
EOF
  rc=0
  "$turf" parity --compare "$out/moved" >"$out/moved.txt" || rc=$?
  python3 - "$out/moved/report/summary.json" <<'EOF' || fail "the verdict of moved step values: $(cat "$out/moved.txt")"
import json, sys
p = json.load(open(sys.argv[1]))["steps"]["precision"]
assert p["within_glsl"] >= 1 and p["outside_glsl"] == 1 and sum(p["outside_by_value"].values()) == 1, p
EOF
  grep -q "1 outside it" "$out/moved.txt" || fail "--compare's line: $(cat "$out/moved.txt")"

  # Refusals, each naming the file and what is wrong; nothing written.
  refuse() {  # WHAT EXPECTED-TEXT COMMAND...
    local what="$1" want="$2"; shift 2
    local rc=0
    "$@" >"$out/refusal.txt" 2>&1 || rc=$?
    [ $rc = 1 ] || fail "$what: exit $rc, not 1: $(cat "$out/refusal.txt")"
    grep -qF "$want" "$out/refusal.txt" || fail "$what: want \"$want\", got: $(cat "$out/refusal.txt")"
    echo "refused ($what): $(head -1 "$out/refusal.txt")"
  }
  cp -r "$out/made/occ" "$out/bad"
  rm -rf "$out/bad/gpu"
  truncate -s 1000 "$out/bad/textures/05-u_textures.eigenY.bin"
  refuse "truncated texture" "05-u_textures.eigenY.bin (texture u_textures.eigenY): 1000 bytes; the kit says 65536" "$out/bad/turf-replay"
  [ ! -e "$out/bad/gpu" ] || fail "a refused kit got outputs"
  cp "$out/made/occ/textures/05-u_textures.eigenY.bin" "$out/bad/textures/"
  version=$(sed -n 's/^ "version": \([0-9]*\)$/\1/p' "$out/bad/kit.json")
  [ -n "$version" ] || fail "kit.json has no version line"
  sed -i 's/^ "version": '"$version"'$/ "version": 99/' "$out/bad/kit.json"
  refuse "another version" "kit.json: version is not $version" "$out/bad/turf-replay"
  sed -i 's/^ "version": 99$/ "version": '"$version"'/; 0,/"internal_format": "GL_RGBA32I"/s//"internal_format": "GL_RGBA9"/' "$out/bad/kit.json"
  refuse "unknown GL name" "textures[0].internal_format is \"GL_RGBA9\"" "$out/bad/turf-replay"
  cp "$out/made/occ/kit.json" "$out/bad/kit.json"
  truncate -s 1000 "$out/bad/pipeline/proxy.mesh"
  refuse "truncated mesh" "pipeline/proxy.mesh (a mesh): 1000 bytes; the kit says" "$out/bad/turf-replay"
  cp "$out/made/occ/pipeline/proxy.mesh" "$out/bad/pipeline/"
  # An index past the mesh's vertices (the GPU would read past its buffer).
  python3 - "$out/bad/pipeline/proxy.mesh" <<'EOF'
import os, struct, sys
with open(sys.argv[1], "r+b") as f:
    f.seek(os.path.getsize(sys.argv[1]) - 4)
    f.write(struct.pack("<I", 0x7FFFFFFF))
EOF
  refuse "index past the vertices" "pipeline.proxy.file has an index 2147483647 past its" "$out/bad/turf-replay"
  [ ! -e "$out/bad/gpu" ] || fail "a refused kit got outputs"
  # The kit's scene changed after the kit was made: --compare cannot judge
  # the frame the GPU drew against another one.
  cp -r "$kit" "$out/rescened"
  sed -i 's/"width": *240/"width": 236/' "$out/rescened/pipeline/scene.json"
  grep -q '"width": *236' "$out/rescened/pipeline/scene.json" || fail "the scene has no width 240 to change"
  refuse "another scene" "prepares the scene into another frame than the kit's (width and height differs)" "$turf" parity --compare "$out/rescened"
  # Another BTF than this turf's (one texel of the kit's mean changed, the
  # GPU drew with it): the oracle here would judge another picture.
  cp -r "$kit" "$out/rebaked"
  python3 - "$out/rebaked/textures/04-u_textures.mean.bin" <<'EOF'
import struct, sys
with open(sys.argv[1], "r+b") as f:
    v = struct.unpack("<f", f.read(4))[0]
    f.seek(0)
    f.write(struct.pack("<f", v + 0.25))
EOF
  refuse "another BTF" "(the BTF's u_textures.mean differs)" "$turf" parity --compare "$out/rebaked"
  refuse "not a kit" "kit.json: cannot be read" "$out/made/occ/turf-replay" "$out/elsewhere"
  refuse "compare before running" "gpu/run.json: missing" "$turf" parity --compare "$out/made/occ"
  mkdir -p "$out/precious" && echo keep >"$out/precious/notes.txt"
  refuse "kit over a folder" "exists and is not a replay kit" "$turf" parity "$src/tests/scenes/pole.json" --kit "$out/precious"
  [ "$(cat "$out/precious/notes.txt")" = keep ] || fail "the folder was touched"
  echo '{"my": "data"}' >"$out/precious/kit.json"  # a kit.json that is not a kit's
  refuse "kit over a folder with another kit.json" "exists and is not a replay kit" "$turf" parity "$src/tests/scenes/pole.json" --kit "$out/precious"
  [ "$(cat "$out/precious/notes.txt")" = keep ] || fail "the folder with a foreign kit.json was touched"
  # A kit over an earlier kit is replaced whole.
  "$turf" parity "$src/tests/scenes/pole.json" --kit "$out/made/occ" >/dev/null
  grep -q '"fragments": 19200' "$out/made/occ/kit.json" || fail "the earlier kit was not replaced"
  # Fractional coverage: pass 2's replay and both passes of the whole frame
  # travel. A flipped bit of the GPU's pass-2 colour is found (exit 2); a
  # truncated pass-2 oracle and a pass-2 uniform set otherwise are refused.
  "$turf" parity "$src/tests/scenes/lawn_fractional.json" --kit "$out/frac" >/dev/null
  "$out/frac/turf-replay" >"$out/frac.txt"
  grep -q "pass 2's stage: 0 differ" "$out/frac.txt" || fail "fractional kit, the runner: $(cat "$out/frac.txt")"
  "$turf" parity --compare "$out/frac" >"$out/frac-compare.txt" || fail "fractional --compare: $(cat "$out/frac-compare.txt")"
  grep -q "pass 2's stage gives the oracle's bits on all of them" "$out/frac-compare.txt" ||
    fail "fractional --compare: $(cat "$out/frac-compare.txt")"
  cp "$out/frac/gpu/pass2_color.f32" "$out/pass2_color.f32"
  python3 - "$out/frac/gpu/pass2_color.f32" <<'EOF'
import sys
with open(sys.argv[1], "r+b") as f:
    b = bytearray(f.read(1)); b[0] ^= 1; f.seek(0); f.write(b)
EOF
  rc=0
  "$turf" parity --compare "$out/frac" >"$out/frac-flipped.txt" || rc=$?
  [ $rc = 2 ] || fail "a flipped bit of pass 2: --compare exit $rc, not 2"
  grep -q "pass 2's stage on them: 1 differ (max 1 ULP)" "$out/frac-flipped.txt" ||
    fail "a flipped bit of pass 2 not found: $(cat "$out/frac-flipped.txt")"
  cp "$out/pass2_color.f32" "$out/frac/gpu/"
  cp "$out/frac/oracle/pass2_color.f32" "$out/pass2_oracle.f32"
  truncate -s 1000 "$out/frac/oracle/pass2_color.f32"
  refuse "truncated pass-2 oracle" "pass2_color.f32 (the oracle's pass-2 color): 1000 bytes" "$out/frac/turf-replay"
  cp "$out/pass2_oracle.f32" "$out/frac/oracle/pass2_color.f32"
  python3 - "$out/frac/kit.json" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
for u in j["pass2"]["uniforms"]:
    if u["name"] == "u_grass.coveragePass": u["bits"] = [b.replace("2", "1") for b in u["bits"]]
json.dump(j, open(sys.argv[1], "w"), indent=1)
EOF
  refuse "pass 2's uniforms" "(u_grass.coveragePass) must be 2, the job's 1" "$out/frac/turf-replay"
  ;;
bundle)
  TURF="$turf" "$src/scripts/gpu-parity" make "$out/bundle.tar.xz"
  bytes=$(stat -c %s "$out/bundle.tar.xz")
  echo "bundle: $bytes bytes"
  # 30.2 MB for sixteen scenes (27.8 MB for fourteen), 31.4 MB for
  # seventeen, 33.9 MB for eighteen with lawn_turned, 35.8 MB for nineteen
  # with crest_discard and fractional coverage the default (pass 2's files
  # in sixteen kits): a bound with room for a scene, not for a kit that
  # grows (a device machine carries 64 MiB).
  [ "$bytes" -lt 38000000 ] || fail "the bundle of the parity scenes is $bytes bytes (over 38 MB)"
  # As on the GPU machine: only the bundle, the script unpacked from it, no turf.
  mkdir "$out/there"
  cp "$out/bundle.tar.xz" "$out/there/"
  (cd "$out/there" && tar -xJf bundle.tar.xz ./gpu-parity && "${clean_env[@]}" PATH=/usr/bin:/bin bash gpu-parity run bundle.tar.xz OUT)
  [ "$(grep -c "fragments differ from the oracle's bits (max 0 ULP)" "$out/there/OUT/replay.txt")" = 19 ] ||
    fail "not every scene replayed bit-identical: $(cat "$out/there/OUT/replay.txt")"
  TURF="$turf" "$src/scripts/gpu-parity" report "$out/bundle.tar.xz" "$out/there/OUT/results.tar.xz" "$out/report"
  sed '/^The whole frame/,$d' "$out/report/report.md" >"$out/replay-table.md"
  sed -n '/^The whole frame/,$p' "$out/report/report.md" >"$out/frame-table.md"
  # Every step difference on this GL within GLSL's precision (or without a
  # verdict): none outside.
  [ "$(grep -c '| [0-9]* | 0 | [0-9]* | none |$' "$out/replay-table.md")" = 19 ] || fail "report.md: a step outside GLSL's precision"
  # The whole frame of every scene of one grass pass and one sample per
  # pixel, drawn there (fractional coverage's two passes included): on
  # llvmpipe every pixel the oracle's bits (0 differing, 0 outside); the
  # supersampled one says it has none.
  [ "$(grep -c '^| [a-z_]* | llvmpipe | [0-9]* | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | none |$' "$out/frame-table.md")" = 18 ] &&
    grep -q '^| lawn_fractional | llvmpipe |' "$out/frame-table.md" &&
    grep -q '^| parallax_samples | (no whole frame' "$out/frame-table.md" ||
    fail "report.md, the whole frame: $(cat "$out/frame-table.md")"
  # The replay table: on every scene none of the fragments differs; its
  # pass-2 group (fractional coverage, the default), lawn_fractional's
  # fragments, none differing; "-" where a scene has one grass pass.
  python3 - "$out/replay-table.md" <<'PY' || fail "report.md, replay (pass 2's too): $(cat "$out/replay-table.md")"
import sys
rows = [[c.strip() for c in l.strip().strip('|').split('|')] for l in open(sys.argv[1]) if l.startswith('| ')]
head, body = rows[0], [r for r in rows[1:] if not r[0].startswith('-')]
i = head.index("pass 2: fragments")
two = {r[0]: r[i:i + 3] for r in body}
one = [n for n, c in two.items() if c == ['-', '-', '-']]
frac = two.get("lawn_fractional", ['0'])
clean = all(int(r[2]) > 1000 and r[3:5] == ['0', '0'] for r in body)  # fragments, differing, max ULP
one_pass = {"flat_top", "grazing", "crest_discard"}  # silhouettes off, or the paper's discard
sys.exit(0 if clean and len(body) == 19 and set(one) == one_pass and int(frac[0]) > 1000 and frac[1:] == ['0', '0'] else 1)
PY
  # Fractional coverage's kit replays pass 2's stage too, on every fragment.
  python3 - "$out/report/lawn_fractional/summary.json" <<'PY' || fail "lawn_fractional: pass 2's replay"
import json, sys
j = json.load(open(sys.argv[1]))
p2, r = j.get("replay_pass2"), j["replay"]
sys.exit(0 if p2 and p2["pixels"] == r["pixels"] > 1000 and p2["differing"] == 0 and p2["kept"] > 20 else 1)
PY
  ;;
*) fail "unknown part $part" ;;
esac
echo "ok"
