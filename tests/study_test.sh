#!/usr/bin/env bash
# `turf study --quick` on one scene: the CSV has its columns, error against
# the uncompressed BTF — rendered from an asset rebuilt from the baked images
# without the PCA (lab/study.cpp identityAsset), so not zero by construction —
# falls as luminance coefficients rise, to float rounding (< 1e-5) with all of
# them; SSIM stays in [0, 1], and every picture is a real PNG.
set -euo pipefail
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$1" study --quick --repeats 1 --scene flat_top -o "$out" >/dev/null
header=$(head -1 "$out/study.csv")
want="scene,knob,value,btf_resolution,views,lights,bake_samples,luma_coefficients,chroma_coefficients,seam_blending,direction_interpolation,lod,cpu_ms,gl_ms,memory_mib,rmse_vs_truth,psnr_vs_truth,ssim_vs_truth,rmse_vs_uncompressed,psnr_vs_uncompressed,ssim_vs_uncompressed,uncompressed_exact,truth_noise_rmse,cpu_q1_ms,cpu_q3_ms,gl_q1_ms,gl_q3_ms,samples,pyramid,edge_pixels,edge_rmse_vs_truth,interior_rmse_vs_truth,edge_position_px,edge_signed_px"
[ "$header" = "$want" ] || { echo "FAIL: header is '$header'"; exit 1; }
[ -s "$out/study.md" ] || { echo "FAIL: no study.md"; exit 1; }
# Luma rows in order of coefficients: RMSE against the uncompressed BTF
# (column 19) must not rise (allowing 1e-6 of rounding), the comparison must
# be the independent one (uncompressed_exact, column 22), the first row must
# be far from it and the last within float rounding.
awk -F, '$2 == "luma" { if (n++ && $19 > prev + 1e-6) { print "FAIL: rmse rises at " $3 ": " $19 " > " prev; bad = 1 }
                        if ($22 != 1) { print "FAIL: not compared with the rebuilt images: " $0; bad = 1 }
                        if (n == 1) first = $19; prev = $19; last = $19 }
         END { if (n < 6) { print "FAIL: only " n " luma rows"; exit 1 }
               if (!(first > 1e-3)) { print "FAIL: 4 coefficients should be visibly off, rmse " first; exit 1 }
               if (!(last < 1e-5)) { print "FAIL: all coefficients should reproduce the images, rmse " last; exit 1 }
               exit bad }' "$out/study.csv"
# Every knob of the issue has rows; every error is a number; SSIM in [0, 1].
for knob in luma chroma seam_blending direction_interpolation samples lod pyramid btf_resolution btf_resolution_pyramid direction_set bake_samples; do
    grep -q "^flat_top,$knob," "$out/study.csv" || { echo "FAIL: no $knob rows"; exit 1; }
done
# The edge band and the interior (columns 30 to 34): the frame's RMSE lies
# between the two; the edge's position error is a pixel count.
awk -F, 'NR > 1 { if (!($16 > 0) || $18 < 0 || $18 > 1 || $21 < 0 || $21 > 1.000001 || !($23 > 0)) { print "FAIL: bad errors in " $0; bad = 1 }
                  lo = $31 < $32 ? $31 : $32; hi = $31 > $32 ? $31 : $32
                  if (!($30 >= 0 && $16 >= lo - 1e-9 && $16 <= hi + 1e-9 && $33 >= 0 && $33 < 10)) { print "FAIL: edges in " $0; bad = 1 } }
         END { exit bad }' "$out/study.csv"
for png in pareto.png blades.png scaling.png figure5.png truth_flat_top.png; do
    head -c 8 "$out/$png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || { echo "FAIL: $png is not a PNG"; exit 1; }
done
[ "$(wc -l < "$out/blades.csv")" -ge 4 ] || { echo "FAIL: blades.csv has too few rows"; exit 1; }
# Figure 5's captions and the plot scripts' labels, on this same output.
TURF_STUDY_OUT="$out" "$(dirname "$0")/labels_test.sh" "$1" "$(cd "$(dirname "$0")/.." && pwd)" study
# One knob alone (--knob coverage, crest): study.md names the command and
# holds that knob's section only, no scaling files are written, the CSV has
# the knob's two rows, and fractional coverage's edge band is below the
# paper's discard's against the truth (the knob measures what it names).
"$1" study --quick --repeats 1 --scene crest --knob coverage -o "$out/knob" >/dev/null
head -1 "$out/knob/study.md" | grep -q "^Made by \`turf study --quick --knob coverage -o $out/knob\`" ||
  { echo "FAIL: --knob: study.md does not name the command"; exit 1; }
[ "$(grep '^### ' "$out/knob/study.md")" = "### coverage" ] || { echo "FAIL: --knob: other sections in study.md"; exit 1; }
[ ! -e "$out/knob/blades.csv" ] && [ ! -e "$out/knob/scaling.gp" ] || { echo "FAIL: --knob wrote the scaling files"; exit 1; }
python3 - "$out/knob/study.csv" <<'PY' || { echo "FAIL: --knob coverage rows"; exit 1; }
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
band = {r["value"]: float(r["edge_rmse_vs_truth"]) for r in rows if r["knob"] == "coverage"}
sys.exit(0 if len(rows) == 2 and set(band) == {"discard", "fractional"} and band["fractional"] < 0.5 * band["discard"] else 1)
PY
echo "1 passed, 0 failed"
