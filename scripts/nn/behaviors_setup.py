"""train_behaviors.py's set-up: its arguments, the networks they name (with their epochs,
--keep, --average and --member checked), and what the manifest records of the run."""
import argparse
import datetime
import json
import os
from types import SimpleNamespace

import gnbench_nn as G
import nn_training as T

TURNING = (
    0.2  # rad/s: where a turn's label first turns harder than this, the expert has begun to turn
)


def parse_args(description):
    ap = argparse.ArgumentParser(description=description)
    T.add_training_args(ap)
    ap.add_argument("--behaviors", default="cf,fd,tl,tr,s")
    ap.add_argument("--minutes", type=float, default=0.0, help="a time limit per network (0: none)")
    ap.add_argument(
        "--epochs",
        default="cf=52,fd=578,tl=11,tr=13,s=115",
        help="epochs per network: N for all, or NAME=N,... (what makes a run reproducible)",
    )
    ap.add_argument("--epoch-samples", type=int, default=12000)
    ap.add_argument("--val-samples", type=int, default=3000)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument(
        "--labels",
        default="plan",
        choices=["plan", "heuristic"],
        help="which behaviour label picks a network's frames: the plan edge's (what GTL runs it on) "
        "or the annotation heuristics'",
    )
    ap.add_argument(
        "--sequences",
        default="windows",
        choices=["windows", "runs"],
        help="what the LSTM behaviours train on: 20-frame windows every 10 frames of a run, each from a "
        "zero state (the authors' samples), or each run whole from its start (as the agent runs them)",
    )
    ap.add_argument(
        "--burn-in",
        type=int,
        default=0,
        help="K: the LSTM behaviours run the K frames before each window without a loss first, as the "
        "agent primes a restarted LSTM with its last K frames (0 to the windows' seq_len, 20)",
    )
    ap.add_argument(
        "--lead-weight",
        type=float,
        default=1.0,
        help="W: in tl's and tr's training loss, the frames of a turn before the expert begins to turn "
        f"(|w| of its label <= {TURNING} rad/s so far) weigh W, the others 1 (validation: all 1)",
    )
    ap.add_argument(
        "--checkpoints",
        default="",
        help="also export every epoch's weights to DIR/NAME.eNN.gnw (for scripts/nn/select_checkpoint.py)",
    )
    ap.add_argument(
        "--keep",
        default="",
        help="NAME,... : keep these networks' last epoch instead of the one with the lowest validation loss "
        "(an epoch chosen by driving, scripts/nn/select_checkpoint.py)",
    )
    ap.add_argument(
        "--average",
        default="",
        help="NAME=FIRST-LAST,... : keep the mean of the weights (and batch-norm statistics) of these "
        "networks' epochs FIRST to LAST instead of one epoch (stochastic weight averaging)",
    )
    ap.add_argument(
        "--member",
        type=int,
        default=1,
        help="K >= 2: write each network as member K of its behaviour's ensemble (NAME.K.gnw, ...) "
        "instead of NAME.gnw; train it from another --seed",
    )
    ap.add_argument(
        "--mirror",
        action="store_true",
        help="also train on every frame mirrored left-right with w negated (tl and tr on each other's)",
    )
    ap.add_argument(
        "--share",
        action="append",
        default=[],
        help="DIR=F (repeatable, DIR one of the --train folders): each epoch draws a share F of its samples "
        "from DIR's (0 < F < 1), the others' in proportion to their numbers, instead of every sample "
        "alike",
    )
    return ap, ap.parse_args()


def check_networks(ap, args):
    """The networks, their epochs, --keep, --average and --member, refused with a clear error."""

    def refuse_unknown(flag, given):
        unknown = [n for n in given if n not in G.BEHAVIORS]
        if unknown:
            ap.error(
                f"{flag}: unknown network {', '.join(unknown)} (the networks: {','.join(G.BEHAVIORS)})"
            )

    names = args.behaviors.split(",")
    refuse_unknown("--behaviors", names)
    try:
        epochs_of = T.parse_epochs(args.epochs, G.BEHAVIORS)
    except ValueError:
        ap.error(f"--epochs: '{args.epochs}' is neither N nor NAME=N,...")
    refuse_unknown("--epochs", epochs_of)
    keep_last = [n for n in args.keep.split(",") if n]
    refuse_unknown("--keep", keep_last)
    average = {}
    for kv in (x for x in args.average.split(",") if x):
        if "=" not in kv:
            ap.error(f"--average: '{kv}' is not NAME=FIRST-LAST")
        name, spec = kv.split("=", 1)
        refuse_unknown("--average", [name])
        if name in keep_last:
            ap.error(f"--average and --keep each choose the weights of {name} kept; give one")
        average[name] = T.parse_average(
            spec,
            epochs_of.get(name, 1),
            f"train_behaviors: --average {name}:",
            f"the epochs of {name}",
        )
    if args.member < 1:
        ap.error(
            f"--member: {args.member} is not a member number (1 for NAME.gnw, K >= 2 for NAME.K.gnw)"
        )
    stem_of = {n: n if args.member == 1 else f"{n}.{args.member}" for n in G.BEHAVIORS}
    return SimpleNamespace(
        names=names, epochs_of=epochs_of, keep_last=keep_last, average=average, stem_of=stem_of
    )


def describe_datasets(train_manifests, train_trajs, val_manifest, val_trajs):
    """What the manifest records of the training and validation folders."""
    return {
        "train": {
            "seeds": [m["seed"] for m in train_manifests],
            "trajectories": len(train_trajs),
            "starts": [m.get("collection", {}).get("starts", "node") for m in train_manifests],
            "expert": [m.get("collection", {}).get("expert", "segments") for m in train_manifests],
            "frames": sum(m["frames"] for m in train_manifests),
            "areas": sorted(a for m in train_manifests for a in m["areas"]),
        },
        "val": {
            "seed": val_manifest["seed"],
            "trajectories": len(val_trajs),
            "starts": val_manifest.get("collection", {}).get("starts", "node"),
            "expert": val_manifest.get("collection", {}).get("expert", "segments"),
            "frames": val_manifest["frames"],
            "areas": sorted(val_manifest["areas"]),
        },
    }


def start_summary(args, cfg, dataset, manifest_path, nets):
    """The manifest to write: the run's, over the networks of a manifest already there. Each network
    records the folders it learned from (a later call may train some networks on more data); the
    top-level "dataset" is the one the networks without their own entry learned from."""
    summary = {
        "profile": args.profile,
        "config": cfg,
        "date": datetime.date.today().isoformat(),
        "dataset": dataset,
        "training": {
            "labels": args.labels,
            "optimizer": "Adam",
            "lr": args.lr,
            "batch": args.batch,
            "loss": "MSE on (v, w)",
            "seed": args.seed,
            "threads": args.threads,
            "epoch_samples": args.epoch_samples,
            "sequences": args.sequences,
            "mirror": args.mirror,
            "burn_in": args.burn_in,
        },
        "networks": {},
    }
    previous = None
    if os.path.exists(manifest_path):
        with open(manifest_path) as f:
            previous = json.load(f)
        summary["networks"] = previous.get("networks", {})
        summary["dataset"] = previous.get("dataset", dataset)
    summary["training"]["epochs"] = dict(
        previous.get("training", {}).get("epochs", {}) if previous else {},
        **{nets.stem_of[n]: nets.epochs_of[n] for n in nets.names if n in nets.epochs_of},
    )
    return summary
