#!/usr/bin/env bash
# The docs are checked like the include graph (tests/layering_test.sh):
#   1. every source file is named in its folder's README (a .cpp may be named
#      by its header: the two are one concept);
#   2. every cited section exists: "design.md §N" or "§N.M" names a heading
#      of docs/design.md, "style.md §N" a habit of docs/style.md;
#   3. every file a source or a doc cites under one of turf's folders is in
#      the repository (a folder, or a pattern with * or <...>, is not a file).
#   docs_test.sh SOURCE_DIR [readmes|sections|files]   (default: all three)
set -euo pipefail
cd "$1"
part="${2:-all}"
bad=0
fail() { echo "FAIL: $*"; bad=1; }
# The repository's files: git's list, else (no git) every file but .git and
# build trees; never empty, or every check would pass by reading nothing.
tracked() {
  local files
  files=$(git ls-files -- "$@" 2>/dev/null) ||
    files=$(find "$@" \( -name .git -o -name 'build*' \) -prune -o -type f -print | sed 's|^\./||')
  [ -n "$files" ] || { echo "FAIL: no files found under $*" >&2; exit 1; }
  printf '%s\n' "$files"
}
folders="app bake base btf cluster gpu lab raster reference_images scene scripts shaders tests truth"
all=$(tracked .)  # set -e: an empty list ends the test here, failed
grep -qx "tests/docs_test.sh" <<< "$all" || { echo "FAIL: the file list does not hold this test"; exit 1; }

if [ "$part" = all ] || [ "$part" = readmes ]; then
  for d in $folders; do
    readme="$d/README.md"
    [ -f "$readme" ] || { fail "$d/ has no README.md"; continue; }
    # The folder's own files and its code subfolders; data (scenes, corpora,
    # regressions, the small asset) is described, not listed.
    while IFS= read -r f; do
      base=$(basename "$f")
      case "$base" in README.md|CMakeLists.txt|.*) continue ;; esac
      case "$f" in tests/scenes/*|tests/data/*|tests/fuzz/corpus/*) continue ;; esac
      grep -qF -- "$base" "$readme" && continue
      case "$base" in *.cpp) grep -qF -- "${base%.cpp}.h" "$readme" && continue ;; esac
      fail "$f is not named in $readme"
    done < <(tracked "$d")
  done
fi

if [ "$part" = all ] || [ "$part" = sections ]; then
  sections=$(grep -oE '^#{2,3} §[0-9]+(\.[0-9]+)?' docs/design.md | sed 's/^#* //' | sort -u)
  habits=$(grep -oE '^[0-9]+\. \*\*' docs/style.md | sed 's/\..*//' | sort -un)
  # A cite may list sections: "design.md §1.4, §5" checks both.
  while IFS=: read -r file line cite; do
    for n in $(echo "$cite" | grep -oE '§[0-9]+(\.[0-9]+)?'); do
      case "$cite" in
        *style.md*) grep -qx "${n#§}" <<< "$habits" || fail "$file:$line cites $cite: docs/style.md has no habit ${n#§}" ;;
        *) grep -qxF "$n" <<< "$sections" || fail "$file:$line cites $cite: docs/design.md has no section $n" ;;
      esac
    done
  done < <(tracked . | grep -vE '^tests/(fuzz/corpus|data)/' | grep -E '\.(cpp|h|glsl|frag|vert|md|sh|txt|cmake)$|^scripts/' |
           xargs grep -noE '(design|style)\.md,? §[0-9]+(\.[0-9]+)?((, | and | or )§[0-9]+(\.[0-9]+)?)*' 2>/dev/null || true)
fi

if [ "$part" = all ] || [ "$part" = files ]; then
  roots=$(echo $folders docs cmake | sed 's/ /|/g')
  while IFS=: read -r file line path; do
    path="${path%.}"
    case "$path" in *'*'*|*'<'*|*'{'*) continue ;; esac
    # The replay kit's own layout (gpu/replay_kit.h), paths inside a kit folder.
    case "$file:$path" in gpu/replay_kit*:shaders/replay*|tests/kit_test.sh:gpu/run.json|tests/docs_test.sh:*) continue ;; esac
    grep -qxF -- "$path" <<< "$all" && continue
    [ -d "$path" ] && continue
    fail "$file:$line cites $path, which is not in the repository"
  done < <(echo "$all" | grep -vE '^tests/(fuzz/corpus|data)/|\.(exr|png|btf)$' |
           xargs grep -noE "(^|[^A-Za-z0-9_./-])($roots)/[A-Za-z0-9_./<>*{}-]*\.(md|h|cpp|glsl|frag|vert|sh|json|cmake|yaml|txt)\b" 2>/dev/null |
           sed -E 's#^([^:]*):([0-9]+):[^a-z]?#\1:\2:#' || true)
fi

[ $bad = 0 ] && echo "1 passed, 0 failed" || { echo "0 passed, 1 failed"; exit 1; }
