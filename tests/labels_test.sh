#!/usr/bin/env bash
# Labels that tell the truth, and legends on the pictures turf writes.
#   labels_test.sh TURF SOURCE_DIR PART, PART one of:
#   effects  the effects line of `turf render` says where each decision came
#            from: "(default)" for a value the scene did not change (no
#            "(scene)" for a scene without an "effects" object), "(scene)"
#            for one it did, "(auto: why)" for one decided from the scene;
#            and a camera under the terrain gets a "warning:" line after it;
#   parity   both heat-maps of `turf parity` are taller than the frame by a
#            legend strip holding a swatch of every colour they use; the GL
#            render reports its first frame (the driver's compilation) apart;
#   study    (run from tests/study_test.sh on its own study output)
#            the study's figure5.png has a caption band under each of its
#            four panels (white text, a different caption on each), and
#            every gnuplot script has axis labels, a title, a key and a title
#            for every series;
#   bench    the columns of `turf bench --quick`'s table line up, the GL row
#            included, with no trailing blanks.
# Exit 77 (skipped): parity without a GL context unless TURF_REQUIRE_GL=1;
# bench in a sanitizer build (minutes of renders for a printf check).
set -euo pipefail
turf="$1"
src="$2"
part="$3"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# "R G B" of every pixel of a PNG at rows >= $2 (oiiotool --dumpdata).
pixels_below() {
    oiiotool --dumpdata "$1" | awk -v y0="$2" -F'[(),:]+' 'NR > 1 && $3 + 0 >= y0 { split($4, c, " "); print $2 + 0, c[1], c[2], c[3] }'
}
png_size() {  # "W H"
    file "$1" | sed -n 's/.*PNG image data, \([0-9]*\) x \([0-9]*\).*/\1 \2/p'
}

case "$part" in
effects)
    line() { "$turf" render "$1" -o "$out/x.png" | grep '^effects: ' || fail "no effects line for $1"; }
    l=$(line "$src/tests/scenes/flat_top.json")
    echo "flat_top: $l"
    case "$l" in *"lod: off (default)"*) ;; *) fail "flat_top sets no lod: want 'lod: off (default)'" ;; esac
    case "$l" in *"(scene)"*) fail "flat_top has no effects object, yet a decision is called the scene's" ;; esac
    l=$(line "$src/tests/scenes/far_field_lod.json")
    echo "far_field_lod: $l"
    case "$l" in *"lod: on (scene)"*) ;; *) fail "far_field_lod sets lod on: want 'lod: on (scene)'" ;; esac
    l=$(line "$src/tests/scenes/grazing.json")
    echo "grazing: $l"
    case "$l" in *"silhouettes: off (scene)"*) ;; *) fail "grazing sets silhouettes off: want 'silhouettes: off (scene)'" ;; esac
    sed -e 's|"../data/small.btf"|"'"$src"'/tests/data/small.btf"|' -e 's|^}$|, "effects": { "lod": "auto", "chroma": "off" } }|' \
        "$src/tests/scenes/flat_top.json" > "$out/auto.json"
    l=$(line "$out/auto.json")
    echo "lod auto, chroma off: $l"
    case "$l" in *"lod: off (auto: "?*")"*) ;; *) fail "lod auto must give auto's reason" ;; esac
    case "$l" in *"chroma: off (scene)"*) ;; *) fail "chroma off in the scene: want 'chroma: off (scene)'" ;; esac
    # A camera under the terrain: a warning line after the effects line.
    sed -e 's|"../data/small.btf"|"'"$src"'/tests/data/small.btf"|' -e 's|"position": \[[^]]*\]|"position": [0.3, -0.2, -1]|' \
        "$src/tests/scenes/flat_top.json" > "$out/under.json"
    "$turf" render "$out/under.json" -o "$out/x.png" > "$out/under.log"
    grep -q '^warning: camera.position is .* under the terrain' "$out/under.log" ||
        fail "a camera under the terrain gets no warning"
    "$turf" render "$src/tests/scenes/flat_top.json" -o "$out/x.png" > "$out/flat.log"
    ! grep -q '^warning:' "$out/flat.log" || fail "flat_top's camera gets a warning"
    echo "warnings: a camera under the terrain is warned of, flat_top's is not"
    ;;
parity)
    if ! "$turf" parity "$src/tests/scenes/flat_top.json" -o "$out/p" > "$out/parity.log" 2>&1; then
        cat "$out/parity.log"
        if grep -qi 'no GL context\|cannot open display\|GLFW' "$out/parity.log" && [ "${TURF_REQUIRE_GL:-0}" != 1 ]; then
            echo "skipped: no GL context"; exit 77
        fi
        fail "turf parity failed"
    fi
    # The GL render's time leaves the driver's first-draw compilation out and says so.
    "$turf" render "$src/tests/scenes/flat_top.json" --backend gl -o "$out/gl.png" > "$out/gl.log"
    grep -q 'the first frame, with the driver.s shader compilation' "$out/gl.log" ||
        fail "turf render --backend gl does not report the first frame apart"
    H=160  # tests/scenes/flat_top.json: 240 x 160
    check_legend() {  # png, then the "R G B" of every swatch that must be in the legend
        local png="$1"; shift
        read -r w h < <(png_size "$png")
        [ "$w" = 240 ] && [ "$h" -gt $((H + 10)) ] || fail "$png is ${w}x$h: no legend strip under the 240x$H frame"
        pixels_below "$png" "$H" | awk '{ print $2, $3, $4 }' | sort | uniq -c > "$out/legend.txt"
        for rgb in "$@"; do
            n=$(awk -v want="$rgb" '{ c = $1; $1 = ""; sub(/^ /, "") } $0 == want { print c }' "$out/legend.txt")
            [ "${n:-0}" -ge 9 ] || fail "$png: the legend has no swatch of colour $rgb (${n:-0} pixels)"
        done
        n=$(awk '$2 == 0 && $3 == 0 && $4 == 0 { print $1 }' "$out/legend.txt")
        [ "${n:-0}" -ge 200 ] || fail "$png: the legend has no text (${n:-0} black pixels)"
        echo "$(basename "$png"): ${w}x$h, legend swatches present: $*"
    }
    # Colours: lab/parity.cpp heat() and the pipeline classes, 8-bit sRGB.
    check_legend "$out/p/replay_ulp.png" "63 63 63" "0 124 255" "0 231 231" "255 255 0" "255 149 0" "255 255 255"
    check_legend "$out/p/pipeline_diff.png" "255 188 0" "0 203 255" "255 0 255"
    ;;
study)
    # TURF_STUDY_OUT: the folder of a quick study already run on flat_top
    # (tests/study_test.sh passes its own, so the study runs once).
    if [ -n "${TURF_STUDY_OUT:-}" ]; then
        out=$TURF_STUDY_OUT
    else
        "$turf" study --quick --repeats 1 --scene flat_top -o "$out" > "$out/study.log"
    fi
    read -r fw fh < <(png_size "$out/figure5.png")
    read -r tw th < <(png_size "$out/truth_flat_top.png")
    [ "$fw" = $((4 * tw)) ] || fail "figure5.png is $fw wide, not four ${tw}-wide panels"
    [ "$fh" -gt $((th + 7)) ] || fail "figure5.png is $fh high: no caption band under the ${th}-high panels"
    # White caption pixels per panel, in the band below the panels.
    counts=$(pixels_below "$out/figure5.png" "$th" |
             awk -v w="$tw" '$2 == 255 && $3 == 255 && $4 == 255 { n[int($1 / w)]++ }
                             END { for (p = 0; p < 4; ++p) printf "%d ", n[p] + 0 }')
    echo "figure5.png: ${fw}x$fh, caption pixels per panel: $counts"
    for c in $counts; do [ "$c" -ge 40 ] || fail "a figure5.png panel has no caption ($counts)"; done
    [ "$(echo $counts | tr ' ' '\n' | sort -u | wc -l)" = 4 ] || fail "two figure5.png panels have the same caption ($counts)"
    for gp in pareto.gp blades.gp scaling.gp; do
        for want in "set xlabel '" "set ylabel '" "set title '" "set key "; do
            grep -q "^$want" "$out/$gp" || fail "$gp has no '$want'"
        done
        grep -q 'notitle\|unset key' "$out/$gp" && fail "$gp leaves a series or the key unnamed"
        plot=$(grep '^plot ' "$out/$gp")
        series=$(echo "$plot" | grep -o " with " | wc -l)
        titles=$(echo "$plot" | grep -o " title " | wc -l)
        [ "$series" -ge 1 ] && [ "$series" = "$titles" ] || fail "$gp: $series series, $titles titles"
        echo "$gp: labels, title, key; $series series, each titled"
    done
    ;;
bench)
    if nm -C "$turf" 2>/dev/null | grep -q '__asan_init\|__tsan_init\|__ubsan_handle'; then
        echo "skipped: a sanitizer build (turf bench is minutes of renders there)"; exit 77
    fi
    "$turf" bench --quick > "$out/bench.txt"
    awk '/^figure  /{ on = 1 } on && NF' "$out/bench.txt" > "$out/table.txt"
    [ "$(wc -l < "$out/table.txt")" -ge 6 ] || { cat "$out/bench.txt"; fail "no table"; }
    cat "$out/table.txt"
    header=$(head -1 "$out/table.txt")
    cols=()
    for name in "measured" "compared with" "ratio"; do
        pre="${header%%  $name*}"
        [ "$pre" != "$header" ] || fail "the header has no column '$name'"
        cols+=($(( ${#pre} + 2 )))
    done
    grep -q '^GL ' "$out/table.txt" || fail "no GL row"
    n=0
    while IFS= read -r l; do
        n=$((n + 1))
        [ "${l% }" = "$l" ] || fail "row $n ends in a blank: '$l'"
        for c in "${cols[@]}"; do
            [ "${#l}" -gt "$c" ] || continue  # an empty last cell
            [ "${l:$((c - 2)):2}" = "  " ] && [ "${l:$c:1}" != " " ] ||
                fail "row $n does not start a cell at column $c: '$l'"
        done
    done < "$out/table.txt"
    echo "bench: $n rows, cells at columns ${cols[*]}"
    ;;
*)
    fail "unknown part '$part' (effects, parity, study, bench)"
    ;;
esac
echo "1 passed, 0 failed"
