#!/usr/bin/env bash
# Scale-out on a real scheduler: a single-node Slurm cluster on this machine, the
# recipe deploy/slurm/submit.sh on a small sweep in 3 shards, and the merged folder
# against a single run of the same sweep.
#   scripts/slurm-test.sh [path/to/rotorsweep]      (as root: it installs and starts daemons)
# - installs Debian's slurmctld, slurmd, slurm-client and munge when they are missing;
# - writes its own slurm.conf in a scratch folder (SLURM_CONF: /etc/slurm is left alone),
#   one node (this machine, its CPUs and memory), no cgroups, no accounting;
# - starts munged (with a key, created if there is none), slurmctld and slurmd;
# - submits with `--gres none --cpus-per-task 1` (no GPU here: the shards run the CPU
#   path through --backend auto), waits for the merge job, and compares what README
#   "Sharding" promises byte-identical (optimum.csv, the heatmap CSVs, points.csv) and
#   summary.json beyond timings and backend;
# - stops the daemons it started and removes its scratch folder, whatever happens.
# Exit 0 when the merged folder equals the single run. Takes about a minute, most of
# it installing the packages.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$(readlink -f "${1:-$root/target/release/rotorsweep}")
[ -x "$bin" ] || { echo "slurm-test: no rotorsweep binary at $bin (cargo build --release)"; exit 2; }
started=$(date +%s)

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v sbatch >/dev/null \
  || ! command -v munged >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends slurmctld slurmd slurm-client munge
fi

scratch=$(mktemp -d /tmp/rotorsweep-slurm.XXXXXX)
chmod 755 "$scratch"
pids=()
cleanup() {
  local rc=$?
  if [ $rc -ne 0 ]; then
    echo "slurm-test: FAILED (exit $rc); logs:"
    for f in "$scratch"/log/*.log "$scratch"/work/*.out; do
      [ -f "$f" ] && { echo "== $f"; tail -n 30 "$f"; }
    done
  fi
  for p in ${pids[@]+"${pids[@]}"}; do kill "$p" 2>/dev/null || true; done
  for f in "$scratch"/run/*.pid; do [ -f "$f" ] && kill "$(cat "$f")" 2>/dev/null || true; done
  sleep 1
  rm -rf "$scratch"
  exit $rc
}
trap cleanup EXIT

# munge: a key (kept when there is one) and the daemon, unless one runs already.
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
chown munge:munge /etc/munge/munge.key 2>/dev/null || true
chmod 400 /etc/munge/munge.key
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /run/munge /var/lib/munge /var/log/munge 2>/dev/null || true
if ! munge -n </dev/null >/dev/null 2>&1; then
  runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid 2>/dev/null \
    || /usr/sbin/munged --force
  pidfile=/run/munge/munged.pid
  for _ in $(seq 50); do [ -s "$pidfile" ] && break; sleep 0.1; done
  [ -s "$pidfile" ] && pids+=("$(cat "$pidfile")")
fi
munge -n </dev/null | unmunge >/dev/null

# The cluster: this machine, its CPUs and memory.
host=$(hostname -s)
cpus=$(nproc)
mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))
mkdir -p "$scratch"/{state,spool,log,run,work}
export SLURM_CONF=$scratch/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=rotorsweep-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=6917
SlurmdPort=6918
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/run/slurmctld.pid
SlurmdPidFile=$scratch/run/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld
slurmd
for _ in $(seq 100); do
  sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
  sleep 0.2
done
sinfo

# A small sweep: 2 x 9 x 7 trimmed hover designs, two heatmaps, points.csv.
sweep=$scratch/sweep.toml
cat >"$sweep" <<'EOF'
name = "slurm test"
[rotor]
radius_m = 7.0
blades = 4
twist_deg = { from = -20.0, to = 0.0, steps = 9 }
solidity = { from = 0.05, to = 0.11, steps = 7 }
taper = [0.6, 1.0]
tip_speed_mps = 215.0
[operating]
thrust_coefficient = 0.007
[numerics]
radial_stations = 20
[output]
top = 10
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "figure_of_merit"
[[output.heatmap]]
x = "solidity"
y = "taper"
value = "power_kw"
reduce = "mean"
EOF
work=$scratch/work
cd "$work"
line=$(ROTORSWEEP=$bin "$root/deploy/slurm/submit.sh" --gres none --cpus-per-task 1 "$sweep" 3 "$work")
echo "$line"
merge=$(sed -n 's/.*merge: job \([0-9]*\).*/\1/p' <<<"$line")
[ -n "$merge" ] || { echo "slurm-test: no merge job id in: $line"; exit 1; }

state=""
for _ in $(seq 600); do
  state=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  case "$state" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY) break ;; esac
  sleep 0.5
done
echo "merge job $merge: ${state:-unknown}"
[ "$state" = COMPLETED ] || { squeue; scontrol show job "$merge"; exit 1; }
for i in 0 1 2; do [ -f "$work/shard-$i/COMPLETE" ] || { echo "slurm-test: shard-$i incomplete"; exit 1; }; done

"$bin" run "$sweep" --backend cpu --quiet --out "$scratch/single"
fail=0
for f in optimum.csv points.csv \
  heatmap_figure_of_merit_max_twist_deg_solidity.csv heatmap_figure_of_merit_max_twist_deg_solidity_cells.csv \
  heatmap_power_kw_mean_solidity_taper.csv heatmap_power_kw_mean_solidity_taper_cells.csv; do
  if cmp -s "$scratch/single/$f" "$work/merged/$f"; then
    echo "identical: $f"
  else
    echo "DIFFERS: $f"; fail=1
  fi
done
strip() { grep -vE '"(wall_time_s|designs_per_s|peak_memory_mib|adapter|backend|precision)"' "$1"; }
if diff <(strip "$scratch/single/summary.json") <(strip "$work/merged/summary.json"); then
  echo "identical: summary.json beyond timings and backend"
else
  echo "DIFFERS: summary.json"; fail=1
fi
[ $fail -eq 0 ] || exit 1
echo "slurm-test: PASSED in $(( $(date +%s) - started )) s (3 shards on Slurm $(sinfo -V | awk '{print $2}'), merged = single run)"
