#!/usr/bin/env bash
# `turf explain` in a real browser: headless Chromium (Debian's package)
# loads the page from disk, takes a screenshot, and the page's own check
# (written into <body data-check>) must report every image loaded and no
# script error; the console must show no error either.
set -euo pipefail
turf="$1"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$turf" explain "$2" --preset test -o "$out/page" >/dev/null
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
