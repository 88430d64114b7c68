#!/usr/bin/env bash
# `turf explain` in a real browser: headless Chromium (Debian's package)
# loads the page from disk, takes a screenshot, and the page's own check
# (written into <body data-check>) must report every image loaded and no
# script error; the console must show no error either. Before that, step 5
# must show the coefficient counts the asset has, each once, the tile must
# come from the cache on a second run, and the depth caption must say what
# red is only where there is red.
set -euo pipefail
turf="$1"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The first run bakes the preset with its images into the cache, a second
# reuses it (it baked again on every run before); --spp sets the truth's paths.
TURF_CACHE="$out/cache" "$turf" explain "$2" --preset test --spp 4 -o "$out/page" > "$out/first.log" 2>&1
grep -q 'baking preset "test" with its images' "$out/first.log" || { echo "FAIL: the first run did not bake"; cat "$out/first.log"; exit 1; }
grep -q 'ground truth (4 paths per pixel)' "$out/first.log" || { echo "FAIL: --spp 4 not used"; cat "$out/first.log"; exit 1; }
TURF_CACHE="$out/cache" "$turf" explain "$2" --preset test --spp 4 -o "$out/page" > "$out/second.log" 2>&1
! grep -q 'baking' "$out/second.log" || { echo "FAIL: the second run baked again"; cat "$out/second.log"; exit 1; }
# The depth caption names red only where a depth map holds the sentinel.
grep -q 'no texel holds the sentinel\|red is the sentinel -1</b> ([0-9]* texels' "$out/page/index.html" ||
  { echo "FAIL: the depth caption"; exit 1; }
# Step 5 reconstructs with counts the asset really has: the spectrum's own
# "Y (N kept)" gives N; the heading names ascending counts, none twice, none
# above N, ending at N; one reconstruction image per count, no two the same.
page="$out/page/index.html"
kept=$(grep -o 'Y ([0-9]* kept)' "$page" | head -1 | tr -dc '0-9')
[ -n "$kept" ] || { echo "FAIL: the spectrum names no kept Y count"; exit 1; }
heading=$(grep -o '<h2>5\. Reconstruction with [^<]*' "$page" || true)
counts=$(echo "$heading" | sed 's/.*Reconstruction with //; s/ coefficients.*//; s/ and /, /' | tr -d ' ' | tr ',' ' ')
echo "step 5: '$heading' (the asset keeps $kept)"
[ -n "$counts" ] || { echo "FAIL: no step 5 heading"; exit 1; }
prev=0; last=0; n=0
for c in $counts; do
    case "$c" in ''|*[!0-9]*) echo "FAIL: '$c' in the step 5 heading is not a count"; exit 1 ;; esac
    [ "$c" -gt "$prev" ] || { echo "FAIL: counts not ascending or repeated: $counts"; exit 1; }
    [ "$c" -le "$kept" ] || { echo "FAIL: count $c is more than the $kept the asset keeps"; exit 1; }
    prev=$c; last=$c; n=$((n + 1))
done
[ "$last" = "$kept" ] || { echo "FAIL: the last count $last is not the asset's $kept"; exit 1; }
[ "$n" -ge 2 ] || { echo "FAIL: only $n count(s) for an asset that keeps $kept"; exit 1; }
grep -q "This bake keeps $kept luminance coefficients" "$page" || { echo "FAIL: the text does not say which counts and why"; exit 1; }
recs=$(grep -o '<img src="rec[0-9]*\.png"' "$page" | tr -dc '0-9\n' | tr '\n' ' ' | sed 's/ $//')
[ "$recs" = "$(echo $counts)" ] || { echo "FAIL: panels '$recs' are not the counts '$counts'"; exit 1; }
sums=$(for c in $counts; do md5sum < "$out/page/rec$c.png"; done)
[ "$(echo "$sums" | sort -u | wc -l)" = "$n" ] || { echo "FAIL: two reconstruction panels are the same image"; exit 1; }
chrome=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chrome" ] || { echo "FAIL: chromium is not installed (scripts/setup-deps installs it)"; exit 1; }
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --enable-logging=stderr --v=0)
timeout 120 "$chrome" "${flags[@]}" --user-data-dir="$out/p1" --window-size=1100,3000 \
  --screenshot="$out/shot.png" "file://$out/page/index.html" 2>"$out/shot.log" >/dev/null || true
[ -s "$out/shot.png" ] || { echo "FAIL: no screenshot"; cat "$out/shot.log"; exit 1; }
timeout 120 "$chrome" "${flags[@]}" --user-data-dir="$out/p2" --dump-dom "file://$out/page/index.html" \
  >"$out/dom.html" 2>"$out/dom.log" || true
check=$(grep -o 'data-check="[^"]*"' "$out/dom.html" || true)
echo "page check: $check"
case "$check" in
  *"broken 0 errors 0"*) ;;
  *) echo "FAIL: the page did not load cleanly"; exit 1 ;;
esac
images=$(echo "$check" | sed -n 's/.*images \([0-9]*\).*/\1/p')
[ "${images:-0}" -ge 15 ] || { echo "FAIL: only ${images:-0} images"; exit 1; }
if grep -h ':CONSOLE(' "$out/shot.log" "$out/dom.log" | grep -qiE 'error|uncaught'; then
  echo "FAIL: console errors:"; grep -h ':CONSOLE(' "$out/shot.log" "$out/dom.log"; exit 1
fi
echo "1 passed, 0 failed"
