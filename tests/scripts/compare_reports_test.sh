#!/usr/bin/env bash
# scripts/compare_reports on real reports: the expert and gtl on the same 16 random room-start tasks
# of the demo area (gnbench-eval), the counts checked against the episodes of the two reports; the
# exact sign test on reports whose outcomes are set to known splits; the --fail-if-worse gate; and
# the refusals of reports that are not of the same tasks, an odd number of reports, a file that is
# not JSON, a missing one, bad flag values.
set -euo pipefail
bin=${GNBENCH_BINARY_DIR:?}
src=${GNBENCH_SOURCE_DIR:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmp="$src/scripts/compare_reports"
for a in expert gtl; do
  "$bin/gnbench-eval" --area demo --agent $a --tasks random:16 --random-starts room --seed 5 --out "$tmp/$a" \
    --no-pictures --workers 2 >/dev/null 2>&1
done
"$cmp" "$tmp/expert" "$tmp/gtl/report.json" >"$tmp/table.md"
cat "$tmp/table.md"
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
t = sys.argv[1]
e = {x["task_id"]: x["outcome"] == "success" for x in json.load(open(t + "/expert/report.json"))["episodes"]}
g = {x["task_id"]: x["outcome"] == "success" for x in json.load(open(t + "/gtl/report.json"))["episodes"]}
assert sorted(e) == sorted(g) and len(e) == 16, "the two runs should be of the same 16 tasks"
only_e = sum(e[k] and not g[k] for k in e)
only_g = sum(g[k] and not e[k] for k in e)
assert only_e > 0, "gtl should fail some task the expert completes, or the test checks nothing"
rows = [l.strip().strip("|").split("|") for l in open(t + "/table.md") if l.startswith("| demo")]
assert len(rows) == 1, "one row for the demo area: %r" % rows
r = [c.strip() for c in rows[0]]
want = ["demo", "16", str(sum(e.values())), str(sum(g.values())), str(only_e), str(only_g)]
assert r[:6] == want, "row %r, want %r" % (r, want)
head = open(t + "/table.md").readline()
assert "| expert | gtl | only expert | only gtl |" in head, head
# Known splits: 9 tasks only A succeeded on, 1 only B: p = 2 * (1 + 10) / 2^10.
base = json.load(open(t + "/expert/report.json"))
def write(name, fails):
    j = json.loads(json.dumps(base))
    for x in j["episodes"]:
        x["outcome"] = "collision" if x["task_id"] in fails else "success"
    json.dump(j, open(t + "/" + name + ".json", "w"))
ids = sorted(e)
write("a", {ids[0]})
write("b", set(ids[1:10]))
write("c", set())
PY
"$cmp" "$tmp/a.json" "$tmp/b.json" --names A,B >"$tmp/split.md"
grep -q "^| demo | 16 | 15 | 7 | 9 | 1 | 0.0215 |$" "$tmp/split.md" || { cat "$tmp/split.md"; echo "wrong split or sign test"; exit 1; }
grep -q "| A | B | only A | only B |" "$tmp/split.md" || { echo "--names not used"; exit 1; }
"$cmp" "$tmp/c.json" "$tmp/c.json" | grep -q "^| demo | 16 | 16 | 16 | 0 | 0 | 1 |$" || { echo "equal runs should give p = 1"; exit 1; }
# Two pairs add up into a total row.
"$cmp" "$tmp/a.json" "$tmp/b.json" "$tmp/a.json" "$tmp/b.json" | grep -q "^| demo | 32 | 30 | 14 | 18 | 2 |" ||
  { echo "two pairs should add up"; exit 1; }
# More than 1,023 discordant tasks (2^n beyond a double): the exact test still answers, 2 / 2^1070.
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
t = sys.argv[1]
j = json.load(open(t + "/a.json"))
for name, won in (("big_a", 1100), ("big_b", 30)):
    k = json.loads(json.dumps(j))
    k["episodes"] = [dict(j["episodes"][0], task_id=i, outcome="success" if i < won else "collision") for i in range(1100)]
    json.dump(k, open(t + "/" + name + ".json", "w"))
PY
"$cmp" "$tmp/big_a.json" "$tmp/big_b.json" | grep -q "^| demo | 1100 | 1100 | 30 | 1070 | 0 | 1.58e-322 |$" ||
  { "$cmp" "$tmp/big_a.json" "$tmp/big_b.json"; echo "1,070 discordant tasks"; exit 1; }

refused() {  # expected message, then the arguments
  local want=$1; shift
  if "$cmp" "$@" >/dev/null 2>"$tmp/err"; then echo "accepted: $*"; exit 1; fi
  grep -qF -- "$want" "$tmp/err" || { echo "error for $*: $(cat "$tmp/err"), want: $want"; exit 1; }
}
/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j['seed']=6; json.dump(j, open(sys.argv[2], 'w'))" \
  "$tmp/a.json" "$tmp/seed6.json"
refused "$tmp/seed6.json: field 'seed' is 6, $tmp/a.json has 5: not the same tasks" "$tmp/a.json" "$tmp/seed6.json"
/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j['episodes']=j['episodes'][1:]; json.dump(j, open(sys.argv[2], 'w'))" \
  "$tmp/a.json" "$tmp/short.json"
refused "$tmp/short.json: not the same task ids as $tmp/a.json" "$tmp/a.json" "$tmp/short.json"
/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j['episodes'].append(j['episodes'][0]); json.dump(j, open(sys.argv[2], 'w'))" \
  "$tmp/a.json" "$tmp/twice.json"
refused "$tmp/twice.json: episodes[16]: task" "$tmp/a.json" "$tmp/twice.json"
refused "reports come in pairs A B [A B ...], got 3" "$tmp/a.json" "$tmp/b.json" "$tmp/c.json"
head -c 100 "$tmp/a.json" >"$tmp/cut.json"
refused "$tmp/cut.json: not JSON" "$tmp/a.json" "$tmp/cut.json"
refused "$tmp/none.json: cannot read" "$tmp/a.json" "$tmp/none.json"
echo '{"agent": "x"}' >"$tmp/other.json"
refused "$tmp/other.json: field 'area' missing" "$tmp/a.json" "$tmp/other.json"
/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); j['episodes']=3; json.dump(j, open(sys.argv[2], 'w'))" \
  "$tmp/a.json" "$tmp/noeps.json"
refused "$tmp/noeps.json: field 'episodes' is not a list" "$tmp/a.json" "$tmp/noeps.json"
refused "--names takes NAME_A,NAME_B" "$tmp/a.json" "$tmp/b.json" --names A
refused "--fail-if-worse takes a p in (0, 1], got 0.0" "$tmp/a.json" "$tmp/b.json" --fail-if-worse 0

# The CI gate: B (7 of 16) against A (15), 1 task only B completed against 9 only A, p = 0.0215.
set +e
"$cmp" "$tmp/a.json" "$tmp/b.json" --names base,new --fail-if-worse 0.05 >/dev/null 2>"$tmp/gate"; rc=$?
set -e
(( rc == 1 )) || { echo "a worse candidate passed the gate (exit $rc)"; exit 1; }
grep -qF "new completed 7 of 16 tasks against base's 15 (sign test p = 0.0215 < 0.05): worse" "$tmp/gate" ||
  { cat "$tmp/gate"; echo "the gate's message"; exit 1; }
"$cmp" "$tmp/a.json" "$tmp/b.json" --fail-if-worse 0.01 >/dev/null || { echo "p = 0.0215 should pass at 0.01"; exit 1; }
"$cmp" "$tmp/b.json" "$tmp/a.json" --fail-if-worse 0.05 >/dev/null || { echo "a better candidate failed the gate"; exit 1; }
# --by-start-room on the real pair: as many rooms as the tasks' distinct start nodes, and the
# sign-flip p that brute force over every sign choice of the rooms' differences gives.
"$cmp" "$tmp/expert" "$tmp/gtl" --by-start-room >"$tmp/rooms.md"
cat "$tmp/rooms.md"
/usr/bin/python3 - "$tmp" <<'PY'
import itertools, json, os, sys
t = sys.argv[1]
start = {x["id"]: x["start_node"] for x in json.load(open(t + "/expert/tasks.json"))["tasks"]}
e = {x["task_id"]: x["outcome"] == "success" for x in json.load(open(t + "/expert/report.json"))["episodes"]}
g = {x["task_id"]: x["outcome"] == "success" for x in json.load(open(t + "/gtl/report.json"))["episodes"]}
d = {}
for k in e:
    d[start[k]] = d.get(start[k], 0) + int(g[k] and not e[k]) - int(e[k] and not g[k])
assert len(d) > 1, "the 16 tasks should start in several rooms"
obs = abs(sum(d.values()))
sums = [abs(sum(s * v for s, v in zip(signs, d.values()))) for signs in itertools.product((1, -1), repeat=len(d))]
p = min(1.0, sum(x >= obs for x in sums) / len(sums))
row = [c.strip() for c in next(l for l in open(t + "/rooms.md") if l.startswith("| demo")).strip().strip("|").split("|")]
assert row[7] == str(len(d)) and row[8] == f"{p:.3g}", (row, len(d), p)
# One task per room: the sign test's p. Then the 10 discordant tasks of a / b in two rooms (1 and 9): p = 1.
tasks = json.load(open(t + "/expert/tasks.json"))
ids = sorted(x["id"] for x in tasks["tasks"])
for x in tasks["tasks"]:
    x["start_node"] = "room_%d" % x["id"]
json.dump(tasks, open(t + "/tasks.json", "w"))
os.makedirs(t + "/two", exist_ok=True)
for x in tasks["tasks"]:
    x["start_node"] = "r1" if x["id"] == ids[0] else "r2" if x["id"] in ids[1:10] else "r3"
json.dump(tasks, open(t + "/two/tasks.json", "w"))
PY
"$cmp" "$tmp/a.json" "$tmp/b.json" --by-start-room | grep -q "^| demo | 16 | 15 | 7 | 9 | 1 | 0.0215 | 16 | 0.0215 |$" ||
  { "$cmp" "$tmp/a.json" "$tmp/b.json" --by-start-room; echo "one task per room should give the sign test"; exit 1; }
cp "$tmp/a.json" "$tmp/b.json" "$tmp/two/"
"$cmp" "$tmp/two/a.json" "$tmp/two/b.json" --by-start-room | grep -q "^| demo | 16 | 15 | 7 | 9 | 1 | 0.0215 | 3 | 1 |$" ||
  { "$cmp" "$tmp/two/a.json" "$tmp/two/b.json" --by-start-room; echo "two rooms of 1 and 9 should give p = 1"; exit 1; }
refused "$tmp/two/b.json: task 0 starts in r1, in $tmp/a.json in room_0: not the same tasks" "$tmp/a.json" "$tmp/two/b.json" --by-start-room
mkdir -p "$tmp/lone" && cp "$tmp/a.json" "$tmp/lone/"
refused "$tmp/lone/tasks.json: cannot read" "$tmp/lone/a.json" "$tmp/b.json" --by-start-room
echo "compare_reports_test: ok"
