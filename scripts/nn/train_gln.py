#!/usr/bin/python3
"""Trains the graph localisation network (the paper's Sec. V-B, V-C) on gnbench-dataset folders.

Each sample is a frame with an annotated edge: the stack of the most recent depth frames, and the
subgraph cropped around a centre drawn uniformly from the nodes at most 2 edges (either way) from
the true edge's source whose crop (3 ahead, 2 behind) holds the true edge (the paper's "nearby
centre, resampled until the true edge is inside"); softmax cross-entropy over the subgraph's
edges. Adam, lr 1e-4, batch 32, a fixed number of epochs, validation (area 3) after each, best
checkpoint kept. Then Table II: localisation accuracy on the training and validation folders,
(a) per frame with a sampled centre as in training, and (b) as the agents run it: each
trajectory from its first node, the centre of every later frame being the source node of the
previous prediction. Writes gln.gnw, gln.fixture.gnw, gln_loss.csv/png, gln_accuracy.json and
the manifest entry. --member K (K >= 2) writes gln.K.gnw and the rest under gln.K: a further
member of the GLN ensemble (the agents take the mean of its members' softmaxes), trained from
another --seed or by another recipe, with the ensemble's Table II (members 1 to K) in its
manifest entry.
"""
import argparse
import csv
import datetime
import json
import os
import sys
import time
from types import SimpleNamespace

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gnbench_nn as G  # noqa: E402
import nn_training as T  # noqa: E402
from gln_data import (  # noqa: E402
    Data,
    evaluate,
    find_yaml,
    load_gln,
    loss_and_hits,
    sequential_accuracy,
)


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    T.add_training_args(ap)
    ap.add_argument(
        "--maps", required=True, action="append", help="folder with AREA.yaml bundles (repeatable)"
    )
    ap.add_argument(
        "--gnbench-maps", required=True, help="the gnbench-maps binary (reads the topological maps)"
    )
    ap.add_argument("--epochs", type=int, default=60)
    ap.add_argument("--epoch-samples", type=int, default=12000)
    ap.add_argument("--val-samples", type=int, default=3000)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument(
        "--no-table", action="store_true", help="skip the sequential accuracy (smoke tests)"
    )
    ap.add_argument(
        "--mirror",
        action="store_true",
        help="train on each sample left-right mirrored with probability 1/2 (its stack flipped, tl and tr "
        "edges swapped); drawn from a generator of its own, so the samples and centres are those of a "
        "run without it",
    )
    ap.add_argument(
        "--checkpoints",
        default="",
        help="also export every epoch's weights to DIR/gln.eNN.gnw and the validation figures to DIR/gln_val.json "
        "(for choosing an epoch by driving)",
    )
    ap.add_argument(
        "--keep-last",
        action="store_true",
        help="keep the last epoch instead of the one with the lowest validation loss (with --epochs K: "
        "checkpoint K, an epoch chosen by driving)",
    )
    ap.add_argument(
        "--member",
        type=int,
        default=1,
        help="K >= 2: write the network as member K of the GLN ensemble (gln.K.gnw, gln.K.fixture.gnw, "
        "gln.K_loss.csv/png, gln.K_accuracy.json, the manifest's entry gln.K), trained from another "
        "--seed or by another recipe; --out must hold members 1 to K-1, and the ensemble's Table II goes into "
        "the entry as well",
    )
    ap.add_argument(
        "--average",
        default="",
        help="FIRST-LAST: keep the mean of the weights (and batch-norm statistics) of epochs FIRST to LAST "
        "instead of one epoch (stochastic weight averaging)",
    )
    return ap, ap.parse_args()


def check_member(ap, args):
    """The file stem, the earlier members a further one needs in --out (the ensemble's Table II is
    measured), and --average."""
    if args.member < 1:
        ap.error(
            f"--member: {args.member} is not a member number (1 for gln.gnw, K >= 2 for gln.K.gnw)"
        )
    stem = "gln" if args.member == 1 else f"gln.{args.member}"
    earlier = [
        os.path.join(args.out, "gln.gnw" if k == 1 else f"gln.{k}.gnw")
        for k in range(1, args.member)
    ]
    for p in earlier:
        if not os.path.exists(p):
            ap.error(
                f"--member {args.member}: {p} is missing (member {args.member} joins the members before it)"
            )
    average = (
        T.parse_average(args.average, args.epochs, "train_gln: --average", "--epochs")
        if args.average
        else None
    )
    if average and args.keep_last:
        raise SystemExit(
            "train_gln: --average and --keep-last each choose the weights kept; give one"
        )
    return stem, earlier, average


def load_data(run):
    """The datasets, the areas' topological maps (checked against the datasets' nodes) and the
    samples."""
    args = run.args
    run.manifests, run.train_trajs = T.load_datasets(args.train)
    run.val_manifest, run.val_trajs = G.load_dataset(args.val)
    run.areas = sorted({t["area"] for t in run.train_trajs + run.val_trajs})
    run.topos = {a: G.Topo.load(args.gnbench_maps, find_yaml(args.maps, a)) for a in run.areas}
    for m in run.manifests + [run.val_manifest]:
        for a, info in m["areas"].items():
            if info["nodes"] != run.topos[a].names:
                raise SystemExit(
                    f"train_gln: {a}: the dataset's nodes differ from the map's (regenerate the dataset)"
                )
    run.train, run.val = Data(run.train_trajs, run.cfg, run.topos), Data(
        run.val_trajs, run.cfg, run.topos
    )


def pick(rng, d, items):
    """A centre for each (trajectory, frame), drawn among those whose crop holds its edge."""
    return [
        d.centres(d.trajs[i]["area"], int(d.trajs[i]["edge"][t]))[
            rng.integers(len(d.centres(d.trajs[i]["area"], int(d.trajs[i]["edge"][t]))))
        ]
        for i, t in items
    ]


def train_epochs(run, model, va_items, va_centres):
    """The epochs: each one's losses and accuracies in rows, the weights offered to the best
    checkpoint (or kept last) and to the average."""
    args, train, cfg, average = run.args, run.train, run.cfg, run.average
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)
    rows, best, steps, averaged = [], T.BestCheckpoint(), 0, T.WeightAverage()
    t0 = time.time()
    for epoch in range(1, args.epochs + 1):
        order = run.rng.permutation(len(train.items))[: max(args.batch, args.epoch_samples)]
        tot, hits, n = 0.0, 0, 0
        for k in range(0, len(order), args.batch):
            items = [train.items[j] for j in order[k : k + args.batch]]
            loss, h = loss_and_hits(
                model,
                train,
                items,
                pick(run.rng, train, items),
                run.mirror_rng.random(len(items)) < 0.5 if args.mirror else None,
            )
            opt.zero_grad()
            loss.backward()
            opt.step()
            tot += float(loss) * len(items)
            hits += h
            n += len(items)
            steps += 1
            if args.max_steps and steps >= args.max_steps:
                break
        v, vacc = evaluate([model], run.val, va_items, va_centres)
        rows.append(
            {
                "epoch": epoch,
                "train": tot / n,
                "train_acc": hits / n,
                "val": v,
                "val_acc": vacc,
                "seconds": round(time.time() - t0, 1),
            }
        )
        print(
            f"gln epoch {epoch}: train {rows[-1]['train']:.4f} ({hits / n:.3f}) val {v:.4f} ({vacc:.3f}) "
            f"({rows[-1]['seconds']} s)",
            flush=True,
        )
        if args.keep_last:
            best.keep(model, v, epoch)
        else:
            best.offer(model, v, epoch)
        if average and average[0] <= epoch <= average[1]:
            averaged.add(model)
        if args.checkpoints:
            os.makedirs(args.checkpoints, exist_ok=True)
            model.eval()
            G.write_weights(
                os.path.join(args.checkpoints, f"gln.e{epoch:02d}.gnw"),
                "gln",
                "gln",
                args.profile,
                G.state_tensors(model),
                {"epoch": epoch, "val_loss": v, "val_acc": vacc},
                dict(cfg, **G.GLN_SIZES[args.profile]),
            )
            model.train()
            with open(os.path.join(args.checkpoints, "gln_val.json"), "w") as f:
                json.dump(
                    {r["epoch"]: {"loss": r["val"], "accuracy": r["val_acc"]} for r in rows},
                    f,
                    indent=1,
                )
        if args.max_steps and steps >= args.max_steps:
            break
    return rows, best, averaged, v, vacc


def table_ii(run, model, va_items, va_centres, val_acc):
    """Table II of the network (and, for a further member, of the ensemble it joins)."""
    args, train, val = run.args, run.train, run.val
    tr_items = [
        train.items[k]
        for k in np.random.default_rng(args.seed + 1).permutation(len(train.items))[
            : args.val_samples
        ]
    ]
    tr_centres = pick(run.rng, train, tr_items)
    _, tr_acc = evaluate([model], train, tr_items, tr_centres)
    table = {
        "sampled_centre": {
            "train": {"frames": len(tr_items), "accuracy": tr_acc},
            "val": {"frames": len(va_items), "accuracy": val_acc},
        },
        "sequential": {
            # A further member's own pass over every training frame (minutes) is left out:
            # the ensemble's, which the agents run, is measured below.
            "train": sequential_accuracy([model], train) if args.member == 1 else None,
            "val": sequential_accuracy([model], val),
        },
    }
    print(f"{run.stem} Table II:", json.dumps(table), flush=True)
    if args.member == 1:
        return table, None
    # The agents localise with the ensemble (the mean of its members' softmaxes): its Table II,
    # and the first member's sampled-centre accuracy, on this run's samples.
    model.eval()
    models = [load_gln(p, args.profile) for p in run.earlier] + [model]
    _, e_tr = evaluate(models, train, tr_items, tr_centres)
    _, e_va = evaluate(models, val, va_items, va_centres)
    _, f_tr = evaluate(models[:1], train, tr_items, tr_centres)
    _, f_va = evaluate(models[:1], val, va_items, va_centres)
    ensemble = {
        "members": len(models),
        "sampled_centre": {
            "train": {"frames": len(tr_items), "accuracy": e_tr},
            "val": {"frames": len(va_items), "accuracy": e_va},
        },
        "sequential": {
            "train": sequential_accuracy(models, train),
            "val": sequential_accuracy(models, val),
        },
        "first_member_sampled_centre": {
            "train": {"frames": len(tr_items), "accuracy": f_tr},
            "val": {"frames": len(va_items), "accuracy": f_va},
        },
    }
    print(f"gln ensemble of {len(models)} Table II:", json.dumps(ensemble), flush=True)
    return table, ensemble


def write_fixture(run, model):
    """A fixed input on a real crop for the C++ parity test."""
    cfg = run.cfg
    g = torch.Generator().manual_seed(4321)
    topo = run.topos[run.areas[0]]
    crop = topo.crop(int(topo.src[0]))
    stack = torch.rand((1, cfg["stack"], cfg["height"], cfg["width"]), generator=g)
    t = lambda a: torch.from_numpy(a)  # noqa: E731
    with torch.no_grad():
        logits = model(
            stack,
            t(crop["node_kind"]),
            t(crop["edge_kind"]),
            t(crop["senders"]),
            t(crop["receivers"]),
        )
    G.write_weights(
        os.path.join(run.args.out, run.stem + ".fixture.gnw"),
        "gln",
        "fixture",
        run.args.profile,
        [
            ("stack", stack),
            ("node_kind", t(crop["node_kind"]).float()),
            ("edge_kind", t(crop["edge_kind"]).float()),
            ("senders", t(crop["senders"]).float()),
            ("receivers", t(crop["receivers"]).float()),
            ("logits", logits),
        ],
    )


def write_outputs(run, model, meta, rows, table):
    """gln.gnw, its fixture, the loss curves, Table II and the manifest entry."""
    args, stem, average, cfg = run.args, run.stem, run.average, run.cfg
    model.eval()
    G.write_weights(
        os.path.join(args.out, stem + ".gnw"),
        "gln",
        "gln",
        args.profile,
        G.state_tensors(model),
        meta,
        dict(cfg, **G.GLN_SIZES[args.profile]),
    )
    write_fixture(run, model)
    with open(os.path.join(args.out, stem + "_loss.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    T.plot_curves(
        os.path.join(args.out, stem + "_loss.png"),
        rows,
        stem,
        [("train", "val", "cross-entropy"), ("train_acc", "val_acc", "edge accuracy")],
    )
    with open(os.path.join(args.out, stem + "_accuracy.json"), "w") as f:
        json.dump(table, f, indent=1, sort_keys=True)
        f.write("\n")
    # "kept" goes into the manifest only, so gln.gnw's header stays as before.
    kept = (
        {"kept": "last"}
        if args.keep_last
        else {"kept": f"average of epochs {average[0]}-{average[1]}"}
        if average
        else {}
    )
    T.update_manifest(
        os.path.join(args.out, "manifest.json"),
        stem,
        dict(
            meta,
            **kept,
            seed=args.seed,
            date=datetime.date.today().isoformat(),
            training={
                "optimizer": "Adam",
                "lr": args.lr,
                "batch": args.batch,
                "loss": "softmax cross-entropy over the subgraph's edges",
                "seed": args.seed,
                "threads": args.threads,
                "epoch_samples": args.epoch_samples,
                "epochs": args.epochs,
                "train_seeds": [m["seed"] for m in run.manifests],
                "train_trajectories": len(run.train_trajs),
                "val_seed": run.val_manifest["seed"],
                # gnbench-make-floor names its floors floor_SEED.
                "train_floors": len(
                    {a for m in run.manifests for a in m["areas"] if a.startswith("floor_")}
                ),
            },
        ),
    )


def main():
    ap, args = parse_args()
    stem, earlier, average = check_member(ap, args)
    torch.set_num_threads(args.threads)
    # index_add_ (the GN blocks' sums) is not reproducible across runs with more than one thread;
    # the deterministic algorithms are, so a rerun gives the same weights.
    torch.use_deterministic_algorithms(True)
    torch.manual_seed(args.seed)
    run = SimpleNamespace(
        args=args,
        stem=stem,
        earlier=earlier,
        average=average,
        cfg=G.PROFILES[args.profile],
        rng=np.random.default_rng(args.seed),
        mirror_rng=np.random.default_rng([args.seed, 2]),
    )
    os.makedirs(args.out, exist_ok=True)
    load_data(run)
    va_items = [
        run.val.items[k] for k in run.rng.permutation(len(run.val.items))[: args.val_samples]
    ]
    va_centres = pick(run.rng, run.val, va_items)
    model = G.GraphLocalizer(args.profile)
    print(
        f"gln: {len(run.train.items)} training frames, {len(va_items)} validation; areas {', '.join(run.areas)}",
        flush=True,
    )
    rows, best, averaged, v, vacc = train_epochs(run, model, va_items, va_centres)
    best.restore(model)
    if average:
        if averaged.count != average[1] - average[0] + 1:
            raise SystemExit(
                f"train_gln: --average {args.average}: training stopped after epoch {len(rows)}"
            )
        averaged.restore(model)
        v, vacc = evaluate([model], run.val, va_items, va_centres)
        print(
            f"{stem} average of epochs {average[0]}-{average[1]}: val {v:.4f} ({vacc:.3f})",
            flush=True,
        )
    table, ensemble = {}, None
    if not args.no_table:
        val_acc = vacc if average else rows[best.epoch - 1]["val_acc"]
        table, ensemble = table_ii(run, model, va_items, va_centres, val_acc)
    meta = {
        "epochs": len(rows),
        "best_epoch": None if average else best.epoch,
        "val_loss": v if average else best.loss,
        **({"averaged_epochs": list(average)} if average else {}),
        **({"mirror": True} if args.mirror else {}),
        **({"ensemble": ensemble} if ensemble else {}),
        "train_items": len(run.train.items),
        "val_items": len(va_items),
        "seconds": rows[-1]["seconds"],
        "accuracy": table,
    }
    write_outputs(run, model, meta, rows, table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
