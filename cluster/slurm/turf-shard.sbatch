#!/usr/bin/env bash
#SBATCH --job-name=turf-shard
# One shard of a sharded turf bake or ground truth: one task of a Slurm job
# array (docs/cluster.md). cluster/slurm/submit sends the array and the merge;
# by hand:
#   sbatch --array=0-7 --export=ALL,TURF_SHARDS=8 turf-shard.sbatch bake WORK --preset dense
#   sbatch --array=0-7 --export=ALL,TURF_SHARDS=8 turf-shard.sbatch truth WORK scene.json --spp 64
# The shard number is the array index; which views or rows it owns is a pure
# function of it, so a re-queued task writes the same part (a bake resumes
# from the views it finished).
set -euo pipefail
kind=${1:?usage: turf-shard.sbatch bake|truth WORK [turf options...]}
work=${2:?usage: turf-shard.sbatch bake|truth WORK [turf options...]}
shift 2
id=${SLURM_ARRAY_TASK_ID:?not a job array task (sbatch --array=0-N-1)}
# N is given, not read off the array: a stepped or sparse array (a re-run of
# the failed indices, say) has other counts.
n=${TURF_SHARDS:?set TURF_SHARDS to the number of shards (sbatch --export=ALL,TURF_SHARDS=N)}
turf=${TURF:-turf}
threads=${SLURM_CPUS_PER_TASK:-0}  # the CPUs Slurm gave the task (0: all)
export TURF_PROGRESS=lines         # progress lines in the task's log
mkdir -p "$work"
case "$kind" in
  bake) exec "$turf" --threads "$threads" bake "$@" --shard "$id/$n" --resume -o "$work/part_$id" ;;
  truth) exec "$turf" --threads "$threads" truth "$@" --shard "$id/$n" -o "$work/part_$id.exr" ;;
  *) echo "turf-shard.sbatch: the kind is bake or truth, not '$kind'" >&2; exit 2 ;;
esac
