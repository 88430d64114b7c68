#!/usr/bin/env bash
# Layering.IncludesFollowTheGraph: every #include "folder/..." in a folder's
# sources names a folder its layer may see (README.md, docs/design.md §7):
#   app -> lab -> {truth -> bake, raster, gpu} -> scene -> btf -> {shaders, base}
# bake sees btf and base only; raster and gpu never see each other.
set -euo pipefail
cd "$1"
declare -A allowed=(
  [base]="base"
  [shaders]="shaders"
  [btf]="btf base shaders"
  [scene]="scene btf base shaders"
  [bake]="bake btf base"
  [truth]="truth bake scene btf base shaders"
  [raster]="raster scene btf base shaders"
  [gpu]="gpu scene btf base shaders"
  [lab]="lab truth bake raster gpu scene btf base shaders"
  [app]="app lab truth bake raster gpu scene btf base shaders"
)
bad=0
for folder in "${!allowed[@]}"; do
  while IFS=: read -r file line text; do
    [ -n "$file" ] || continue
    target=$(sed -E 's/.*#include "([a-z_]+)\/.*/\1/' <<<"$text")
    case " ${allowed[$folder]} " in
      *" $target "*) ;;
      *) echo "FAIL: $file:$line includes $target/, which $folder/ may not see"; bad=1 ;;
    esac
  done < <(grep -Hn -E '^#include "[a-z_]+/' "$folder"/*.h "$folder"/*.cpp "$folder"/*.glsl "$folder"/glsl/* 2>/dev/null || true)
done
[ $bad = 0 ] && echo "1 passed, 0 failed"
exit $bad
