#!/usr/bin/env bash
# The Python example client (client/python/remote_agent.py, Debian's python3-grpcio) drives two
# episodes against a real gnbench-server; the run is stored and reported like any job.
set -euo pipefail
bin=${GNBENCH_BINARY_DIR:?}
src=${GNBENCH_SOURCE_DIR:?}
tmp=$(mktemp -d)
trap 'kill $server 2>/dev/null || true; rm -rf "$tmp"' EXIT
"$bin/gnbench-server" --port 0 --workers 1 >"$tmp/server.out" 2>"$tmp/server.err" &
server=$!
for _ in $(seq 100); do grep -q "listening on" "$tmp/server.out" && break; sleep 0.1; done
address=$(sed -n 's/^listening on \([^ ]*\).*/\1/p' "$tmp/server.out")
[[ -n "$address" ]] || { echo "server did not start"; cat "$tmp/server.err"; exit 1; }
/usr/bin/python3 "$src/client/python/remote_agent.py" --server "$address" --package "$bin/python" \
  --tasks random:2 --seed 1 --max-steps 60 --name py-example | tee "$tmp/agent.out"
[[ $(grep -c "^  result: " "$tmp/agent.out") == 2 ]] || { echo "expected two episode results"; exit 1; }
grep -q "JOB_DONE: success" "$tmp/agent.out" || { echo "the run did not finish"; exit 1; }
job=$(sed -n 's/^job \(job-[0-9a-f-]*\): 2 episodes$/\1/p' "$tmp/agent.out")
"$bin/gnbench" --server "$address" report "$job" --format json >"$tmp/report.json"
grep -q '"agent": "py-example"' "$tmp/report.json" || { echo "report lacks the agent"; head -5 "$tmp/report.json"; exit 1; }
grep -q '"episodes": 2' "$tmp/report.json" || { echo "report lacks the episodes"; exit 1; }
"$bin/gnbench" --server "$address" jobs | grep -q "$job .*py-example\*" || { echo "jobs does not list the remote run"; exit 1; }
# A leaderboard submission: the suite's split fixes the areas and tasks (the demo's 24).
/usr/bin/python3 "$src/client/python/remote_agent.py" --server "$address" --package "$bin/python" \
  --suite demo-v1 --split val --name py-example --entry "Python example" --width 32 --height 24 >"$tmp/suite.out"
[[ $(grep -c "^  result: " "$tmp/suite.out") == 24 ]] || { echo "expected 24 episode results"; tail "$tmp/suite.out"; exit 1; }
"$bin/gnbench" --server "$address" standings demo-v1 --split val | grep -q "| 1 | Python example | anonymous |" \
  || { echo "the standings lack the remote submission"; exit 1; }
# A refused start comes back as one readable line and exit 2.
set +e
/usr/bin/python3 "$src/client/python/remote_agent.py" --server "$address" --package "$bin/python" --area nowhere 2>"$tmp/err"
rc=$?
set -e
[[ $rc == 2 ]] || { echo "expected exit 2, got $rc"; exit 1; }
grep -q "INVALID_ARGUMENT: areas\[0\]: unknown area 'nowhere'" "$tmp/err" || { cat "$tmp/err"; exit 1; }
echo "python client: ok"
