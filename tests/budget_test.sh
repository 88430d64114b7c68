#!/usr/bin/env bash
# `turf budget --quick` on two scenes: every term is a number, each noise
# is in (0, total), the terms added in quadrature come within 5 % of the
# measured total (docs/study/budget.md has the full run), each term lies
# near its measured value, the BTF agrees with the tile truth at its own
# samples, flat ground's proxy term is small against crest's, the plot
# is a real PNG, and what repeats with the tile shows periodic, not turned.
set -euo pipefail
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$1" budget --quick --scene flat_top --scene crest -o "$out" >/dev/null
header=$(head -1 "$out/budget.csv")
want="scene,pixels,truth_noise,bake_noise,bake_noise_uncompressed,texel_truth_noise,sampled_truth_noise,exact_truth_noise,consistency,consistency_sys,pca,texels,directions,proxy,texels_sys,directions_sys,proxy_sys,total,total_sys,budget,budget_sys,worst_correlation,silhouette_iou,coverage_difference,seconds,pca_noise,pca_sys,frame_rmse,edge_pixels,edge_rmse,interior_rmse,edge_position_px,edge_signed_px,tile_f_render,tile_f_render_scattered,tile_f_truth,tile_f_truth_scattered,seam_pixels,seam_rmse,away_from_seam_rmse,frame_ssim,worst_pair"
[ "$header" = "$want" ] || { echo "FAIL: header is '$header'"; exit 1; }
# Numbers as numbers (awk compares a word such as "nan" as a string); every
# noise in (0, total); each term within 25 % of what this seeded run
# measured on 2026-12-24 (the same bytes on every run: a change past that
# is a change of the method, to be looked at and the band moved on purpose).
awk -F, -v want_flat_top="0.0370 0.0260 0.0151 0.0314 0.0408 0.0266" \
        -v want_crest="0.0410 0.0234 0.0144 0.0375 0.0418 0.0316" '
  function number(v) { return v ~ /^-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?$/ }
  NR > 1 {
    for (i = 2; i <= 41; ++i) if (!number($i)) { print "FAIL: column " i " of " $1 " is " $i; bad = 1 }
    # What repeats with the tile (tile_f_render 34, its scattered 35,
    # tile_f_truth 36, 37; frame_ssim 41): the periodic tile shows in the
    # render of flat_top, seen from above (measured F 28.31 against 1.18
    # scattered), and the SSIM is a fraction.
    if ($1 == "flat_top" && !($34 > 5 * $35)) { print "FAIL: flat_top: F " $34 " against " $35 " scattered"; bad = 1 }
    if (!($41 > 0 && $41 <= 1)) { print "FAIL: " $1 ": SSIM " $41; bad = 1 }
    # The edge band of the whole frame and interior (frame_rmse 28, edge_pixels
    # 29, edge_rmse 30, interior_rmse 31, edge_position_px 32): the two
    # split the frame (its RMSE between theirs; flat_top, seen from above,
    # has no edge), and on crest, where the sky meets the hill, the band
    # holds pixels and is the worse part.
    lo = $29 > 0 && $30 < $31 ? $30 : $31; hi = $29 > 0 && $30 > $31 ? $30 : $31
    if (!($28 >= lo - 1e-6 && $28 <= hi + 1e-6 && $32 >= 0 && $32 < 5)) {
      print "FAIL: " $1 ": edges " $28 " " $29 " " $30 " " $31 " " $32; bad = 1 }
    if ($1 == "crest" && !($29 > 0 && $30 > 2 * $31)) { print "FAIL: crest: the edge band " $30 " against the interior " $31; bad = 1 }
    if (!($2 > 1000)) { print "FAIL: " $1 " has " $2 " grass pixels"; bad = 1 }
    split("3 4 5 6 7 8 26", noise, " ")
    for (k in noise) { i = noise[k]; if (!($i > 0 && $i < $18)) { print "FAIL: " $1 ": noise column " i " is " $i " against the total " $18; bad = 1 } }
    r = $20 / $18; if (r < 0.95 || r > 1.05) { print "FAIL: " $1 ": budget / total = " r; bad = 1 }
    # The BTF and the tile truth at its own samples are one function: noise alone.
    if (!($10 < 0.2 * $18)) { print "FAIL: " $1 ": check " $10 " against total " $18; bad = 1 }
    want = $1 == "flat_top" ? want_flat_top : $1 == "crest" ? want_crest : ""
    if (want == "") { print "FAIL: unexpected scene " $1; bad = 1; next }
    split(want, w, " "); split("18 19 11 12 13 14", col, " ")
    for (k = 1; k <= 6; ++k) { v = $(col[k]); if (v < 0.75 * w[k] || v > 1.25 * w[k]) { print "FAIL: " $1 ": column " col[k] " is " v ", measured " w[k] " (25 % band)"; bad = 1 } }
    proxy[$1] = $17; seen[$1] = 1 }
  END { if (!seen["flat_top"] || !seen["crest"]) { print "FAIL: a scene is missing"; bad = 1 }
        # Measured: 0.0033 against 0.0101 (0.0449 before the depth step
        # judged a crest by how deep its ray gets, reachDepth).
        if (!(proxy["flat_top"] < 0.5 * proxy["crest"])) { print "FAIL: proxy term flat_top " proxy["flat_top"] " vs crest " proxy["crest"]; bad = 1 }
        exit bad }' "$out/budget.csv"
[ "$(head -c 4 "$out/budget.png" | od -An -c | tr -d ' ')" = "211PNG" ] || { echo "FAIL: budget.png is not a PNG"; exit 1; }
# Turned tiling (docs/design.md §1.4): nothing repeats with the tile in the
# render, F within noise of the scattered grouping's (measured 1.47 against
# 1.31 on flat_top).
"$1" budget --quick --turned --scene flat_top -o "$out/turned" >"$out/turned.txt" 2>&1 || { cat "$out/turned.txt"; echo "FAIL: budget --turned"; exit 1; }
awk -F, 'NR == 2 { if (!($34 < 1.5 * $35)) { print "FAIL: turned flat_top: F " $34 " against " $35 " scattered"; exit 1 } }' "$out/turned/budget.csv" || exit 1
grep -q '^Tiling: turned' "$out/turned/budget.md" || { echo "FAIL: the turned budget does not say so"; exit 1; }
grep -q '| crest |' "$out/budget.md" || { echo "FAIL: budget.md has no crest row"; exit 1; }
grep -q '^## Edges and interior' "$out/budget.md" || { echo "FAIL: budget.md has no edges table"; exit 1; }
# The render knobs' table: every scene, the paper's row and six knobs,
# numbers in (0, 1); on crest all the knobs together beat the paper's
# configuration (measured 0.0332 against 0.0410; 0.0406 against 0.0612
# before reachDepth, whose crest edge the 16 samples had smoothed), and so
# does fractional coverage alone (its edge band).
[ "$(head -1 "$out/budget_knobs.csv")" = "scene,knob,total,texels" ] || { echo "FAIL: budget_knobs.csv header"; exit 1; }
awk -F, 'function number(v) { return v ~ /^[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?$/ }
         NR > 1 { n[$1]++; if (!(number($3) && number($4) && $3 > 0 && $3 < 1 && $4 > 0 && $4 < 1)) { print "FAIL: " $0; bad = 1 }
                  total[$1 "," $2] = $3 }
         END { if (n["flat_top"] != 7 || n["crest"] != 7) { print "FAIL: knob rows " n["flat_top"] ", " n["crest"]; bad = 1 }
               if (!(total["crest,pyramid + parallax + 16 samples"] < 0.9 * total["crest,paper"])) { print "FAIL: the knobs on crest"; bad = 1 }
               if (!(total["crest,fractional"] < total["crest,paper"])) { print "FAIL: fractional coverage on crest"; bad = 1 }
               exit bad }' "$out/budget_knobs.csv"
grep -q '^## The render knobs closer to the truth' "$out/budget.md" || { echo "FAIL: no knob table"; exit 1; }
echo "budget: ok"
