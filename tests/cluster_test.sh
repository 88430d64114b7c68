#!/usr/bin/env bash
# The cluster scripts for real (docs/cluster.md). A one-node Slurm cluster
# from Debian's packages (munged, slurmctld and slurmd on this machine, with a
# slurm.conf written here and its own ports) runs cluster/slurm/submit: a
# 3-shard bake array and 2-shard truth array, each with its afterok merge,
# through sbatch; the merged asset and image must be byte-identical to one
# process. Then the Kubernetes Indexed Job's own commands (cluster/k8s/),
# read from the manifest and run with each JOB_COMPLETION_INDEX, must give
# the same bytes too. Without slurmctld (and TURF_REQUIRE_SLURM unset) the
# Slurm part is skipped (exit 77) after the local runner ran its scripts.
#   cluster_test.sh TURF SOURCE_DIR
set -euo pipefail
turf=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d /tmp/turf_cluster_test.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  sleep 0.2
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$work"/slurm/*.log "$work"/*/logs/*.log; do [ -f "$f" ] && { echo "== $f"; tail -20 "$f"; }; done
  exit 1
}
export TURF="$turf"
same_asset() {  # every file of an asset but timing.json
  for f in "$1"/*; do
    [ "$(basename "$f")" = timing.json ] && continue
    cmp -s "$f" "$2/$(basename "$f")" || fail "$2/$(basename "$f") differs from one process's"
  done
}

# One process: the reference bytes.
scene="$work/scene.json"
sed -e 's/"width": *[0-9]*/"width": 64/; s/"height": *[0-9]*/"height": 37/' \
  -e "s|\"../data/small.btf\"|\"$src/tests/data/small.btf\"|" "$src/tests/scenes/flat_top.json" >"$scene"
"$turf" bake --preset test -o "$work/one.btf" >/dev/null
"$turf" truth "$scene" --spp 2 -o "$work/one.exr" >/dev/null

# The local runner: the same scripts, without a scheduler.
"$src/cluster/run-local" -j 2 bake 3 "$work/local" "$work/local.btf" --preset test >/dev/null 2>&1 ||
  fail "run-local bake"
same_asset "$work/one.btf" "$work/local.btf"

# Kubernetes: the Indexed Job's commands, each index in turn, then the merge
# Job's, with the manifest's env overridden to a small bake in $work.
python3 - "$src/cluster/k8s/turf-bake.yaml" "$work/k8s" >"$work/k8s.sh" <<'PY' || fail "reading the Kubernetes manifest"
import shlex, sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d]
jobs = {d["metadata"]["name"]: d for d in docs if d.get("kind") == "Job"}
shards, merge = jobs["turf-bake-shards"], jobs["turf-bake-merge"]
spec = shards["spec"]
assert spec["completionMode"] == "Indexed", "the shard Job is not Indexed"
n = spec["completions"]
env = {e["name"]: e["value"] for e in spec["template"]["spec"]["containers"][0]["env"]}
assert int(env["TURF_SHARDS"]) == n, "TURF_SHARDS differs from completions"
menv = {e["name"]: e["value"] for e in merge["spec"]["template"]["spec"]["containers"][0]["env"]}
assert int(menv["TURF_SHARDS"]) == n, "the merge Job's TURF_SHARDS differs from completions"
assert menv["TURF_RUN"] == env["TURF_RUN"], "the two Jobs' TURF_RUN differ"
def command(job):
    c = job["spec"]["template"]["spec"]["containers"][0]
    return " ".join(shlex.quote(a) for a in c["command"] + c.get("args", []))
print("set -e")
print("export TURF_SHARDS=3 TURF_WORK=%s TURF_RUN=run1 TURF_BAKE_OPTIONS='--preset test' PATH=%s:$PATH" % (sys.argv[2], "$(dirname \"$TURF\")"))
for i in range(3):
    print("JOB_COMPLETION_INDEX=%d %s" % (i, command(shards)))
print(command(merge))
PY
bash "$work/k8s.sh" >/dev/null 2>&1 || fail "the Kubernetes Job's commands: $(cat "$work/k8s.sh")"
same_asset "$work/one.btf" "$work/k8s/run1/grass.btf"

# Slurm.
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  [ "${TURF_REQUIRE_SLURM:-0}" = 1 ] && fail "slurmctld or munged is not installed (slurm-wlm, munge)"
  echo "cluster: the local runner and the Kubernetes commands passed; no Slurm here (skipped)"
  exit 77
fi
conf_dir="$work/slurm"
mkdir -p "$conf_dir/state" "$conf_dir/spool"
host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
# munged: its own socket, key and files, so a system munged is left alone.
key="$conf_dir/munge.key"
if [ -r /etc/munge/munge.key ]; then cp /etc/munge/munge.key "$key"; else head -c 1024 /dev/urandom >"$key"; fi
chmod 600 "$key"
munged --force --socket="$conf_dir/munge.socket" --key-file="$key" --pid-file="$conf_dir/munged.pid" \
  --log-file="$conf_dir/munged.log" --seed-file="$conf_dir/munge.seed" || fail "munged did not start"
pids+=("$(cat "$conf_dir/munged.pid")")
mem=$(( $(awk '/MemTotal/ { print int($2 / 1024) }' /proc/meminfo) * 8 / 10 ))
cat >"$conf_dir/slurm.conf" <<CONF
ClusterName=turftest
SlurmctldHost=$host
SlurmUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$conf_dir/munge.socket
StateSaveLocation=$conf_dir/state
SlurmdSpoolDir=$conf_dir/spool
SlurmctldPidFile=$conf_dir/slurmctld.pid
SlurmdPidFile=$conf_dir/slurmd.pid
SlurmctldLogFile=$conf_dir/slurmctld.log
SlurmdLogFile=$conf_dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=turf Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$conf_dir/slurm.conf"
start=$(date +%s)
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
for _ in $(seq 50); do [ -s "$conf_dir/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$conf_dir/slurmctld.pid")")
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 50); do [ -s "$conf_dir/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$conf_dir/slurmd.pid")")
until sinfo -h -o %T 2>/dev/null | grep -q idle; do
  [ $(($(date +%s) - start)) -lt 60 ] || fail "the one-node cluster was not idle within 60 s: $(sinfo 2>&1)"
  sleep 0.5
done
echo "cluster: Slurm up in $(($(date +%s) - start)) s"

ids=$("$src/cluster/slurm/submit" bake 3 "$work/sbake" "$work/sbake.btf" --preset test 2>&1) ||
  fail "submit bake: $ids"
read -r bake_array bake_merge <<<"$ids"
# The merge must wait for the array (afterok), not merely queue behind it:
# on one small node the queue alone would often hide a missing dependency.
dep=$(scontrol show job "$bake_merge" 2>&1 | grep -o 'Dependency=[^ ]*' || true)
case "$dep" in
  Dependency=afterok:"$bake_array"*) ;;
  *) fail "the merge job's dependency is '$dep', not afterok on the array $bake_array" ;;
esac
ids=$("$src/cluster/slurm/submit" truth 2 "$work/struth" "$work/struth.exr" "$scene" --spp 2 2>&1) ||
  fail "submit truth: $ids"
read -r truth_array truth_merge <<<"$ids"
[ -n "${bake_merge:-}" ] && [ -n "${truth_merge:-}" ] || fail "sbatch gave no job ids"
deadline=$(($(date +%s) + 240))
while squeue -h -j "$bake_array,$bake_merge,$truth_array,$truth_merge" 2>/dev/null | grep -q .; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the jobs did not finish within 240 s: $(squeue 2>&1)"
  sleep 1
done
[ -d "$work/sbake.btf" ] || fail "the bake merge job wrote no asset"
[ -f "$work/struth.exr" ] || fail "the truth merge job wrote no image"
same_asset "$work/one.btf" "$work/sbake.btf"
cmp -s "$work/one.exr" "$work/struth.exr" || fail "the merged truth differs from one process's"
ls "$work/sbake/logs/" | grep -q 'shard-.*_2.log' || fail "no log of array task 2"
echo "cluster: Slurm array ($bake_array, 3 shards) + afterok merge ($bake_merge), and truth ($truth_array, 2 bands): byte-identical"
