#!/usr/bin/python3
"""Chooses one behaviour network's epoch by driving: every checkpoint gtl runs on the same selection tasks.

The validation loss (MSE on the expert's own states of area_3) ranks checkpoints poorly: the
networks drive from their own states. So train_behaviors.py --checkpoints DIR exports every
epoch's weights (DIR/NAME.eNN.gnw), and this runs gnbench-eval with each of them in place of
NAME.gnw of --models (the other networks as they are) on the selection tasks (random tasks of the
validation area, never the authors' tasks), prints a table (epoch, validation loss, success rate,
plan completion, NAME's success per attempt) and names the epoch with the most successes (ties:
the lower validation loss). Retrain that many epochs with train_behaviors.py --keep NAME to get
its weights reproducibly.

  select_checkpoint.py --models models/compact --checkpoints build/ck_tr --network tr \
      --maps ../shared/graphnav-maps [--area area_3] [--tasks random:400] [--seed 97] [--out FILE.json]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gnbench_nn as G  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def fail(msg):
    print(f"select_checkpoint.py: {msg}", file=sys.stderr)
    sys.exit(2)


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", required=True, help="a folder of weights (every network gtl needs)")
    ap.add_argument("--checkpoints", required=True, help="train_behaviors.py --checkpoints DIR")
    ap.add_argument(
        "--network", required=True, help="one of the behaviour networks: " + ",".join(G.BEHAVIORS)
    )
    ap.add_argument(
        "--maps", default="", help="the folder of the areas' maps (the demo area is always there)"
    )
    ap.add_argument(
        "--area",
        default="area_3",
        help="the validation area, or AREA,AREA,...: successes summed over them",
    )
    ap.add_argument("--tasks", default="random:400")
    ap.add_argument(
        "--starts", default="room", help="gnbench-eval --random-starts (with random:N tasks)"
    )
    ap.add_argument("--seed", type=int, default=97, help="of the tasks and the episodes")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--eval", default=os.path.join(ROOT, "build", "gnbench-eval"))
    ap.add_argument("--out", default="", help="also write the table as JSON here")
    return ap.parse_args()


def checkpoints(args):
    """The network's checkpoints (epoch, file) and their validation losses, or a clear error."""
    if args.network not in G.BEHAVIORS:
        fail(f"--network: unknown network '{args.network}' (the networks: {','.join(G.BEHAVIORS)})")
    if not [a for a in args.area.split(",") if a]:
        fail("--area: no area given")
    if not os.path.isfile(os.path.join(args.models, f"{args.network}.gnw")):
        fail(f"--models: {args.models} has no {args.network}.gnw")
    pat = re.compile(rf"^{re.escape(args.network)}\.e(\d+)\.gnw$")
    try:
        found = sorted(
            (int(m.group(1)), f) for f in os.listdir(args.checkpoints) if (m := pat.match(f))
        )
    except OSError as e:
        fail(f"--checkpoints: {e}")
    if not found:
        fail(
            f"--checkpoints: {args.checkpoints} has no {args.network}.eNN.gnw (train_behaviors.py --checkpoints)"
        )
    val_of = {}
    val_path = os.path.join(args.checkpoints, f"{args.network}_val.json")
    if os.path.exists(val_path):
        with open(val_path) as f:
            val_of = {int(k): v for k, v in json.load(f).items()}
    return found, val_of


def drive(args, models, tmp, epoch, f, val):
    """gtl with checkpoint f on each area: the row of the table."""
    row = {
        "epoch": epoch,
        "val": val,
        "successes": 0,
        "episodes": 0,
        "plan_steps": 0.0,
        "behavior_successes": 0,
        "behavior_attempts": 0,
        "areas": {},
    }
    for area in (a for a in args.area.split(",") if a):
        out = os.path.join(tmp, f"e{epoch:02d}-{area}")
        cmd = [
            args.eval,
            "--area",
            area,
            "--agent",
            "gtl",
            "--tasks",
            args.tasks,
            "--seed",
            str(args.seed),
            "--out",
            out,
            "--workers",
            str(args.workers),
            "--no-pictures",
        ]
        if args.maps:
            cmd += ["--maps", args.maps]
        if args.tasks.startswith("random:"):
            cmd += ["--random-starts", args.starts]
        r = subprocess.run(
            cmd, env=dict(os.environ, GNBENCH_MODELS=models), capture_output=True, text=True
        )
        if r.returncode != 0:
            fail(f"{f} on {area}: gnbench-eval failed ({r.returncode}): {r.stderr.strip()[-500:]}")
        with open(os.path.join(out, "report.json")) as fp:
            rep = json.load(fp)
        s, b = rep["summary"], rep["per_behavior"].get(args.network, {})
        row["areas"][area] = {
            "successes": s["successes"],
            "episodes": s["episodes"],
            "plan_completion": s["plan_completion"],
        }
        row["successes"] += s["successes"]
        row["episodes"] += s["episodes"]
        row["plan_steps"] += s["plan_completion"] * s["episodes"]
        row["behavior_successes"] += b.get("successes", 0)
        row["behavior_attempts"] += b.get("attempts", 0)
    row["success_rate"] = row["successes"] / row["episodes"]
    row["plan_completion"] = row.pop("plan_steps") / row["episodes"]
    row["behavior_rate"] = (
        row["behavior_successes"] / row["behavior_attempts"] if row["behavior_attempts"] else None
    )
    return row


def main():
    args = parse_args()
    found, val_of = checkpoints(args)
    rows = []
    print(
        f"{args.network}: {len(found)} checkpoints, gtl on {args.area} {args.tasks} ({args.starts} starts, seed {args.seed})",
        flush=True,
    )
    print("| epoch | val MSE | SR | PC | successes | " + args.network + " per attempt |")
    print("| --- | --- | --- | --- | --- | --- |", flush=True)
    with tempfile.TemporaryDirectory(prefix="gnbench-select-") as tmp:
        models = os.path.join(tmp, "models")
        os.makedirs(models)
        for f in os.listdir(args.models):
            if f != f"{args.network}.gnw":
                os.symlink(os.path.abspath(os.path.join(args.models, f)), os.path.join(models, f))
        for epoch, f in found:
            link = os.path.join(models, f"{args.network}.gnw")
            if os.path.lexists(link):
                os.remove(link)
            os.symlink(os.path.abspath(os.path.join(args.checkpoints, f)), link)
            row = drive(args, models, tmp, epoch, f, val_of.get(epoch))
            rows.append(row)
            val = "-" if row["val"] is None else f"{row['val']:.4f}"
            br = (
                "-"
                if row["behavior_rate"] is None
                else f"{100 * row['behavior_rate']:.1f} ({row['behavior_attempts']})"
            )
            print(
                f"| {epoch} | {val} | {100 * row['success_rate']:.1f} | {100 * row['plan_completion']:.1f} | "
                f"{row['successes']} / {row['episodes']} | {br} |",
                flush=True,
            )
    best = max(rows, key=lambda r: (r["successes"], -(r["val"] if r["val"] is not None else 0.0)))
    print(
        f"chosen: epoch {best['epoch']} ({best['successes']} of {best['episodes']}); "
        f"train_behaviors.py --behaviors {args.network} --epochs {args.network}={best['epoch']} --keep {args.network}"
    )
    if args.out:
        with open(args.out, "w") as fp:
            json.dump(
                {
                    "network": args.network,
                    "area": args.area,
                    "tasks": args.tasks,
                    "starts": args.starts,
                    "seed": args.seed,
                    "rows": rows,
                    "chosen": best["epoch"],
                },
                fp,
                indent=1,
            )
            fp.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
