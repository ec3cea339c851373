#!/usr/bin/env bash
# `--backend slurm` against a real Slurm (Debian's slurm-wlm), not a mock: a one-node cluster on
# the loopback (auth/none, root as SlurmUser, state and spool in a temporary directory), an
# 8-task sweep through it compared with the local backend (runs.csv but for the wall-time column,
# and every run's CSV outputs byte for byte), collect against what the run wrote, then a task
# scancel'ed while it runs, a failed row with Slurm's state, and a resume that submits only it.
# The sweeps write no report.html (--no-report): run reports show wall times, which differ.
#   slurm_test.sh FORMSIM_BINARY SOURCE_DIR
# Exit 77 (ctest's SKIP_RETURN_CODE) with "SKIP: ..." when it cannot be root or runs inside a
# chroot; never a silent pass.
set -euo pipefail
bin=$(realpath "$1")
src=$(realpath "$2")
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "needs root (installs slurm-wlm, starts slurmctld and slurmd as root)"
# scripts/check-fresh-debian runs the tests in a chroot: installing slurm-wlm there would start
# munged inside it (left running, holding the root's mounts) and add packages to a check of
# what scripts/setup installs. The host's run is the real one.
# It says so with FORMSIM_FRESH_ROOT=1; the inode test catches other chroots.
if [ "${FORMSIM_FRESH_ROOT:-0}" = 1 ] ||
  { [ -r /proc/1/root/. ] && [ "$(stat -c %d:%i /)" != "$(stat -c %d:%i /proc/1/root/.)" ]; }; then
  skip "inside a chroot (scripts/check-fresh-debian); the Slurm test runs on the host"
fi

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
  ! command -v sbatch >/dev/null; then
  echo "slurm_test: installing slurm-wlm"
  if ! { DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm >/dev/null 2>&1 ||
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm >/dev/null; }; }; then
    fail "cannot install slurm-wlm"
  fi
fi

work=$(mktemp -d /tmp/formsim-slurm-test.XXXXXX)
export SLURM_CONF=$work/slurm.conf
stop_daemons() {
  local f pid i
  for f in "$work/slurmd.pid" "$work/slurmctld.pid"; do
    [ -s "$f" ] || continue
    pid=$(cat "$f")
    kill -TERM "$pid" 2>/dev/null || continue
    for i in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$pid" 2>/dev/null || true
  done
}
on_exit() {
  local rc=$?
  # A formsim still following an array (a failed check) is ours: stop it by its pid.
  [ -n "${follower:-}" ] && kill -TERM "$follower" 2>/dev/null || true
  stop_daemons
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    echo "--- slurmctld.log (tail)"; tail -n 30 "$work/slurmctld.log" 2>/dev/null || true
    echo "--- slurmd.log (tail)"; tail -n 30 "$work/slurmd.log" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap on_exit EXIT

# Two free loopback ports.
free_port() {
  local p i
  for i in $(seq 100); do
    p=$((20000 + RANDOM % 30000))
    (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return; }
  done
  fail "no free port"
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done

node=$(hostname -s)
# The node as slurmd sees it (CPUs, sockets, cores, memory), on the loopback.
node_line=$(slurmd -C | head -n 1 | sed -E "s/^NodeName=[^ ]+/NodeName=$node NodeAddr=127.0.0.1/")
mkdir -p "$work/state" "$work/spool"
cat >"$SLURM_CONF" <<CONF
ClusterName=formsim-ci
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
SlurmdTimeout=60
KillWait=5
$node_line State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF

if ! slurmctld -f "$SLURM_CONF" || ! slurmd -f "$SLURM_CONF"; then
  fail "slurmctld or slurmd did not start"
fi
for i in $(seq 150); do
  state=$(sinfo -h -N -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
if [ "$state" != idle ]; then
  fail "the Slurm node is '$state', not idle, after 30 s"
fi
echo "slurm_test: slurmctld and slurmd up (ports $ctld_port, $slurmd_port); node $node idle"

# 2 levels x 4 seeds of a two-robot world on short courses: tasks 0-3 fail quickly (2 s of
# simulation), tasks 4-7 succeed after a few seconds.
cat >"$work/tiny.yaml" <<SPEC
name: slurm-ci
worlds: [$src/worlds/follow-n2.yaml]
seeds: 4
set: {duration.conductor_travel_m: 6}
factors:
  duration.max_sim_s: [2, 60]
SPEC
cd "$work"
"$bin" sweep tiny.yaml --no-report -j 2 --out local -q || fail "the local sweep failed"
[ "$("$bin" sweep tiny.yaml --list-tasks | wc -l)" -eq 8 ] || fail "expected 8 tasks"

"$bin" sweep tiny.yaml --no-report --backend slurm --out slurm 2>slurm.err || {
  cat slurm.err
  fail "the Slurm sweep failed"
}
cat slurm.err
grep -q "submitted Slurm job [0-9]*: 8 runs in 8 array tasks (--array=0-7)" slurm.err ||
  fail "expected one array job of 8 tasks"
grep -q '^#SBATCH --array=0-7$' slurm/formsim.sbatch || fail "the sbatch script lacks its array"
bash -n slurm/formsim.sbatch || fail "the sbatch script is not valid bash"

# Same runs: runs.csv but for its last column (wall_s), and every CSV output byte for byte.
drop_wall() { sed -E 's/,[^,]*$//' "$1"; }
diff <(drop_wall local/runs.csv) <(drop_wall slurm/runs.csv) ||
  fail "runs.csv of the Slurm backend differs from the local one's"
[ "$(wc -l <slurm/runs.csv)" -eq 9 ] || fail "expected 8 rows in runs.csv"
diff -r -x summary.json -x worker.log local/runs slurm/runs ||
  fail "a run's outputs differ between the backends"
# And the hashes each summary carries, of the final simulation state and of every output.
python3 - local/runs slurm/runs <<'PY' || fail "a run's state or output hashes differ between the backends"
import json, pathlib, sys
a, b = (pathlib.Path(p) for p in sys.argv[1:3])
runs = sorted(p.relative_to(a) for p in a.rglob("summary.json"))
assert len(runs) == 8, runs
for r in runs:
    x, y = (json.loads((d / r).read_text()) for d in (a, b))
    for key in ("state_sha256", "outputs_sha256"):
        assert x[key] and x[key] == y[key], (str(r), key, x[key], y[key])
PY
# collect writes what the sweep wrote.
mkdir written && cp slurm/runs.csv slurm/report.json slurm/report.md written/
"$bin" collect slurm -q >/dev/null
for f in runs.csv report.json report.md; do
  cmp "written/$f" "slurm/$f" || fail "collect's $f differs from the Slurm sweep's"
done
echo "slurm_test: the Slurm backend's runs equal the local backend's; collect gives the same bytes"

# scancel one task while it runs: a failed row with Slurm's state; the resume runs only it.
"$bin" sweep tiny.yaml --no-report --backend slurm --out cancel 2>cancel.err &
follower=$!
job=""
for i in $(seq 300); do
  job=$(sed -nE 's/.*submitted Slurm job ([0-9]+):.*/\1/p' cancel.err)
  [ -n "$job" ] && break
  sleep 0.1
done
[ -n "$job" ] || fail "the second Slurm sweep submitted nothing"
victim=""
for i in $(seq 600); do
  # A task of the long level (4-7) whose worker runs now (its log is there, its summary not).
  for k in $(squeue -h -r -j "$job" -t RUNNING -o %K | awk '$1 >= 4'); do
    d=cancel/runs/follow-n2/duration.max_sim_s=60/seed-$((k - 3))
    if [ -e "$d/worker.log" ] && [ ! -e "$d/summary.json" ]; then
      victim=$k
      break
    fi
  done
  [ -n "$victim" ] && break
  sleep 0.05
done
[ -n "$victim" ] || fail "no worker of job $job was seen running"
scancel "${job}_${victim}"
status=0
wait "$follower" || status=$?
[ "$status" -eq 0 ] || { cat cancel.err; fail "the Slurm sweep with a cancelled task exited with $status"; }
follower=""
cat cancel.err
row=$(awk -F, -v s=$((victim - 3)) 'NR > 1 && $3 == "60" && $2 == s' cancel/runs.csv)
case "$row" in
*"slurm: CANCELLED"*) ;;
*) fail "task $victim's row does not say slurm: CANCELLED: '$row'" ;;
esac
"$bin" sweep tiny.yaml --no-report --backend slurm --out cancel 2>resume.err || {
  cat resume.err
  fail "the resume failed"
}
cat resume.err
grep -q "submitted Slurm job [0-9]*: 1 runs in 1 array tasks (--array=$victim)" resume.err ||
  fail "the resume did not submit task $victim alone"
diff <(drop_wall local/runs.csv) <(drop_wall cancel/runs.csv) ||
  fail "after the resume, runs.csv differs from the local one's"
echo "slurm_test: scancel of task $victim gave 'slurm: CANCELLED'; the resume ran only it"
# ^C on the follower cancels the array with scancel and exits 130.
"$bin" sweep tiny.yaml --no-report --backend slurm --out interrupt 2>interrupt.err &
follower=$!
job=""
for i in $(seq 300); do
  job=$(sed -nE 's/.*submitted Slurm job ([0-9]+):.*/\1/p' interrupt.err)
  [ -n "$job" ] && break
  sleep 0.1
done
[ -n "$job" ] || fail "the interrupted Slurm sweep submitted nothing"
kill -INT "$follower"
status=0
wait "$follower" || status=$?
follower=""
cat interrupt.err
[ "$status" -eq 130 ] || fail "^C: expected exit 130, got $status"
grep -q "interrupted; cancelled Slurm job $job" interrupt.err || fail "^C did not say what it cancelled"
left=$(squeue -h -r -j "$job" -o %T 2>/dev/null | grep -vc '^COMPLETING$' || true)
[ "$left" -eq 0 ] || fail "job $job still has $left tasks after ^C"
echo "slurm_test: ^C cancelled job $job"
echo "slurm_test: PASS"
