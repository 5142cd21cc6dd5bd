#!/usr/bin/env bash
# Scale-out on a real Slurm: starts a single-node cluster on this machine (Debian's slurm-wlm and
# munge; the configuration and state in a scratch folder, daemons on 127.0.0.1), submits
# scripts/slurm_array.sh for CONFIG as a job array of N tasks, merges the shards and checks the merged
# run byte for byte against a one-process run (trials.csv, summary.csv, grid.csv, every table).
#   scripts/slurm_check.sh [CONFIG] [N]     (default experiments/configs/smoke.toml, 3; run by .ci/run)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
config="$(realpath "${1:-$here/experiments/configs/smoke.toml}")"
n="${2:-3}"
bin="$here/build/release/imubench"
for p in munged slurmctld slurmd sbatch; do
  command -v "$p" > /dev/null || { echo "slurm_check: $p not found (scripts/setup.sh installs slurm-wlm and munge)" >&2; exit 1; }
done
d=$(mktemp -d /tmp/imubench_slurm.XXXXXX)
chmod 755 "$d"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for _ in $(seq 50); do  # the daemons write their state as they stop: wait for them, then remove it
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2> /dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.2
  done
  rm -rf "$d" || true
}
trap cleanup EXIT
node=$(hostname -s)
mkdir -p "$d/state" "$d/spool" "$d/munge" "$d/out"
# munge: its own key, socket and pid file in the scratch folder (no system service touched)
dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$d/munge" && chmod 755 "$d/munge" && chmod 400 "$d/munge/munge.key"
sock="$d/munge/munge.socket"
runuser -u munge -- munged --key-file="$d/munge/munge.key" --socket="$sock" --pid-file="$d/munge/munged.pid" \
  --seed-file="$d/munge/seed" --log-file="$d/munge/munged.log"
pids+=("$(cat "$d/munge/munged.pid")")
cat > "$d/slurm.conf" << EOF
ClusterName=imubench
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=$node Default=YES MaxTime=30 State=UP
EOF
export SLURM_CONF="$d/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  [ -f "$d/slurmctld.pid" ] && [ -f "$d/slurmd.pid" ] && sinfo -h -o %T 2> /dev/null | grep -qE '^(idle|mixed)' && break
  sleep 1
done
pids+=("$(cat "$d/slurmctld.pid")" "$(cat "$d/slurmd.pid")")
sinfo -h -o '%P %D %T %c' | grep -qE 'idle|mixed' || { echo "slurm_check: the node did not come up" >&2; cat "$d"/*.log >&2; exit 1; }
echo "slurm_check: single-node Slurm up ($(sinfo -h -o '%P %D %T %c CPUs'))"
# the commands of the README's scale-out section
(cd "$here" && IMUBENCH="$bin" sbatch --wait --array=1-"$n" --cpus-per-task=1 --output="$d/out/task_%a.log" \
  scripts/slurm_array.sh "$config" "$d/out" "$n")
"$bin" merge "$d"/out/shard_* --out "$d/out/merged"
"$bin" run "$config" --out "$d/out/one" --quiet
for f in trials.csv summary.csv grid.csv $(cd "$d/out/one" && ls tables/*); do
  [ -e "$d/out/one/$f" ] || continue
  cmp "$d/out/one/$f" "$d/out/merged/$f" || { echo "slurm_check: merged $f differs from the one-process run" >&2; exit 1; }
done
echo "slurm_check: $n array tasks merged = one process, byte for byte ($(basename "$config"))"
