#!/usr/bin/env bash
# `aags submit` on a real single-node Slurm cluster (docs/CLUSTER.md). Starts munged,
# slurmctld and slurmd from a slurm.conf in a temporary directory (private munge socket,
# private ports, nothing of the system's configuration used or changed), submits 4 shards
# of configs/sailing-quick.json (--trials 8) through `aags submit` with a hostile config
# path, output directory and --sbatch-arg, waits for the array and the merge (bounded),
# and checks that the merged records equal those of a single-process run of the same study
# (every field but the timings) and that none of the hostile values ran anything; then the
# same for a study of a user's Python model (2 shards of 2 worker processes). Stops the
# daemons it started, by PID, and removes its directory.
#   tests/slurm_cluster_test.sh AAGS SOURCE_DIR
# Exit 0 passed, 1 failed, 77 skipped (not root, or Slurm / munge not installed: ctest
# SKIP_RETURN_CODE).
set -euo pipefail

aags="$1"
source_dir="$2"
wait_seconds="${AAGS_SLURM_TEST_TIMEOUT:-240}"

skip() { echo "SKIPPED: $*" >&2; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root to start munged, slurmctld and slurmd (CI runs as root)"
for program in munged slurmctld slurmd sbatch squeue scontrol sinfo setpriv; do
  command -v "$program" >/dev/null || skip "$program not found (scripts/test.sh installs the Debian packages slurm-wlm and munge)"
done
for user in munge slurm; do
  getent passwd "$user" >/dev/null || skip "no user $user (created by the Debian packages munge and slurm-wlm)"
done

tmp="$(mktemp -d /tmp/aags_slurm_test.XXXXXX)"
chmod 755 "$tmp"
daemon_pids=()
cleanup() {
  local pid
  for pid in "${daemon_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${daemon_pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap cleanup EXIT

show_logs() {
  local log
  for log in "$tmp"/munge/munged.log "$tmp"/slurm/log/*; do
    [ -f "$log" ] && { echo "---- $log (last 40 lines)" >&2; tail -n 40 "$log" >&2; }
  done
  echo "---- squeue / scontrol" >&2
  squeue >&2 2>&1 || true
  scontrol show job >&2 2>&1 || true
  if [ -n "${out:-}" ] && [ -d "$out/slurm/logs" ]; then
    for log in "$out"/slurm/logs/*; do echo "---- $log" >&2; tail -n 20 "$log" >&2; done
  fi
}
fail() { echo "FAILED: $*" >&2; show_logs; exit 1; }

# same_records MERGED SINGLE N: the merged study's config.json and records (timings left out)
# equal the single-process run's, and there are N records.
same_records() {
  /usr/bin/python3 - "$1" "$2" "$3" <<'EOF'
import json, sys
def records(directory):
    out = []
    with open(directory + "/trials.jsonl") as f:
        for line in f:
            record = json.loads(line)
            record.pop("decision_seconds")  # the only timing field (runner.hpp)
            out.append(json.dumps(record, sort_keys=True))
    return sorted(out)
merged, single = records(sys.argv[1]), records(sys.argv[2])
config_merged = json.load(open(sys.argv[1] + "/config.json"))
config_single = json.load(open(sys.argv[2] + "/config.json"))
assert config_merged == config_single, "config.json differs"
assert len(single) == int(sys.argv[3]), len(single)
assert merged == single, "records differ"
print("merged records equal the single run's: %d records" % len(merged), file=sys.stderr)
EOF
}


# Two free TCP ports for slurmctld and slurmd.
port_in_use() { ss -Hltn "sport = :$1" 2>/dev/null | grep -q . ; }
ctld_port=0
for _ in $(seq 50); do
  candidate=$((20000 + RANDOM % 20000))
  if ! port_in_use "$candidate" && ! port_in_use $((candidate + 1)); then ctld_port=$candidate; break; fi
done
[ "$ctld_port" -ne 0 ] || fail "no two free TCP ports found"
slurmd_port=$((ctld_port + 1))

# munged on a private socket, as user munge (it refuses to run as root).
mkdir -p "$tmp/munge"
chown munge:munge "$tmp/munge"
head -c 1024 /dev/urandom >"$tmp/munge/munge.key"
chown munge:munge "$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
setpriv --reuid=munge --regid=munge --init-groups munged --foreground --socket="$socket" \
  --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  >"$tmp/munge/munged.log" 2>&1 &
daemon_pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || fail "munged did not create its socket"

host="$(hostname -s)"
memory_mb=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 2048 ))
mkdir -p "$tmp/slurm/state" "$tmp/slurm/spool" "$tmp/slurm/log"
chown -R slurm:slurm "$tmp/slurm"
export SLURM_CONF="$tmp/slurm/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=aagstest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=slurm
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
StateSaveLocation=$tmp/slurm/state
SlurmdSpoolDir=$tmp/slurm/spool
SlurmctldPidFile=$tmp/slurm/slurmctld.pid
SlurmdPidFile=$tmp/slurm/slurmd.pid
SlurmctldLogFile=$tmp/slurm/log/slurmctld.log
SlurmdLogFile=$tmp/slurm/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$memory_mb State=UNKNOWN
PartitionName=aags Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -f "$SLURM_CONF" >"$tmp/slurm/log/slurmctld.stdout" 2>&1 &
ctld_pid=$!
daemon_pids+=($ctld_pid)
slurmd -D -f "$SLURM_CONF" >"$tmp/slurm/log/slurmd.stdout" 2>&1 &
slurmd_pid=$!
daemon_pids+=($slurmd_pid)
idle=""
for _ in $(seq 100); do
  # A daemon that exited (a host it cannot resolve, no cgroup file system, ...) fails the
  # test at once with its log, instead of leaving sinfo to retry until the ctest timeout.
  kill -0 "$ctld_pid" 2>/dev/null || fail "slurmctld exited during start-up"
  kill -0 "$slurmd_pid" 2>/dev/null || fail "slurmd exited during start-up"
  idle="$(timeout 5 sinfo -h -N -o '%t' 2>/dev/null || true)"
  [ "$idle" = idle ] && break
  sleep 0.2
done
[ "$idle" = idle ] || fail "the node did not become idle within 20 s (sinfo: '$idle')"

# The study, under a path and an output directory no shell may misread; the extra sbatch
# option carries the same kind of text (its value reaches sbatch as one argument).
hostile="it's a \"study\" \$(touch $tmp/pwned1) \`touch $tmp/pwned2\`; touch $tmp/pwned3 &"
mkdir -p "$tmp/$hostile"
config="$tmp/$hostile/sailing-quick
config.json"
cp "$source_dir/configs/sailing-quick.json" "$config"
out="$tmp/out $hostile"
comment="aags test \$(touch $tmp/pwned4) \`touch $tmp/pwned5\` ; 'q' \"q\""
submitted="$("$aags" submit "$config" --out "$out" --shards 4 --threads 1 --trials 8 --time 00:10:00 \
  --sbatch-arg="--comment=$comment")" || fail "aags submit failed"
echo "submitted: $submitted" >&2
array_job="$(/usr/bin/python3 -c 'import json,sys; print(json.loads(sys.argv[1])["array_job"])' "$submitted")"
merge_job="$(/usr/bin/python3 -c 'import json,sys; print(json.loads(sys.argv[1])["merge_job"])' "$submitted")"

# The reference: the same study in one process, while the cluster works.
"$aags" experiment "$source_dir/configs/sailing-quick.json" --trials 8 --out "$tmp/single" --threads 1 --quiet \
  >/dev/null || fail "the single-process run failed"

# Waits for the merge job $1 (of the array job $2) to complete, bounded.
wait_for_merge() {
  local state=""
  for _ in $(seq "$((wait_seconds * 2))"); do
    state="$(scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 || true)"
    case "$state" in
      JobState=COMPLETED) return 0 ;;
      JobState=FAILED | JobState=CANCELLED | JobState=TIMEOUT | JobState=NODE_FAIL | JobState=OUT_OF_MEMORY)
        fail "the merge job $1 ended with $state (array job $2)" ;;
    esac
    sleep 0.5
  done
  fail "the merge job $1 did not complete within $wait_seconds s ($state)"
}
wait_for_merge "$merge_job" "$array_job"
echo "array job $array_job and merge job $merge_job completed" >&2

# Every array task completed, and the merged study holds exactly the single run's records.
tasks="$(scontrol show job "$array_job" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' ')"
[ "$tasks" = " 4 JobState=COMPLETED" ] || fail "array tasks: $tasks"
# 8 trials x the 16 entries of sailing-quick.json
same_records "$out" "$tmp/single" $((8 * 16)) || fail "the merged records differ from the single-process run"
[ -f "$out/summary.csv" ] || fail "the merge job wrote no report ($out/summary.csv)"
for marker in "$tmp"/pwned*; do
  [ -e "$marker" ] && fail "a hostile value was executed: $marker exists"
done
comment_seen="$(scontrol show job "$array_job" | grep -o 'Comment=.*' | head -1 || true)"
comment_seen="${comment_seen%"${comment_seen##*[! ]}"}"  # scontrol pads the line with a space
[ "$comment_seen" = "Comment=$comment" ] || fail "sbatch got another comment: '$comment_seen'"

# A user's Python model, a module outside the repository in the directory `aags submit` runs
# in (no PYTHONPATH: aags puts that directory on it, and sbatch passes it on to the tasks,
# which run in the study directory): 2 shards of 2 workers each, merged, reported with the
# model's own metric, and the records equal to one process's.
mkdir -p "$tmp/models"
cat >"$tmp/models/coin_model.py" <<'EOF'
class Coins:
    reward_bounds = (0.0, 1.0)
    time_limit = 4
    def initial_state(self, rng):
        return (0, rng.integers(2))
    def actions(self, state):
        return [0, 1]
    def step(self, state, action, rng):
        win = rng.random() < (0.35 if action == state[1] else 0.65)
        return (state[0] + 1, state[1]), float(win), False
    def episode_metrics(self, states, actions, rewards, terminal):
        return {"wins": sum(rewards)}
def make():
    return Coins()
EOF
cat >"$tmp/coin-study.json" <<'EOF'
{"env": "python:coin_model:make", "trials": 6, "master_seed": 9,
 "planners": [{"label": "UCT", "planner": "uct", "params": {"budget": 40}},
              {"label": "AAGS a={alpha}", "planner": "aags", "params": {"budget": 40}, "sweep": {"alpha": [0, 1]}}]}
EOF
out="$tmp/coin out"
submitted="$(cd "$tmp/models" && env -u PYTHONPATH "$aags" submit "$tmp/coin-study.json" --out "$out" --shards 2 \
  --threads 2 --time 10)" || fail "aags submit of the Python-model study failed"
echo "submitted: $submitted" >&2
array_job="$(/usr/bin/python3 -c 'import json,sys; print(json.loads(sys.argv[1])["array_job"])' "$submitted")"
merge_job="$(/usr/bin/python3 -c 'import json,sys; print(json.loads(sys.argv[1])["merge_job"])' "$submitted")"
(cd "$tmp/models" && "$aags" experiment "$tmp/coin-study.json" --out "$tmp/coin-single" --threads 1 --quiet >/dev/null) \
  || fail "the single-process run of the Python-model study failed"
wait_for_merge "$merge_job" "$array_job"
tasks="$(scontrol show job "$array_job" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' ')"
[ "$tasks" = " 2 JobState=COMPLETED" ] || fail "Python-model array tasks: $tasks"
same_records "$out" "$tmp/coin-single" $((6 * 3)) \
  || fail "the merged Python-model records differ from the single-process run"
grep -q "model_wins_mean" "$out/summary.csv" || fail "the Python-model report has no column of the model's metric"
echo "PASSED" >&2
