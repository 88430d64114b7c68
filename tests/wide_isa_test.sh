#!/usr/bin/env bash
# The 8- and 16-lane objects of the wide fragment stage (raster/wide_grass.cpp)
# are compiled for AVX2 and AVX-512, so nothing in them may run before
# grass_lanes.cpp has asked the CPU, and no symbol of them may stand in for
# another object's:
#   - no dynamic initialisation (a static initialiser runs at start-up, on
#     any CPU);
#   - no global or weak symbol outside its own namespaces (the linker keeps
#     one copy of an inline function or template, perhaps this object's).
# And it is what the docs say: AVX-512 (zmm) or AVX2 (ymm, and no zmm) code
# where GCC built it for x86-64.
# This holds for an optimised build, where the shared headers' helpers are
# inlined into the lane code; a Debug build would emit them (GLM, the
# scalar fetch) here too, and this test then fails, as it should. Run for
# GCC without sanitizers only (raster/CMakeLists.txt compiles the 8 and 16
# lanes for AVX2 and AVX-512 there alone; a sanitizer adds its own
# constructors).
#   wide_isa_test.sh OBJECT LANES(8|16)
set -euo pipefail
obj="$1"
lanes="$2"
case "$lanes" in
  8) reg=ymm isa=AVX2 ;; 16) reg=zmm isa=AVX-512 ;; *) echo "FAIL: lanes $lanes: 8 or 16"; exit 1 ;;
esac
fail=0
for tool in nm objdump; do
  command -v "$tool" > /dev/null || { echo "FAIL: $tool is needed to read $obj"; exit 1; }
done
[ -f "$obj" ] || { echo "FAIL: no object $obj"; exit 1; }
# Whole outputs first, then grep: no pipe a grep could close early.
sections=$(objdump -h "$obj")
symbols=$(nm -C --defined-only "$obj")
code=$(objdump -d --no-show-raw-insn "$obj")
if grep -qE '\.init_array|\.ctors' <<< "$sections"; then
  echo "FAIL: $obj has a static initialiser:"
  grep -E '_GLOBAL__sub_I|__static_initialization' <<< "$symbols" || true
  fail=1
fi
# Defined symbols that other objects can see: T/W/V/u/D/B/R (upper case,
# plus u for unique globals). DW.ref.__gxx_personality_v0 is the exception
# tables' pointer to the C++ runtime, data the same in every object.
foreign=$(awk '$2 ~ /^[TWVuDBRGS]$/' <<< "$symbols" | grep -v 'DW\.ref\.__gxx_personality_v0' |
  grep -v "::width${lanes}::" || true)
if [ -n "$foreign" ]; then
  echo "FAIL: $obj defines symbols outside its width${lanes} namespaces (another object could link to them):"
  echo "$foreign"
  fail=1
fi
wide=$(grep -c "%$reg" <<< "$code" || true)
echo "$obj: $wide instructions on $reg registers"
if [ "$wide" -eq 0 ]; then
  echo "FAIL: the $lanes-lane object was to be compiled for $isa and holds no $isa code"
  fail=1
fi
if [ "$lanes" = 8 ] && grep -q '%zmm' <<< "$code"; then
  echo "FAIL: the 8-lane object holds AVX-512 code, which an AVX2 CPU cannot run"
  fail=1
fi
[ "$fail" = 0 ] && echo "ok: nothing runs or links outside width${lanes}"
exit "$fail"
