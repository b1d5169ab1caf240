#!/usr/bin/env bash
# The sharded evaluation against a real Slurm (issue 15), started by the test itself: munged,
# slurmctld and slurmd on loopback with a generated munge key and slurm.conf (one node, 2 CPUs),
# all state in a fresh temporary folder, on free ports. It submits a 4-shard `vwc eval` with
# scripts/slurm/submit-eval.sh, waits for the dependent merge job, compares the merged report with
# the unsharded one (identical apart from the recorded times: vwc report compare), reruns one
# shard and merges again (a rerun is safe), runs a 4-trial `vwc tune` split into 2 array tasks
# with scripts/slurm/submit-tune.sh against the single run's files, and stops the daemons
# whatever happens (trap, by the pids it started). Daemons that cannot start fail the test with
# the reason; nothing is skipped.
#
# Usage: tests/slurm/slurm_integration.sh VWC_BINARY [EVAL_ARGS...]  (ctest vwc_slurm_integration)
#   EVAL_ARGS  another sweep to measure (e.g. none but --frames 100 for the whole library); then
#              VWC_SLURM_DEADLINE_S (default 90) may need raising
set -euo pipefail
vwc=$(realpath "${1:?usage: $0 VWC_BINARY [EVAL_ARGS...]}")
shift
repo=$(cd "$(dirname "$0")/../.." && pwd)
# the sweep: 2 scenes x 2 seeds = 4 (scene, seed) units, one a shard
sweep=(thin_poles carpet_far --seeds 2 --frames 3)
(($#)) && sweep=("$@")
shards=4
deadline_s=${VWC_SLURM_DEADLINE_S:-90}  # for the daemons and the jobs; ctest's TIMEOUT is 120 s

fail() {
  echo "slurm_integration: FAILED: $*" >&2
  exit 1
}
for tool in munged munge slurmctld slurmd sbatch scontrol squeue scancel sinfo; do
  command -v "$tool" >/dev/null ||
    fail "$tool is not installed (Debian: apt-get install slurm-wlm munge; scripts/bootstrap.sh)"
done
# an outer Slurm job's variables must not reach the test's cluster
for v in $(compgen -v SLURM_ || true); do unset "$v"; done

tmp=$(mktemp -d /tmp/vwc-slurm-test.XXXXXX)
pids=()  # the daemons this test started, stopped in reverse order
cleanup() {
  local status=$?
  # no job may outlive the test: cancel them, then stop the daemons by pid
  if [[ -f $tmp/slurm.conf ]] && ((${#pids[@]} >= 2)); then
    export SLURM_CONF=$tmp/slurm.conf
    timeout 5 scancel --quiet --user=root 2>/dev/null || true
    for _ in $(seq 25); do
      [[ -z $(timeout 2 squeue -h 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; --i)); do kill "${pids[i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if ((status)); then
    echo "--- logs of the test's daemons and jobs ($tmp) ---" >&2
    tail -n 15 "$tmp"/log/* "$tmp"/run/logs/* "$tmp"/tune_run/logs/* >&2 2>/dev/null || true
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Two TCP ports no socket of this machine uses, any state (from /proc/net/tcp, tcp6).
FreePorts() {
  local used=() hex
  for hex in $(awk 'NR > 1 { split($2, a, ":"); print a[2] }' /proc/net/tcp /proc/net/tcp6 \
    2>/dev/null); do used+=($((16#$hex))); done
  used=$(printf '%s\n' "${used[@]}")
  local found=()
  while ((${#found[@]} < 2)); do
    local p=$((20000 + (RANDOM * 32768 + RANDOM) % 40000))
    grep -qx "$p" <<<"$used" || [[ " ${found[*]} " == *" $p "* ]] || found+=("$p")
  done
  echo "${found[@]}"
}

# Waits until `check` succeeds; fails naming `what` if `pid` died or the deadline passed.
WaitFor() {
  local what=$1 pid=$2 log=$3
  shift 3
  while ! "$@" >/dev/null 2>&1; do
    kill -0 "$pid" 2>/dev/null || fail "$what exited: $(tail -n 5 "$log" 2>/dev/null | tr '\n' ' ')"
    ((SECONDS < deadline_s)) || fail "$what did not come up within ${deadline_s} s"
    sleep 0.2
  done
}

SECONDS=0
mkdir -p "$tmp"/{munge,state,spool,log}
chmod 700 "$tmp/munge"
# munge: a fresh key, its own socket, pid file and log (never /etc/munge or /run/munge)
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --force --foreground --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" \
  --seed-file="$tmp/munge/seed" >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
WaitFor munged "${pids[0]}" "$tmp/log/munged.out" munge --socket="$tmp/munge/socket" -n

# slurm.conf: one node of 2 CPUs on loopback, root, no cgroups, state in the temporary folder
host=$(hostname -s)
read -r ctld_port slurmd_port < <(FreePorts)
cluster=vwc$$
memory_mb=$(awk '/MemTotal/ { print int($2 / 1024) }' /proc/meminfo)
touch "$tmp/plugstack.conf"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=$cluster
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
PlugStackConfig=$tmp/plugstack.conf
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SchedulerType=sched/backfill
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=2 RealMemory=$memory_mb State=UNKNOWN
PartitionName=vwc Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
WaitFor slurmctld "${pids[1]}" "$tmp/log/slurmctld.out" scontrol ping
slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
NodeIdle() { [[ $(sinfo -h -n "$host" -o %t) == idle ]]; }
WaitFor slurmd "${pids[2]}" "$tmp/log/slurmd.out" NodeIdle
echo "slurm_integration: munged, slurmctld (port $ctld_port), slurmd (port $slurmd_port)" \
  "up in ${SECONDS} s"

# The state of a job ("COMPLETED", ...), or of the worst task of an array job.
JobState() {
  scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort -u |
    tr '\n' ' '
}
# Waits until job $1 (every task of it) has ended; fails unless it COMPLETED.
WaitForJob() {
  local states
  while :; do
    states=$(JobState "$1")
    local active='PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUE|SUSPENDED'
    [[ -z $states || $states =~ $active ]] || break
    ((SECONDS < deadline_s)) || fail "job $1 not done within ${deadline_s} s (state: $states)"
    sleep 0.2
  done
  [[ $states == "COMPLETED " ]] || fail "job $1 ended $states"
}
# The "wall_s" and "peak_rss_mb" a report recorded.
Cost() { grep -o '"\(wall_s\|peak_rss_mb\)": [0-9.]*' "$1" | tr -d '"' | tr '\n' ' '; }

# the unsharded sweep, on this machine with both CPUs
start=$(date +%s.%N)
"$vwc" eval "${sweep[@]}" --jobs 2 --report "$tmp/whole" >"$tmp/log/whole.out" 2>&1 ||
  fail "the unsharded vwc eval failed: $(tail -n 3 "$tmp/log/whole.out")"
whole_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')

# the sharded sweep on Slurm: 4 array tasks of 1 CPU, then the merge
start=$(date +%s.%N)
read -r array_job merge_job < <("$repo/scripts/slurm/submit-eval.sh" --shards "$shards" \
  --run-dir "$tmp/run" --vwc "$vwc" -- "${sweep[@]}")
[[ -n ${merge_job:-} ]] || fail "submit-eval.sh printed no job ids"
WaitForJob "$merge_job"
WaitForJob "$array_job"
sharded_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
echo "slurm_integration: unsharded (local, --jobs 2) ${whole_s} s; $shards shards on Slurm" \
  "(submit to merged) ${sharded_s} s"
for ((i = 0; i < shards; ++i)); do
  echo "slurm_integration:   shard $i: $(Cost "$tmp/run/shards/$i/report.json")"
done
"$vwc" report compare "$tmp/run/report/report.json" "$tmp/whole/report.json" ||
  fail "the merged report differs from the unsharded one"

# a rerun of one shard replaces its folder, and the merge again gives the same report
read -r array_job merge_job < <("$repo/scripts/slurm/submit-eval.sh" --rerun 1 \
  --run-dir "$tmp/run" --vwc "$vwc")
WaitForJob "$merge_job"
"$vwc" report compare "$tmp/run/report/report.json" "$tmp/whole/report.json" ||
  fail "after the rerun of shard 1 the merged report differs from the unsharded one"
# the split search: 4 trials in 2 array tasks, merged, the single run's params file byte for byte
search=(--scenes thin_poles --frames 2 --train-seeds 1 --test-seeds 2 --search-seed 3)
"$vwc" tune "${search[@]}" --budget 4 --jobs 2 --out "$tmp/tune/tuned.yaml" \
  >"$tmp/log/tune.out" 2>&1 || fail "the single vwc tune failed: $(tail -n 3 "$tmp/log/tune.out")"
read -r array_job merge_job < <("$repo/scripts/slurm/submit-tune.sh" --tasks 2 --budget 4 \
  --run-dir "$tmp/tune_run" --vwc "$vwc" -- "${search[@]}")
[[ -n ${merge_job:-} ]] || fail "submit-tune.sh printed no job ids"
WaitForJob "$merge_job"
for f in tuned.yaml tuned.search.json; do
  cmp "$tmp/tune_run/$f" "$tmp/tune/$f" || fail "the split search's $f is not the single run's"
done
echo "slurm_integration: the split search (2 tasks of 2 trials) gave the single run's tuned.yaml"
echo "slurm_integration: passed in ${SECONDS} s"
