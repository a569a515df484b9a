#!/usr/bin/env bash
# Training end to end on a tiny dataset: gnbench-dataset on the demo area, a few optimiser steps of
# every behaviour network (scripts/nn/train_behaviors.py, Debian's python3-torch), of the GLN
# (train_gln.py, with its Table II accuracy) and of phasenet and behavrnn (train_baselines.py),
# export, and the C++ loader reads every network and matches PyTorch's output on its fixture.
set -euo pipefail
bin=${GNBENCH_BINARY_DIR:?}
src=${GNBENCH_SOURCE_DIR:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin/gnbench-dataset" --areas demo --trajectories 4 --seed 11 --out "$tmp/train" --workers 2 >/dev/null
"$bin/gnbench-dataset" --areas demo --trajectories 2 --seed 12 --out "$tmp/val" --workers 2 >/dev/null
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/models" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1
for n in cf fd tl tr; do
  for f in "$n.gnw" "$n.fixture.gnw" "${n}_loss.csv" "${n}_loss.png"; do
    [[ -s "$tmp/models/$f" ]] || { echo "missing $f"; exit 1; }
  done
done
grep -q '"val_loss"' "$tmp/models/manifest.json" || { echo "manifest lacks the validation loss"; exit 1; }
/usr/bin/python3 "$src/scripts/nn/train_gln.py" --profile compact --train "$tmp/train" --val "$tmp/val" --out "$tmp/models" \
  --maps "$src/maps/demo" --gnbench-maps "$bin/gnbench-maps" --epochs 1 --max-steps 3 --val-samples 64 --threads 1
/usr/bin/python3 "$src/scripts/nn/train_baselines.py" --profile compact --train "$tmp/train" --val "$tmp/val" --out "$tmp/models" \
  --epochs 1 --max-steps 2 --threads 1
for f in gln.gnw gln.fixture.gnw gln_accuracy.json phasenet.gnw phasenet.fixture.gnw behavrnn.gnw behavrnn.fixture.gnw; do
  [[ -s "$tmp/models/$f" ]] || { echo "missing $f"; exit 1; }
done
/usr/bin/python3 - "$tmp/models/manifest.json" <<'PY'
import json, sys
n = json.load(open(sys.argv[1]))["networks"]
for k in ("cf", "fd", "tl", "tr", "gln", "phasenet", "behavrnn"):
    assert k in n, f"manifest lacks {k}"
a = n["gln"]["accuracy"]["sequential"]["val"]
assert a["frames"] > 0 and 0 <= a["accuracy"] <= 1, a
assert 0.5 <= n["phasenet"]["switch_at"] <= 0.95, n["phasenet"]
PY
"$bin/bench_nn" --parity --dir "$tmp/models" | tee "$tmp/parity.txt"
[[ $(grep -c "relative error" "$tmp/parity.txt") -ge 7 ]] || { echo "expected at least 7 networks in the parity check"; exit 1; }
# The LSTM behaviours on whole runs (--sequences runs): trains, exports, and the C++ loader matches.
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/runs" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl --sequences runs >/dev/null
grep -q '"sequences": "runs"' "$tmp/runs/manifest.json" || { echo "manifest lacks sequences: runs"; exit 1; }
"$bin/bench_nn" --parity --dir "$tmp/runs" | tee "$tmp/parity_runs.txt"
[[ $(grep -c "relative error" "$tmp/parity_runs.txt") -ge 1 ]] || { echo "no parity check of the whole-run tl"; exit 1; }
# --mirror: every frame also mirrored, tl and tr on each other's (the item counts add up).
# With a burn-in, tl's header carries it (the agent primes the LSTM alike) and the export still
# matches PyTorch; a burn-in longer than the 20-frame windows is refused naming the flag.
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/burn" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl --burn-in 3 >/dev/null
grep -q '"burn_in": 3' "$tmp/burn/manifest.json" || { echo "manifest lacks burn_in: 3"; exit 1; }
grep -aq '"burn_in": 3' "$tmp/burn/tl.gnw" || { echo "tl.gnw's header lacks burn_in: 3"; exit 1; }
"$bin/bench_nn" --parity --dir "$tmp/burn" | tee "$tmp/parity_burn.txt"
[[ $(grep -c "relative error" "$tmp/parity_burn.txt") -ge 1 ]] || { echo "no parity check of the burnt-in tl"; exit 1; }
if /usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/burn21" --max-steps 1 --threads 1 --behaviors tl --burn-in 21 2>"$tmp/burn21.err"; then
  echo "--burn-in 21 accepted"; exit 1
fi
grep -q -- "--burn-in: 21 frames, at most the windows' 20 (0 to 20" "$tmp/burn21.err" || { cat "$tmp/burn21.err"; exit 1; }
# --lead-weight: a turn's frames before the expert begins to turn (|w| of the label <= 0.2 so far)
# weigh W in training; the frames it picks on a hand-made run, the manifest records W, the weights
# differ from the unweighted run's, and a weight of 0 is refused naming the flag.
/usr/bin/python3 - "$src/scripts/nn" <<'PY'
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import train_behaviors as T
import gnbench_nn as G
b = {n: G.BEHAVIORS.index(n) for n in ("cf", "tl", "tr")}
run = np.array([b["cf"], b["cf"], b["tl"], b["tl"], b["tl"], b["tl"], b["cf"], b["tr"], b["tr"], b["tr"], b["tl"]], np.int8)
w = np.array([0.0, 0.0, 0.1, -0.15, 0.5, 0.1, 0.0, -0.3, -0.1, 0.0, 0.15], np.float32)
tr = {"plan_behavior": run, "label": np.stack([np.full_like(w, 0.4), w], 1)}
got = T.lead_frames(tr).tolist()
want = [False, False, True, True, False, False, False, False, False, False, True]
assert got == want, (got, want)
PY
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/lead" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors cf,tl --lead-weight 4 >/dev/null
/usr/bin/python3 - "$src/scripts/nn" "$tmp/models" "$tmp/lead" <<'PY'
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
n = json.load(open(f"{sys.argv[3]}/manifest.json"))["networks"]
assert n["tl"]["lead_weight"] == 4 and "lead_weight" not in n["cf"], n
_, a = G.read_weights(f"{sys.argv[2]}/tl.gnw")
_, b = G.read_weights(f"{sys.argv[3]}/tl.gnw")
assert any(not np.array_equal(a[k], b[k]) for k in a), "--lead-weight 4 left tl's weights as they were"
_, a = G.read_weights(f"{sys.argv[2]}/cf.gnw")
_, b = G.read_weights(f"{sys.argv[3]}/cf.gnw")
assert all(np.array_equal(a[k], b[k]) for k in a), "--lead-weight changed cf, which has no turn frames"
PY
if /usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/lead0" --max-steps 1 --threads 1 --behaviors tl --lead-weight 0 2>"$tmp/lead0.err"; then
  echo "--lead-weight 0 accepted"; exit 1
fi
grep -q -- "--lead-weight: 0.0, not a weight in (0, 100]" "$tmp/lead0.err" || { cat "$tmp/lead0.err"; exit 1; }
# --share DIR=F: each epoch draws a share F of the samples from DIR's, the rest from the other
# folders'; the log gives both shares, the manifest records F, and a folder not trained on or a
# share outside (0, 1) is refused naming the flag.
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --train "$tmp/val" --val "$tmp/val" \
  --out "$tmp/share" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors cf --share "$tmp/val=0.25" \
  >"$tmp/share.log"
grep -q "cf: $tmp/val: .* drawn as 0.250 of each epoch" "$tmp/share.log" || { cat "$tmp/share.log"; exit 1; }
grep -q "cf: $tmp/train: .* drawn as 0.750 of each epoch" "$tmp/share.log" || { cat "$tmp/share.log"; exit 1; }
/usr/bin/python3 -c 'import json, sys; n = json.load(open(sys.argv[1]))["networks"]["cf"]; assert n["share"] == {"val": 0.25}, n' \
  "$tmp/share/manifest.json"
for bad in "$tmp/other=0.5" "$tmp/val=1" "$tmp/train=0.2 --share $tmp/train=0.3"; do
  # shellcheck disable=SC2086  # the last case is two flags
  if /usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
    --out "$tmp/share_bad" --max-steps 1 --threads 1 --behaviors cf --share $bad 2>"$tmp/share_bad.err"; then
    echo "--share $bad accepted"; exit 1
  fi
  grep -q -- "--share: " "$tmp/share_bad.err" || { cat "$tmp/share_bad.err"; exit 1; }
done
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/mirror" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors cf,tl --mirror >/dev/null
/usr/bin/python3 - "$tmp/models/manifest.json" "$tmp/mirror/manifest.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["training"]["mirror"] is True, b["training"]
n, m = a["networks"], b["networks"]
assert m["cf"]["train_items"] == 2 * n["cf"]["train_items"], (m["cf"], n["cf"])
assert m["tl"]["train_items"] == n["tl"]["train_items"] + n["tr"]["train_items"], (m["tl"], n["tl"], n["tr"])
print("mirrored items: cf", m["cf"]["train_items"], "tl", m["tl"]["train_items"])
PY
"$bin/bench_nn" --parity --dir "$tmp/mirror" | grep -c "relative error" | grep -qx 2 || { echo "no parity check of the mirrored networks"; exit 1; }
# Seeded: a second run gives the same weights.
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/again" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors cf,tl >/dev/null
/usr/bin/python3 - "$src/scripts/nn" "$tmp/models" "$tmp/again" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
for n in ("cf", "tl"):
    _, a = G.read_weights(f"{sys.argv[2]}/{n}.gnw")
    _, b = G.read_weights(f"{sys.argv[3]}/{n}.gnw")
    assert a.keys() == b.keys() and all((a[k] == b[k]).all() for k in a), f"{n}: a second run gave other weights"
print("a second run gave the same weights")
PY
# Each network is seeded on its own: tl trained alone equals tl trained beside the others. A later
# call that trains one network on more folders records them in that network's entry; the others'
# entries, the top-level dataset and their epochs stay as the first call wrote them.
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/alone" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl >/dev/null
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --train "$tmp/val" --val "$tmp/val" \
  --out "$tmp/again" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl --epochs 2 >/dev/null
/usr/bin/python3 - "$src/scripts/nn" "$tmp/models" "$tmp/alone" "$tmp/again/manifest.json" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
_, a = G.read_weights(f"{sys.argv[2]}/tl.gnw")
_, b = G.read_weights(f"{sys.argv[3]}/tl.gnw")
assert a.keys() == b.keys() and all((a[k] == b[k]).all() for k in a), "tl alone gave other weights than tl beside the others"
m = json.load(open(sys.argv[4]))
n = m["networks"]
assert n["tl"]["dataset"]["train"]["trajectories"] == 6 and n["tl"]["dataset"]["train"]["seeds"] == [11, 12], n["tl"]["dataset"]
assert n["cf"]["dataset"]["train"]["trajectories"] == 4, n["cf"]["dataset"]
assert m["dataset"]["train"]["trajectories"] == 4, m["dataset"]
assert m["training"]["epochs"]["tl"] == 2 and "cf" in m["training"]["epochs"], m["training"]["epochs"]
print("per-network datasets recorded; tl alone equals tl beside the others")
PY
# --member 2: a further member of tl's ensemble, tl.2.gnw beside tl.gnw, its own manifest entry and
# fixture; the same weights as a plain run of its seed (the member number only names the files).
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/alone" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl --seed 5 --member 2 >/dev/null
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/seed5" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl --seed 5 >/dev/null
/usr/bin/python3 - "$src/scripts/nn" "$tmp/alone" "$tmp/seed5" <<'PY'
import json, os, sys
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
d, s5 = sys.argv[2], sys.argv[3]
for f in ("tl.2.gnw", "tl.2.fixture.gnw", "tl.2_loss.csv", "tl.2_loss.png"):
    assert os.path.getsize(f"{d}/{f}") > 0, f
h, a = G.read_weights(f"{d}/tl.2.gnw")
_, b = G.read_weights(f"{s5}/tl.gnw")
_, c = G.read_weights(f"{d}/tl.gnw")
assert h["network"] == "tl", h["network"]
assert all((a[k] == b[k]).all() for k in a), "member 2 differs from a plain run of its seed"
assert any((a[k] != c[k]).any() for k in a), "member 2 has the first member's weights"
n = json.load(open(f"{d}/manifest.json"))["networks"]
assert n["tl.2"]["seed"] == 7 and n["tl"]["seed"] == 2, (n["tl.2"], n["tl"])
print("tl.2 written beside tl, the weights of a plain run of seed 5")
PY
"$bin/bench_nn" --parity --dir "$tmp/alone" | grep -c "relative error" | grep -qx 2 || { echo "no parity check of tl.2"; exit 1; }
if /usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/bad" --member 0 2>"$tmp/member.err"; then echo "--member 0 accepted"; exit 1; fi
grep -q -- "--member: 0 is not a member number" "$tmp/member.err" || { cat "$tmp/member.err"; exit 1; }
# --checkpoints: every epoch's weights and validation loss; --keep NAME: the last epoch's weights kept,
# equal to that epoch's checkpoint (an epoch chosen by driving, reproduced by training that many epochs);
# select_checkpoint.py runs gtl (the committed networks, tl replaced by each checkpoint) on the demo area
# and names the one with the most successes.
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/ckmodels" --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl --epochs tl=3 --checkpoints "$tmp/ck" >/dev/null
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/keep" --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl --epochs tl=2 --keep tl >/dev/null
# Checks one network's --checkpoints folder against its loss CSV and a kept-last run of 2 epochs
# (train_behaviors.py --keep NAME, train_gln.py --keep-last): NAME CHECKPOINTS MODELS KEEP.
cat >"$tmp/check_checkpoints.py" <<'PY'
import csv, json, os, sys
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
name, ck, models, keep = sys.argv[2:]
assert sorted(f for f in os.listdir(ck) if f.endswith(".gnw")) == [f"{name}.e0{k}.gnw" for k in (1, 2, 3)], os.listdir(ck)
val = json.load(open(f"{ck}/{name}_val.json"))
rows = list(csv.DictReader(open(f"{models}/{name}_loss.csv")))
assert [int(k) for k in val] == [1, 2, 3], val
for r in rows:  # the GLN's entries also hold the validation accuracy
    v = val[r["epoch"]]
    loss = v["loss"] if isinstance(v, dict) else v
    assert abs(loss - float(r["val"])) < 1e-9, (val, rows)
    if isinstance(v, dict):
        assert abs(v["accuracy"] - float(r["val_acc"])) < 1e-9, (val, rows)
_, a = G.read_weights(f"{ck}/{name}.e02.gnw")
h, b = G.read_weights(f"{keep}/{name}.gnw")
assert a.keys() == b.keys() and all((a[k] == b[k]).all() for k in a), f"{name} kept after 2 epochs differs from checkpoint 2"
assert "kept" not in h["meta"], h["meta"]  # the manifest's only: NAME.gnw headers stay as before
_, c = G.read_weights(f"{ck}/{name}.e01.gnw")
assert any((a[k] != c[k]).any() for k in a), f"{name} checkpoints 1 and 2 are the same weights"
e = json.load(open(f"{keep}/manifest.json"))["networks"][name]
assert e["kept"] == "last" and e["best_epoch"] == 2, e
print(f"{name} checkpoints written; keeping the last of 2 epochs reproduces checkpoint 2")
PY
/usr/bin/python3 "$tmp/check_checkpoints.py" "$src/scripts/nn" tl "$tmp/ck" "$tmp/ckmodels" "$tmp/keep"
mkdir -p "$tmp/ck2" && cp "$tmp/ck/tl.e0"[12].gnw "$tmp/ck/tl_val.json" "$tmp/ck2/"
/usr/bin/python3 "$src/scripts/nn/select_checkpoint.py" --models "$src/models/compact" --checkpoints "$tmp/ck2" --network tl \
  --area demo --tasks random:2 --seed 3 --workers 2 --eval "$bin/gnbench-eval" --out "$tmp/select.json" | tee "$tmp/select.txt"
/usr/bin/python3 - "$tmp/select.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert [r["epoch"] for r in s["rows"]] == [1, 2] and all(r["episodes"] == 2 == r["areas"]["demo"]["episodes"] for r in s["rows"]), s
best = max(r["successes"] for r in s["rows"])
assert s["chosen"] in [r["epoch"] for r in s["rows"] if r["successes"] == best], s
PY
grep -q "^chosen: epoch" "$tmp/select.txt" || { echo "select_checkpoint.py named no epoch"; exit 1; }
for bad in "--network left" "--checkpoints $tmp/nowhere" "--area ,"; do
  if /usr/bin/python3 "$src/scripts/nn/select_checkpoint.py" --models "$src/models/compact" --checkpoints "$tmp/ck2" --network tl \
      --area demo $bad 2>"$tmp/bad.txt" >/dev/null; then echo "select_checkpoint.py $bad was accepted"; exit 1; fi
  grep -q -- "${bad%% *}" "$tmp/bad.txt" || { echo "select_checkpoint.py $bad: no error naming it"; cat "$tmp/bad.txt"; exit 1; }
done
# A network or an epochs entry that does not exist is refused by name before anything is written.
for bad in "--behaviors tl,left" "--epochs tl=2,tll=3" "--keep left"; do
  if /usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
      --out "$tmp/bad" $bad 2>"$tmp/bad.txt"; then echo "$bad was accepted"; exit 1; fi
  grep -q -- "${bad%% *}: unknown network" "$tmp/bad.txt" || { echo "$bad: no error naming it"; cat "$tmp/bad.txt"; exit 1; }
  [[ ! -e "$tmp/bad" ]] || { echo "$bad: wrote $tmp/bad"; exit 1; }
done
# train_gln.py --checkpoints: every epoch's GLN and its validation loss and accuracy; --keep-last keeps
# the last epoch (with --epochs K: checkpoint K), said in the manifest only.
gln_args=(--profile compact --train "$tmp/train" --val "$tmp/val" --maps "$src/maps/demo" --gnbench-maps "$bin/gnbench-maps"
  --epoch-samples 64 --val-samples 64 --threads 1 --no-table)
/usr/bin/python3 "$src/scripts/nn/train_gln.py" "${gln_args[@]}" --out "$tmp/glnck" --epochs 3 --checkpoints "$tmp/gck" >/dev/null
/usr/bin/python3 "$src/scripts/nn/train_gln.py" "${gln_args[@]}" --out "$tmp/glnkeep" --epochs 2 --keep-last >/dev/null
/usr/bin/python3 "$tmp/check_checkpoints.py" "$src/scripts/nn" gln "$tmp/gck" "$tmp/glnck" "$tmp/glnkeep"
# --average FIRST-LAST keeps the mean of those epochs' weights and batch-norm statistics, said in the
# manifest; a range outside the epochs, or beside --keep-last, is refused by name with nothing written.
/usr/bin/python3 "$src/scripts/nn/train_gln.py" "${gln_args[@]}" --out "$tmp/glnavg" --epochs 3 --average 2-3 \
  --checkpoints "$tmp/gcka" >/dev/null
# Checks that a network kept by --average 2-3 is the mean of its checkpoints 2 and 3: NAME CHECKPOINTS OUT.
cat >"$tmp/check_average.py" <<'PY'
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
name, ck, out = sys.argv[2:]
_, a = G.read_weights(f"{ck}/{name}.e02.gnw")
_, b = G.read_weights(f"{ck}/{name}.e03.gnw")
h, m = G.read_weights(f"{out}/{name}.gnw")
assert a.keys() == m.keys(), (a.keys(), m.keys())
for k in m:
    want = ((a[k].astype(np.float64) + b[k]) / 2).astype(np.float32)
    assert np.array_equal(m[k], want), f"{k}: the kept {name} is not the mean of epochs 2 and 3"
assert any((a[k] != b[k]).any() for k in a) and any((m[k] != a[k]).any() for k in a), "nothing was averaged"
e = json.load(open(f"{out}/manifest.json"))["networks"][name]
assert e["kept"] == "average of epochs 2-3" and e["averaged_epochs"] == [2, 3] and e["best_epoch"] is None, e
assert "kept" not in h["meta"] and h["meta"]["averaged_epochs"] == [2, 3], h["meta"]
print(f"{name} --average 2-3 keeps the mean of checkpoints 2 and 3")
PY
/usr/bin/python3 "$tmp/check_average.py" "$src/scripts/nn" gln "$tmp/gcka" "$tmp/glnavg"
# train_behaviors.py --average NAME=FIRST-LAST: the same mean for a behaviour network; a range outside
# its epochs, a network that does not exist, or --keep of the same network is refused by name.
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
  --out "$tmp/tlavg" --epoch-samples 64 --val-samples 64 --threads 1 --behaviors tl --epochs tl=3 --average tl=2-3 \
  --checkpoints "$tmp/tlcka" >/dev/null
/usr/bin/python3 "$tmp/check_average.py" "$src/scripts/nn" tl "$tmp/tlcka" "$tmp/tlavg"
for bad in "--average tl=2-4" "--average tl=3-2" "--average tl=two" "--average left=1-2" "--average tl=1-2 --keep tl"; do
  if /usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --val "$tmp/val" \
      --out "$tmp/bad" --behaviors tl --epochs tl=3 $bad 2>"$tmp/bad.txt"; then echo "$bad was accepted"; exit 1; fi
  grep -q -- "--average" "$tmp/bad.txt" || { echo "$bad: no error naming --average"; cat "$tmp/bad.txt"; exit 1; }
  [[ ! -e "$tmp/bad" ]] || { echo "$bad: wrote $tmp/bad"; exit 1; }
done
# train_gln.py --mirror: a mirrored sample is its stack flipped left-right and its crop's tl and tr
# edges swapped, the rest of the crop and the true edge as they were; the run says so in its manifest.
/usr/bin/python3 "$src/scripts/nn/train_gln.py" "${gln_args[@]}" --out "$tmp/glnmirror" --epochs 1 --mirror >/dev/null
/usr/bin/python3 - "$src/scripts/nn" "$tmp/train" "$src/maps/demo/demo.yaml" "$bin/gnbench-maps" "$tmp/glnmirror" <<'PY'
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
import gln_data as T  # the GLN's samples and measures
_, trajs = G.load_dataset(sys.argv[2])
cfg = G.PROFILES["compact"]
data = T.Data(trajs, cfg, {"demo": G.Topo.load(sys.argv[4], sys.argv[3])})
tl, tr = G.BEHAVIOR_ENUM.index("BEHAVIOR_TL"), G.BEHAVIOR_ENUM.index("BEHAVIOR_TR")
# Items whose crops hold both turns, so that the swap shows.
centre = lambda it: data.centres("demo", int(trajs[it[0]]["edge"][it[1]]))[0]  # noqa: E731
items = [it for it in data.items if {tl, tr} <= set(data.topos["demo"].crop(centre(it))["edge_kind"].tolist())][:2]
assert len(items) == 2, "no frames whose crop holds both a tl and a tr edge"
centres = [centre(it) for it in items]
plain = data.batch(items, centres)
mirr = data.batch(items, centres, [True, False])
n0 = plain[8][0]  # graph 0's edges come first
assert np.array_equal(mirr[0][0].numpy(), plain[0][0].numpy()[:, :, ::-1]), "the mirrored stack is not flipped"
assert np.array_equal(mirr[0][1].numpy(), plain[0][1].numpy()), "the unmirrored item changed"
ek0, ekm = plain[2][:n0].numpy(), mirr[2][:n0].numpy()
want = np.where(ek0 == tl, tr, np.where(ek0 == tr, tl, ek0))
assert np.array_equal(ekm, want) and (ekm != ek0).any(), (ek0, ekm)
assert np.array_equal(mirr[2][n0:].numpy(), plain[2][n0:].numpy()), "the unmirrored item's edges changed"
for k in (1, 3, 4, 5, 6, 7):
    assert np.array_equal(mirr[k].numpy(), plain[k].numpy()), f"batch field {k} changed by mirroring"
assert json.load(open(sys.argv[5] + "/manifest.json"))["networks"]["gln"]["mirror"] is True
print("train_gln.py --mirror: stacks flipped, tl and tr swapped, crops and targets kept")
PY
# Reproducible on two threads too: two runs, the same weights (without deterministic algorithms the
# GN blocks' index_add_ makes three such runs end at three different training losses).
for run in 1 2; do
  /usr/bin/python3 "$src/scripts/nn/train_gln.py" "${gln_args[@]}" --threads 2 --epoch-samples 640 --out "$tmp/glnrep$run" \
    --epochs 1 >/dev/null
done
/usr/bin/python3 - "$src/scripts/nn" "$tmp/glnrep1/gln.gnw" "$tmp/glnrep2/gln.gnw" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
_, a = G.read_weights(sys.argv[2])
_, b = G.read_weights(sys.argv[3])
assert a.keys() == b.keys() and all((a[k] == b[k]).all() for k in a), "two runs of train_gln.py --threads 2 differ"
print("train_gln.py on two threads: two runs, the same weights")
PY
# --member 2: a further member of the GLN ensemble, gln.2.gnw beside gln.gnw (left as it was), the
# same weights as a plain run of its seed, its manifest entry with the seed and the ensemble's Table
# II; the ensemble's scores are the log of the members' mean softmax; --member 3 without gln.2.gnw
# is refused naming it.
mkdir -p "$tmp/glnens"
cp "$tmp/models/gln.gnw" "$tmp/models/gln.fixture.gnw" "$tmp/models/manifest.json" "$tmp/glnens/"
member_args=(--profile compact --train "$tmp/train" --val "$tmp/val" --maps "$src/maps/demo" --gnbench-maps "$bin/gnbench-maps"
  --epochs 1 --max-steps 3 --val-samples 64 --threads 1 --seed 5)
/usr/bin/python3 "$src/scripts/nn/train_gln.py" "${member_args[@]}" --out "$tmp/glnens" --member 2 >/dev/null
/usr/bin/python3 "$src/scripts/nn/train_gln.py" "${member_args[@]}" --out "$tmp/glnseed5" --no-table >/dev/null
/usr/bin/python3 - "$src/scripts/nn" "$tmp" "$src/maps/demo/demo.yaml" "$bin/gnbench-maps" <<'PY'
import json, sys
import numpy as np
import torch
sys.path.insert(0, sys.argv[1])
import gnbench_nn as G
import gln_data as T  # the GLN's samples and measures
tmp = sys.argv[2]
same = lambda a, b: a.keys() == b.keys() and all((a[k] == b[k]).all() for k in a)  # noqa: E731
first, member, plain = (G.read_weights(f"{tmp}/{p}")[1] for p in ("models/gln.gnw", "glnens/gln.2.gnw", "glnseed5/gln.gnw"))
assert same(member, plain), "gln.2.gnw differs from a plain run of its seed"
assert not same(member, first), "gln.2.gnw has the first member's weights"
assert same(G.read_weights(f"{tmp}/glnens/gln.gnw")[1], first), "--member 2 changed gln.gnw"
e = json.load(open(f"{tmp}/glnens/manifest.json"))["networks"]
assert e["gln.2"]["seed"] == 5 and e["gln"]["seed"] == 0, (e["gln.2"]["seed"], e["gln"]["seed"])
ens = e["gln.2"]["ensemble"]
assert ens["members"] == 2, ens
assert e["gln.2"]["accuracy"]["sequential"]["train"] is None, e["gln.2"]["accuracy"]
assert ens["sequential"]["val"]["frames"] == e["gln.2"]["accuracy"]["sequential"]["val"]["frames"] > 0, ens
assert ens["sequential"]["train"]["frames"] == e["gln"]["accuracy"]["sequential"]["train"]["frames"] > 0, ens
for split in ("train", "val"):
    for k in ("sampled_centre", "first_member_sampled_centre"):
        assert 0 <= ens[k][split]["accuracy"] <= 1, ens
for f in ("gln.2.fixture.gnw", "gln.2_loss.csv", "gln.2_loss.png", "gln.2_accuracy.json"):
    open(f"{tmp}/glnens/{f}", "rb").close()
# graph_scores of two members: the log of the mean of their softmaxes, per graph.
models = [T.load_gln(f"{tmp}/glnens/{p}", "compact") for p in ("gln.gnw", "gln.2.gnw")]
topo = G.Topo.load(sys.argv[4], sys.argv[3])
crop = topo.crop(int(topo.src[0]))
g = torch.Generator().manual_seed(7)
cfg = G.PROFILES["compact"]
stack = torch.rand((2, cfg["stack"], cfg["height"], cfg["width"]), generator=g)
t = lambda a: torch.from_numpy(np.concatenate([a, a]))  # noqa: E731
n, m = len(crop["node_kind"]), len(crop["edge_kind"])
batch = (stack, t(crop["node_kind"]), t(crop["edge_kind"]), torch.from_numpy(np.concatenate([crop["senders"], crop["senders"] + n])),
         torch.from_numpy(np.concatenate([crop["receivers"], crop["receivers"] + n])),
         torch.tensor([0] * n + [1] * n), torch.tensor([0] * m + [1] * m))
with torch.no_grad():
    scores = T.graph_scores(models, *batch, [m, m])
    want = sum(torch.softmax(T.per_graph(x.forward_batch(*batch), [m, m]), 1) for x in models) / 2
assert torch.allclose(scores.exp(), want, atol=1e-6), (scores.exp(), want)
print("train_gln.py --member 2: a plain run's weights, gln.gnw kept, the ensemble's Table II and mean softmax")
PY
"$bin/bench_nn" --parity --dir "$tmp/glnens" | tee "$tmp/glnparity.txt"
grep -q "glnens gln.2: relative error" "$tmp/glnparity.txt" || { echo "bench_nn --parity left out gln.2.gnw"; exit 1; }
if /usr/bin/python3 "$src/scripts/nn/train_gln.py" "${member_args[@]}" --out "$tmp/glnseed5" --member 3 2>"$tmp/member.err"; then
  echo "train_gln.py --member 3 without gln.2.gnw was accepted"; exit 1
fi
grep -q -- "--member 3: $tmp/glnseed5/gln.2.gnw is missing" "$tmp/member.err" || { cat "$tmp/member.err"; exit 1; }
for bad in "--average 3-2" "--average 2-4" "--average two" "--average 1-2 --keep-last"; do
  if /usr/bin/python3 "$src/scripts/nn/train_gln.py" "${gln_args[@]}" --out "$tmp/badavg" --epochs 3 $bad 2>"$tmp/bad.txt"; then
    echo "train_gln.py $bad was accepted"; exit 1
  fi
  grep -q -- "--average" "$tmp/bad.txt" || { echo "train_gln.py $bad: no error naming --average"; cat "$tmp/bad.txt"; exit 1; }
  [[ ! -e "$tmp/badavg" ]] || { echo "train_gln.py $bad: wrote $tmp/badavg"; exit 1; }
done
# Procedural floors as training data, as a real area is (scripts/train --floors): a floor's
# dataset, behaviours and the GLN on it beside the demo area's, and the C++ loader matches.
"$bin/gnbench-make-floor" --seeds 3-4 --tasks 1 --out "$tmp/floors" >/dev/null
"$bin/gnbench-dataset" --maps "$tmp/floors" --areas floor_3,floor_4 --trajectories 4 --seed 13 --starts room \
  --out "$tmp/floor_train" --workers 2 >/dev/null
grep -q '"area": "floor_4"' "$tmp/floor_train/manifest.json" || { echo "no floor_4 trajectory"; exit 1; }
/usr/bin/python3 "$src/scripts/nn/train_behaviors.py" --profile compact --train "$tmp/train" --train "$tmp/floor_train" \
  --val "$tmp/val" --out "$tmp/floormodels" --max-steps 3 --epoch-samples 64 --val-samples 64 --threads 1 \
  --behaviors cf,fd --mirror >/dev/null
/usr/bin/python3 "$src/scripts/nn/train_gln.py" --profile compact --train "$tmp/train" --train "$tmp/floor_train" \
  --val "$tmp/val" --out "$tmp/floormodels" --maps "$src/maps/demo" --maps "$tmp/floors" \
  --gnbench-maps "$bin/gnbench-maps" --epochs 1 --max-steps 3 --val-samples 64 --threads 1 >/dev/null
/usr/bin/python3 - "$tmp/floormodels/manifest.json" <<'PY'
import json, sys
n = json.load(open(sys.argv[1]))["networks"]
for k in ("cf", "fd"):
    areas = n[k]["dataset"]["train"]["areas"]
    assert "floor_3" in areas and "floor_4" in areas and "demo" in areas, (k, areas)
t = n["gln"]["training"]
assert t["train_seeds"] == [11, 13] and t["train_trajectories"] == 8, t
PY
"$bin/bench_nn" --parity --dir "$tmp/floormodels" | tee "$tmp/floorparity.txt"
[[ $(grep -c "relative error" "$tmp/floorparity.txt") -ge 3 ]] || { echo "no parity check of the floor-trained networks"; exit 1; }
echo "training smoke test: ok"
