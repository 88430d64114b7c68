#!/usr/bin/env bash
#SBATCH --job-name=turf-merge
# Joins the parts of a sharded bake or truth (docs/cluster.md): submitted
# with --dependency=afterok on the shard array, so it starts only when every
# shard succeeded. The merge checks the parts itself (one bake, every view or
# band exactly once, none corrupt) and names what is wrong.
#   sbatch --dependency=afterok:ARRAY --export=ALL,TURF_SHARDS=8 turf-merge.sbatch bake WORK dense.btf
set -euo pipefail
kind=${1:?usage: turf-merge.sbatch bake|truth WORK OUTPUT}
work=${2:?usage: turf-merge.sbatch bake|truth WORK OUTPUT}
output=${3:?usage: turf-merge.sbatch bake|truth WORK OUTPUT}
n=${TURF_SHARDS:?set TURF_SHARDS to the number of shards}
turf=${TURF:-turf}
export TURF_PROGRESS=lines
parts=()
for ((i = 0; i < n; ++i)); do
  case "$kind" in
    bake) parts+=("$work/part_$i") ;;
    truth) parts+=("$work/part_$i.exr") ;;
    *) echo "turf-merge.sbatch: the kind is bake or truth, not '$kind'" >&2; exit 2 ;;
  esac
done
exec "$turf" "$kind" --merge "${parts[@]}" -o "$output"
