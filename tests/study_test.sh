#!/usr/bin/env bash
# `turf study --quick` on one scene: the CSV has its columns, and the error
# against the uncompressed BTF falls as luminance coefficients rise.
set -euo pipefail
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$1" study --quick --repeats 1 --scene flat_top -o "$out" >/dev/null
header=$(head -1 "$out/study.csv")
want="scene,knob,value,luma_coefficients,chroma_coefficients,seam_blending,cpu_ms,gl_ms,memory_mib,rmse_vs_uncompressed,psnr_vs_uncompressed"
[ "$header" = "$want" ] || { echo "FAIL: header is '$header'"; exit 1; }
[ -s "$out/study.md" ] || { echo "FAIL: no study.md"; exit 1; }
# Luma rows in order of coefficients: RMSE must not rise (allowing 1e-9).
awk -F, '$2 == "luma" { if (n++ && $10 > prev + 1e-9) { print "FAIL: rmse rises at " $3 ": " $10 " > " prev; bad = 1 } prev = $10; last = $10 }
         END { if (n < 6) { print "FAIL: only " n " luma rows"; exit 1 } if (last != 0) { print "FAIL: all coefficients should be exact, rmse " last; exit 1 } exit bad }' "$out/study.csv"
echo "1 passed, 0 failed"
