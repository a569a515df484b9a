#!/usr/bin/env bash
# Slurm for real: scripts/slurm/local-cluster starts a one-node cluster (munged, slurmctld,
# slurmd), and in it
#   1. gnbench-eval sharded by sbatch --array (scripts/slurm/eval.sbatch) with a dependent merge
#      job is byte-identical to the unsharded run, on the demo area and on area_3;
#   2. gnbench-dataset likewise (scripts/slurm/dataset.sbatch), file for file;
#   3. gnbench-server --executor slurm --workers 0 runs a job on two Slurm workers while one is
#      killed mid-episode (kill -9, later scancel) and the other stalls past its lease (SIGSTOP,
#      then SIGCONT):
#      the report is byte-identical to the local pool's, every episode is stored once, the late
#      result is dropped, and the killed worker is replaced;
#   4. a user's token is refused as a worker and a worker token cannot submit;
#   5. the server killed mid-job and restarted resumes the job on the worker jobs still running;
#   6. a submission to a hidden procgen split runs on the workers, which get its floors;
#   7. the server's SIGTERM cancels its worker jobs.
# It stops everything it started, the daemons by their pids (local-cluster stop).
set -euo pipefail
bin=${GNBENCH_BINARY_DIR:?}
src=${GNBENCH_SOURCE_DIR:?}
maps=${GNBENCH_MAPS_DIR:-$src/../shared/graphnav-maps}
work=$(mktemp -d "${TMPDIR:-/tmp}/gnbench-slurm-test.XXXXXX")
cluster=$work/cluster
servers=()
cleanup() {
  for p in "${servers[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${servers[@]}"; do wait "$p" 2>/dev/null || true; done
  "$src/scripts/slurm/local-cluster" stop "$cluster" || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "slurm_test: FAILED: $*" >&2
  for f in "$work"/*.log "$work"/*.err; do [[ -f "$f" ]] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
  exit 1
}
export GNBENCH_SLURM_PORT=${GNBENCH_SLURM_PORT:-16817}
eval "$("$src/scripts/slurm/local-cluster" start "$cluster")"
sinfo -h -o "%P %t %c" | grep -q "idle" || fail "the node is not idle"

same_reports() {  # A B: every report of two gnbench-eval output folders, byte for byte
  for f in report.json report.md episodes.csv tasks.json episodes.png; do
    cmp -s "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"
  done
  diff -r "$1/pictures" "$2/pictures" >/dev/null || fail "pictures differ between $1 and $2"
}

# 1. gnbench-eval: an array of 3 shards and the merge that depends on it.
eval_case() {  # NAME gnbench-eval options...
  local name=$1
  shift
  "$bin/gnbench-eval" "$@" --workers 2 --out "$work/$name-one" >"$work/$name-one.log" 2>&1 \
    || fail "the unsharded $name run"
  local jid
  jid=$(cd "$src" && GNBENCH_BIN=$bin sbatch --parsable --array=0-2 -o "$work/$name-%a.log" \
    scripts/slurm/eval.sbatch "$work/$name" "$@")
  (cd "$src" && GNBENCH_BIN=$bin sbatch --wait --dependency=afterok:"$jid" \
    -o "$work/$name-merge.log" scripts/slurm/eval.sbatch --merge "$work/$name" >/dev/null) \
    || fail "the $name array or its merge"
  [[ $(ls "$work/$name/shards" | wc -l) == 3 ]] || fail "$name: expected 3 shard folders"
  same_reports "$work/$name-one" "$work/$name"
  echo "eval.sbatch: $name, 3 shards merged, byte-identical"
}
eval_case demo --area demo --agent expert --tasks authors --seed 5
if [[ -f "$maps/area_3.yaml" ]]; then
  eval_case area_3 --maps "$maps" --area area_3 --agent gtl --tasks random:20 --seed 5
else  # as the C++ tests skip without the shared maps
  echo "eval.sbatch: area_3 SKIPPED: no area_3.yaml in $maps (set GNBENCH_MAPS_DIR)"
fi

# 2. gnbench-dataset: 2 shards merged equal the unsharded dataset, file for file.
"$bin/gnbench-dataset" --areas demo --trajectories 5 --seed 3 --width 32 --height 24 \
  --workers 2 --out "$work/data-one" >"$work/data-one.log" 2>&1 || fail "the unsharded dataset"
jid=$(cd "$src" && GNBENCH_BIN=$bin sbatch --parsable --array=0-1 -o "$work/data-%a.log" \
  scripts/slurm/dataset.sbatch "$work/data" --areas demo --trajectories 5 --seed 3 --width 32 \
  --height 24)
(cd "$src" && GNBENCH_BIN=$bin sbatch --wait --dependency=afterok:"$jid" \
  -o "$work/data-merge.log" scripts/slurm/dataset.sbatch --merge "$work/data" >/dev/null) \
  || fail "the dataset array or its merge"
for f in "$work"/data-one/*; do
  cmp -s "$f" "$work/data/$(basename "$f")" || fail "dataset file $(basename "$f") differs"
done
[[ $(ls "$work"/data/traj_*.npz | wc -l) == 5 ]] || fail "expected 5 merged trajectories"
echo "dataset.sbatch: 2 shards merged, file for file"

# 3. The server's job on Slurm workers, with faults, against the local pool.
printf 'alice alice-token-0123\n' >"$work/users"
printf 'rig worker-token-4567\n' >"$work/workers"
start_server() {  # NAME PORT args...: sets $address (PORT 0: a free one)
  local name=$1 port=$2
  shift 2
  "$bin/gnbench-server" --port "$port" "$@" >"$work/$name.out" 2>"$work/$name.err" &
  servers+=($!)
  for _ in $(seq 200); do grep -q "listening on" "$work/$name.out" && break; sleep 0.05; done
  address=$(sed -n 's/^listening on \([^ ]*\).*/\1/p' "$work/$name.out")
  [[ -n "$address" ]] || fail "$name did not start"
}
job_args=(--area demo --agent expert --tasks random:150 --seed 7)
start_server local 0 --workers 2 --tokens "$work/users"
local_address=$address
local_job=$(GNBENCH_TOKEN=alice-token-0123 "$bin/gnbench" --server "$local_address" submit "${job_args[@]}")
"$bin/gnbench" --server "$local_address" watch "$local_job" >/dev/null 2>&1 || fail "the local pool's job"
"$bin/gnbench" --server "$local_address" report "$local_job" --format json >"$work/local.json"

# The shipped suites but procgen-v1, and a hidden procgen split of two floors (section 6).
mkdir -p "$work/suites"
cp "$src/maps/suites/demo-v1.yaml" "$work/suites/"
printf 'name: pg\nversion: 1\nsplits:\n  - {name: test, hidden: true, procgen: {floors: 2, tasks: 3}}\n' \
  >"$work/suites/pg.yaml"
# A fixed secret: the hidden split's floors are drawn from it, so every run judges the same ones.
echo "slurm-test-secret" >"$work/secret"
start_server slurm 0 --workers 0 --executor slurm --slurm-workers 2 --lease-s 2 \
  --tokens "$work/users" --worker-tokens "$work/workers" --db "$work/slurm.db" \
  --suites "$work/suites" --procgen --leaderboard-secret "$work/secret"
slurm_address=$address
grep -q "2 on slurm" "$work/slurm.out" || fail "the server does not say it runs 2 workers on slurm"
name=
for _ in $(seq 100); do
  name=$(sed -n 's/.*, \(gnbench-worker-[^)]*\)).*/\1/p' "$work/slurm.err" | head -1)
  [[ -n "$name" ]] && break
  sleep 0.1
done
[[ -n "$name" ]] || fail "the server logged no worker job"
worker_pid() {  # SLURM_JOB_ID: the pid of its gnbench-worker
  local p
  for p in $(pgrep -f "gnbench-worker --server $slurm_address" || true); do
    if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "SLURM_JOB_ID=$1"; then
      echo "$p"
      return
    fi
  done
}
# Both workers up and asking for work.
for _ in $(seq 300); do
  [[ $(grep -l "serving $slurm_address" "$work"/slurm.db.slurm/worker-*.log 2>/dev/null | wc -l) -ge 2 ]] && break
  sleep 0.1
done
mapfile -t jobs < <(squeue -h -n "$name" -t RUNNING -o %i | sort -n)
[[ ${#jobs[@]} == 2 ]] || fail "expected 2 running worker jobs, squeue has ${#jobs[@]}"
job=$(GNBENCH_TOKEN=alice-token-0123 "$bin/gnbench" --server "$slurm_address" submit "${job_args[@]}")
# Stops worker $1 while it holds a lease (seen in gnbench jobs); echoes its pid.
stop_mid_episode() {
  local pid
  pid=$(worker_pid "$1")
  [[ -n "$pid" ]] || fail "no process for worker job $1"
  for _ in $(seq 400); do
    kill -STOP "$pid"
    if "$bin/gnbench" --server "$slurm_address" jobs | grep -q "episode [0-9]* on slurm job $1 "; then
      echo "$pid"
      return
    fi
    kill -CONT "$pid"
    sleep 0.02
  done
  fail "worker job $1 never held a lease"
}
killed=$(stop_mid_episode "${jobs[0]}")
[[ -n "$killed" ]] || fail "could not catch worker job ${jobs[0]} mid-episode"
kill -9 "$killed"
echo "killed worker job ${jobs[0]} (pid $killed) mid-episode"
stalled=$(stop_mid_episode "${jobs[1]}")
[[ -n "$stalled" ]] || fail "could not catch worker job ${jobs[1]} mid-episode"
sleep 3.5  # past --lease-s 2: its episode runs again elsewhere
kill -CONT "$stalled"
echo "stalled worker job ${jobs[1]} (pid $stalled) past its lease"
GNBENCH_TOKEN=alice-token-0123 timeout 300 "$bin/gnbench" --server "$slurm_address" watch "$job" \
  >"$work/watch.log" 2>&1 || fail "the Slurm job did not finish"
"$bin/gnbench" --server "$slurm_address" report "$job" --format json >"$work/slurm.json"
cmp -s "$work/local.json" "$work/slurm.json" || fail "the Slurm workers' report differs from the local pool's"
grep -q '"episodes": 150' "$work/slurm.json" || fail "the report lacks its 150 episodes"
stored=$(/usr/bin/python3 -c "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); print(*c.execute('select count(*), count(distinct idx) from episodes where job=?', (sys.argv[2],)).fetchone())" "$work/slurm.db" "$job")
[[ "$stored" == "150 150" ]] || fail "stored episodes (rows, distinct): $stored, expected 150 150"
[[ $(grep -c "lease expired; it runs again" "$work/slurm.err") -ge 2 ]] \
  || fail "expected the two lost leases to expire"
grep -q "a late result (episode [0-9]*), dropped" "$work/slurm.err" || fail "the late result was not dropped"
grep -q "result dropped by the server" "$work"/slurm.db.slurm/worker-"${jobs[1]}".log \
  || fail "the stalled worker was not told its result was dropped"
[[ $(grep -c "slurm: submitted worker job" "$work/slurm.err") -ge 3 ]] \
  || fail "the killed worker was not replaced"
echo "server on slurm: 150 episodes, one worker killed, one stalled: byte-identical, none doubled"

# 4. Tokens: a user's token cannot lease, a worker token cannot submit.
set +e
GNBENCH_WORKER_TOKEN=alice-token-0123 "$bin/gnbench-worker" --server "$slurm_address" \
  --retry-s 2 >"$work/user-worker.out" 2>&1
rc=$?
GNBENCH_TOKEN=worker-token-4567 "$bin/gnbench" --server "$slurm_address" submit "${job_args[@]}" \
  >"$work/worker-submit.out" 2>&1
rc2=$?
set -e
[[ $rc == 2 ]] || fail "a worker with a user's token exited $rc, expected 2"
grep -q "PERMISSION_DENIED: authorization: a user's token (--tokens) cannot lease episodes" \
  "$work/user-worker.out" || fail "the user's token was not refused by name: $(cat "$work/user-worker.out")"
[[ $rc2 != 0 ]] || fail "a worker token submitted a job"
grep -q "PERMISSION_DENIED: authorization: a worker token (--worker-tokens) can only lease episodes" \
  "$work/worker-submit.out" || fail "the worker token was not refused by name: $(cat "$work/worker-submit.out")"
echo "tokens: a user's token cannot lease, a worker token cannot submit"

# 5. The server killed mid-job (kill -9) and restarted on its port and database: it resumes the
#    job and re-uses the worker jobs still running (none submitted), with the same report.
job2_args=(--area demo --agent expert --tasks random:600 --seed 9)  # long enough to cut
local_job2=$(GNBENCH_TOKEN=alice-token-0123 "$bin/gnbench" --server "$local_address" submit "${job2_args[@]}")
"$bin/gnbench" --server "$local_address" watch "$local_job2" >/dev/null 2>&1 || fail "the local pool's job 2"
"$bin/gnbench" --server "$local_address" report "$local_job2" --format json >"$work/local2.json"
job2=$(GNBENCH_TOKEN=alice-token-0123 "$bin/gnbench" --server "$slurm_address" submit "${job2_args[@]}")
for _ in $(seq 600); do
  done_now=$("$bin/gnbench" --server "$slurm_address" jobs | awk -v j="$job2" '$1 == j {split($6, a, "/"); print a[1]}')
  [[ -n "$done_now" && "$done_now" -ge 30 ]] && break
  sleep 0.05
done
# One worker scancelled mid-episode: Slurm ends it, the pool replaces it, the episode runs again.
mapfile -t jobs < <(squeue -h -n "$name" -t RUNNING -o %i | sort -n)
stop_mid_episode "${jobs[0]}" >/dev/null
scancel "${jobs[0]}"
for _ in $(seq 300); do
  now=$(squeue -h -n "$name" -t RUNNING -o %i | sort -n | tr '\n' ' ')
  [[ "$now" != *"${jobs[0]} "* && $(wc -w <<<"$now") == 2 ]] && break
  sleep 0.1
done
[[ "$now" != *"${jobs[0]} "* && $(wc -w <<<"$now") == 2 ]] \
  || fail "the scancelled worker job ${jobs[0]} was not replaced (running: $now)"
echo "scancelled worker job ${jobs[0]} mid-episode; running now: $now"
kill -9 "${servers[1]}"
wait "${servers[1]}" 2>/dev/null || true
done_now=$(/usr/bin/python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('select count(*) from episodes where job=?', (sys.argv[2],)).fetchone()[0])" "$work/slurm.db" "$job2")
[[ "$done_now" -lt 600 ]] || fail "job 2 ended before the server was killed"
echo "killed the server at $done_now/600 episodes of $job2"
[[ $(squeue -h -n "$name" -t RUNNING -o %i | wc -l) == 2 ]] || fail "the worker jobs did not outlive the server"
start_server slurm2 "${slurm_address##*:}" --workers 0 --executor slurm --slurm-workers 2 \
  --lease-s 2 --tokens "$work/users" --worker-tokens "$work/workers" --db "$work/slurm.db" \
  --suites "$work/suites" --procgen --leaderboard-secret "$work/secret"
[[ "$address" == "$slurm_address" ]] || fail "the restarted server is on $address, not $slurm_address"
grep -q "job $job2 resumed" "$work/slurm2.err" || fail "the job was not resumed"
GNBENCH_TOKEN=alice-token-0123 timeout 300 "$bin/gnbench" --server "$slurm_address" watch "$job2" \
  >"$work/watch2.log" 2>&1 || fail "the resumed job did not finish"
"$bin/gnbench" --server "$slurm_address" report "$job2" --format json >"$work/slurm2.json"
cmp -s "$work/local2.json" "$work/slurm2.json" || fail "the resumed job's report differs from the local pool's"
sleep 4  # past a count of the pool
if grep -q "slurm: submitted worker job" "$work/slurm2.err"; then
  fail "the restarted server submitted workers instead of re-using the running ones"
fi
echo "server restarted mid-job: resumed on the same 2 worker jobs, byte-identical"

# 6. A hidden procgen split's floors (written beside the database) reach the workers: its
#    submission runs there, every episode judged. The fixed secret draws the same two floors each
#    run; the expert succeeds on all 6 of their tasks (a drawn pair can hold a floor where it
#    fails on half: floors range from 75 % to 100 %).
grep -q "pg/test: 2 floors kept in $work/slurm.db.procgen/pg/test" "$work/slurm2.err" \
  || fail "the restarted server did not keep the split's floors"
GNBENCH_TOKEN=alice-token-0123 timeout 300 "$bin/gnbench" --server "$slurm_address" run --suite pg \
  --split test --name "the expert" --agent expert --min-success 0.66 >"$work/procgen.log" 2>&1 \
  || fail "the procgen submission on the workers: $(tail -3 "$work/procgen.log")"
grep -q "success 6/6 " "$work/procgen.log" || fail "procgen: $(tail -3 "$work/procgen.log")"
echo "procgen: $(grep -o 'success [0-9]*/6[^.]*' "$work/procgen.log") on the Slurm workers"

# 7. SIGTERM: the server cancels its worker jobs.
kill -TERM "${servers[2]}"
wait "${servers[2]}" || fail "the Slurm server did not stop cleanly"
for _ in $(seq 100); do
  [[ -z "$(squeue -h -n "$name" -t PENDING,RUNNING -o %i)" ]] && break
  sleep 0.1
done
[[ -z "$(squeue -h -n "$name" -t PENDING,RUNNING -o %i)" ]] || fail "worker jobs left after SIGTERM"
grep -q "slurm: cancelled the worker jobs" "$work/slurm2.err" || fail "no cancel logged"
echo "slurm: ok"
