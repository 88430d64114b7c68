#!/usr/bin/env bash
# `turf budget --quick` on two scenes: every term is a number, each noise
# is below the total, the terms added in quadrature come within 15 % of the
# measured total (quick mode is noisy; docs/study/budget.md has the full
# run), the BTF agrees with the tile truth at its own samples, flat
# ground's proxy term is small against crest's, and the plot is a real PNG.
set -euo pipefail
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$1" budget --quick --scene flat_top --scene crest -o "$out" >/dev/null
header=$(head -1 "$out/budget.csv")
want="scene,pixels,truth_noise,bake_noise,bake_noise_uncompressed,texel_truth_noise,sampled_truth_noise,exact_truth_noise,consistency,consistency_sys,pca,texels,directions,proxy,texels_sys,directions_sys,proxy_sys,total,total_sys,budget,budget_sys,worst_correlation,silhouette_iou,coverage_difference,seconds,pca_noise,pca_sys,worst_pair"
[ "$header" = "$want" ] || { echo "FAIL: header is '$header'"; exit 1; }
awk -F, 'NR > 1 { for (i = 3; i <= 24; ++i) if (!($i >= -1)) { print "FAIL: column " i " of " $1 " is " $i; bad = 1 }
                  if (!($2 > 1000)) { print "FAIL: " $1 " has " $2 " grass pixels"; bad = 1 }
                  if (!($3 < $18 && $4 < $18)) { print "FAIL: " $1 ": a noise is above the total"; bad = 1 }
                  r = $20 / $18; if (r < 0.85 || r > 1.15) { print "FAIL: " $1 ": budget / total = " r; bad = 1 }
                  # The BTF and the tile truth at its own samples are one function: noise alone.
                  if (!($10 < 0.25 * $18)) { print "FAIL: " $1 ": check " $10 " against total " $18; bad = 1 }
                  proxy[$1] = $17 }
         END { if (!(proxy["flat_top"] < 0.5 * proxy["crest"])) { print "FAIL: proxy term flat_top " proxy["flat_top"] " vs crest " proxy["crest"]; bad = 1 }
               exit bad }' "$out/budget.csv"
[ "$(head -c 4 "$out/budget.png" | od -An -c | tr -d ' ')" = "211PNG" ] || { echo "FAIL: budget.png is not a PNG"; exit 1; }
grep -q '| crest |' "$out/budget.md" || { echo "FAIL: budget.md has no crest row"; exit 1; }
# The render knobs' table: every scene, the paper's row and four knobs, numbers in (0, 1).
[ "$(head -1 "$out/budget_knobs.csv")" = "scene,knob,total,texels" ] || { echo "FAIL: budget_knobs.csv header"; exit 1; }
awk -F, 'NR > 1 { n[$1]++; if (!($3 > 0 && $3 < 1 && $4 > 0 && $4 < 1)) { print "FAIL: " $0; bad = 1 } }
         END { if (n["flat_top"] != 5 || n["crest"] != 5) { print "FAIL: knob rows " n["flat_top"] ", " n["crest"]; bad = 1 }
               exit bad }' "$out/budget_knobs.csv"
grep -q '^## The render knobs closer to the truth' "$out/budget.md" || { echo "FAIL: no knob table"; exit 1; }
echo "budget: ok"
