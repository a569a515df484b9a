#!/usr/bin/python3
"""Trains the paper's two learned baselines (Sec. VI-B) on gnbench-dataset folders.

phasenet  per plan segment (the frames from reaching a plan node to reaching the next, see
          gnbench_nn.plan_runs), an LSTM over the frames with the segment's behaviour learns its
          progress (t - start + 1) / length; MSE on the sigmoid output. The switching threshold
          the agent uses (advance to the next plan behaviour once the phase reaches it) is the one
          of 0.50, 0.55, .., 0.95 whose first crossing lies closest to the segment's true end on
          the validation segments (a segment whose phase never reaches it counts as switching a
          whole segment late).
behavrnn  per trajectory, the plan's behaviour sequence is encoded by an LSTM whose final state
          starts an LSTM over the frames; softmax cross-entropy against the behaviour of the plan
          edge of each frame's annotated node (what Table III scores).

Adam, lr 1e-4, seeded, a fixed number of epochs, validation (area 3) after each, best checkpoint
kept. Writes NAME.gnw, NAME.fixture.gnw (a fixed input and PyTorch's output for the C++ parity
test), NAME_loss.csv/png and the manifest entry.
"""
import argparse
import csv
import datetime
import os
import sys
import time
from types import SimpleNamespace

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gnbench_nn as G  # noqa: E402
import nn_training as T  # noqa: E402


def frames(trajs, cfg):
    return [G.to_input(G.resize_nearest(tr["depth"], cfg["width"], cfg["height"])) for tr in trajs]


# ------------------------------------------------------------------ phasenet


def phase_items(trajs):
    return [
        (i, s, e, b)
        for i, tr in enumerate(trajs)
        for s, e, b in G.plan_runs(tr["node"], tr["plan_behavior"])
        if b >= 0
    ]


def phase_batch(x, items, cfg):
    L = max(e - s for _, s, e, _ in items)
    xb = np.zeros((len(items), L, 1, cfg["height"], cfg["width"]), np.float32)
    y = np.zeros((len(items), L), np.float32)
    m = np.zeros((len(items), L), np.float32)
    for k, (i, s, e, _) in enumerate(items):
        n = e - s
        xb[k, :n, 0] = x[i][s:e]
        y[k, :n] = np.arange(1, n + 1) / n
        m[k, :n] = 1
    return (
        torch.from_numpy(xb),
        torch.tensor([b for *_, b in items]),
        torch.from_numpy(y),
        torch.from_numpy(m),
    )


def phase_loss(model, x, items, cfg):
    xb, b, y, m = phase_batch(x, items, cfg)
    p = torch.sigmoid(model(xb, b))
    return (((p - y) ** 2) * m).sum() / m.sum(), p, m


def choose_threshold(model, x, items, cfg):
    model.eval()
    preds = []
    with torch.no_grad():
        for k in range(0, len(items), 32):
            _, p, m = phase_loss(model, x, items[k : k + 32], cfg)
            for j in range(p.shape[0]):
                preds.append(p[j, : int(m[j].sum())].numpy())
    model.train()
    best = None
    for thr in np.round(np.arange(0.5, 0.951, 0.05), 2):
        # A phase that never reaches the threshold would keep the agent in the behaviour past the
        # segment's end: counted as switching a whole segment late (frame 2n - 1).
        err = np.mean(
            [
                abs(
                    (np.nonzero(p >= thr)[0][0] if (p >= thr).any() else 2 * len(p) - 1)
                    - (len(p) - 1)
                )
                for p in preds
            ]
        )
        if best is None or err < best[1]:
            best = (float(thr), float(err))
    return best


# ------------------------------------------------------------------ behavrnn


def rnn_items(trajs):
    out = []
    for i, tr in enumerate(trajs):
        plan = [b for _, _, b in G.plan_runs(tr["node"], tr["plan_behavior"]) if b >= 0]
        if plan:
            out.append((i, plan))
    return out


def rnn_batch(x, trajs, items, cfg):
    T = max(len(trajs[i]["node"]) for i, _ in items)
    P = max(len(p) for _, p in items)
    xb = np.zeros((len(items), T, 1, cfg["height"], cfg["width"]), np.float32)
    y = np.full((len(items), T), -100, np.int64)
    plan = np.zeros((len(items), P), np.int64)
    for k, (i, p) in enumerate(items):
        n = len(trajs[i]["node"])
        xb[k, :n, 0] = x[i]
        lab = trajs[i]["plan_behavior"].astype(np.int64)
        y[k, :n] = np.where(lab >= 0, lab, -100)
        plan[k, : len(p)] = p
    return (
        torch.from_numpy(xb),
        torch.from_numpy(plan),
        torch.tensor([len(p) for _, p in items]),
        torch.from_numpy(y),
    )


def rnn_loss(model, x, trajs, items, cfg):
    xb, plan, plan_len, y = rnn_batch(x, trajs, items, cfg)
    logits = model(xb, plan, plan_len)
    loss = torch.nn.functional.cross_entropy(
        logits.reshape(-1, 5), y.reshape(-1), ignore_index=-100
    )
    ok = y >= 0
    return loss, int(((logits.argmax(-1) == y) & ok).sum()), int(ok.sum())


# ------------------------------------------------------------------ common


def fixture(model, name, profile, cfg, path, seed):
    """A fixed 5-frame input (and behaviour or plan) and PyTorch's output, for the C++ parity test."""
    g = torch.Generator().manual_seed(seed)
    x = torch.rand((1, 5, 1, cfg["height"], cfg["width"]), generator=g)
    model.eval()
    with torch.no_grad():
        if name == "phasenet":
            b = torch.tensor([3])
            y = model(x, b)
            extra = [("behavior", b.float())]
        else:
            plan = torch.tensor([[1, 3, 0, 0, 2, 4]])
            y = model(x, plan, torch.tensor([6]))
            extra = [("plan", plan.float())]
    G.write_weights(path, name, "fixture", profile, [("input", x)] + extra + [("output", y)])


def setup(run, name):
    """The network `name`, its batch size, samples, batch step, validation and sample length."""
    cfg, args, xt, xv = run.cfg, run.args, run.xt, run.xv
    if name == "phasenet":
        model, bs = G.PhaseNet(cfg), args.batch or 32
        tr_items, va_items = phase_items(run.train_trajs), phase_items(run.val_trajs)
        length = lambda it: it[2] - it[1]  # noqa: E731
        va_items = sorted(va_items, key=length)
        step = lambda items: phase_loss(model, xt, items, cfg)[0]  # noqa: E731
        val_of = lambda: float(
            np.mean(
                [
                    float(phase_loss(model, xv, va_items[k : k + 32], cfg)[0])  # noqa: E731
                    for k in range(0, len(va_items), 32)
                ]
            )
        )
    elif name == "behavrnn":
        train_trajs, val_trajs = run.train_trajs, run.val_trajs
        model, bs = G.BehavRNN(cfg), args.batch or 8
        tr_items, va_items = rnn_items(train_trajs), rnn_items(val_trajs)
        length = lambda it: len(train_trajs[it[0]]["node"])  # noqa: E731
        va_items = sorted(va_items, key=lambda it: len(val_trajs[it[0]]["node"]))
        step = lambda items: rnn_loss(model, xt, train_trajs, items, cfg)[0]  # noqa: E731

        def val_of():
            tot = hit = n = 0
            for k in range(0, len(va_items), bs):
                loss, h, c = rnn_loss(model, xv, val_trajs, va_items[k : k + bs], cfg)
                tot, hit, n = tot + float(loss) * c, hit + h, n + c
            val_of.accuracy = hit / max(n, 1)
            return tot / max(n, 1)

    else:
        raise SystemExit(f"train_baselines: unknown network '{name}' (phasenet, behavrnn)")
    return SimpleNamespace(
        model=model,
        bs=bs,
        tr_items=tr_items,
        va_items=va_items,
        length=length,
        step=step,
        val_of=val_of,
    )


def train_epochs(run, name, net, rng):
    """The epochs of one network; each one's losses in rows, the weights offered to the best checkpoint."""
    args, model, bs, tr_items = run.args, net.model, net.bs, net.tr_items
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)
    rows, best, steps = [], T.BestCheckpoint(), 0
    t0 = time.time()
    for epoch in range(1, run.epochs_of.get(name, 1) + 1):
        order = rng.permutation(len(tr_items))
        # Batches of similar lengths (sorted within shuffled chunks of 8 batches): padding to
        # the longest sequence of a random batch cost ~8x the frames.
        chunk = 8 * bs
        order = np.concatenate(
            [
                sorted(order[c : c + chunk], key=lambda j: net.length(tr_items[j]))
                for c in range(0, len(order), chunk)
            ]
        )
        batches = [order[k : k + bs] for k in range(0, len(order), bs)]
        batches = [batches[j] for j in rng.permutation(len(batches))]
        tot, n = 0.0, 0
        for idx in batches:
            items = [tr_items[j] for j in idx]
            loss = net.step(items)
            opt.zero_grad()
            loss.backward()
            opt.step()
            tot, n, steps = tot + float(loss) * len(items), n + len(items), steps + 1
            if args.max_steps and steps >= args.max_steps:
                break
        model.eval()
        with torch.no_grad():
            v = net.val_of()
        model.train()
        row = {"epoch": epoch, "train": tot / n, "val": v, "seconds": round(time.time() - t0, 1)}
        if name == "behavrnn":
            row["val_acc"] = net.val_of.accuracy
        rows.append(row)
        print(
            f"{name} epoch {epoch}: "
            + " ".join(
                f"{k} {v:.4f}" if isinstance(v, float) else f"{k} {v}" for k, v in row.items()
            ),
            flush=True,
        )
        best.offer(model, v, epoch)
        if args.max_steps and steps >= args.max_steps:
            break
    return rows, best


def write_network(run, name, net, rows, best, seed):
    """NAME.gnw (the best epoch), its fixture, its loss curve and its manifest entry."""
    args, cfg, model = run.args, run.cfg, net.model
    best.restore(model)
    meta = {
        "epochs": len(rows),
        "best_epoch": best.epoch,
        "val_loss": best.loss,
        "train_items": len(net.tr_items),
        "val_items": len(net.va_items),
        "seconds": rows[-1]["seconds"],
    }
    if name == "phasenet":
        meta["switch_at"], meta["switch_error_frames"] = choose_threshold(
            model, run.xv, net.va_items, cfg
        )
    else:
        meta["val_accuracy"] = rows[best.epoch - 1]["val_acc"]
    model.eval()
    G.write_weights(
        os.path.join(args.out, f"{name}.gnw"),
        name,
        model.kind,
        args.profile,
        G.state_tensors(model),
        meta,
    )
    fixture(model, name, args.profile, cfg, os.path.join(args.out, f"{name}.fixture.gnw"), 777)
    with open(os.path.join(args.out, f"{name}_loss.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    T.plot_curves(
        os.path.join(args.out, f"{name}_loss.png"),
        rows,
        f"{name} ({args.profile})",
        [("train", "val", "MSE on the phase" if name == "phasenet" else "cross-entropy")],
    )
    T.update_manifest(
        os.path.join(args.out, "manifest.json"),
        name,
        dict(
            meta,
            date=datetime.date.today().isoformat(),
            training={
                "optimizer": "Adam",
                "lr": args.lr,
                "batch": net.bs,
                "seed": seed,
                "threads": args.threads,
                "epochs": run.epochs_of.get(name, 1),
                "train_seeds": [m["seed"] for m in run.manifests],
                "train_trajectories": len(run.train_trajs),
                "val_seed": run.val_manifest["seed"],
                "loss": "MSE on the phase"
                if name == "phasenet"
                else "softmax cross-entropy per frame",
            },
        ),
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    T.add_training_args(ap)
    ap.add_argument("--networks", default="phasenet,behavrnn")
    ap.add_argument("--epochs", default="phasenet=12,behavrnn=12", help="N for both, or NAME=N,...")
    ap.add_argument(
        "--batch", type=int, default=0, help="0: 32 segments (phasenet), 8 trajectories (behavrnn)"
    )
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    run = SimpleNamespace(args=args, cfg=G.PROFILES[args.profile])
    os.makedirs(args.out, exist_ok=True)
    run.manifests, run.train_trajs = T.load_datasets(args.train)
    run.val_manifest, run.val_trajs = G.load_dataset(args.val)
    run.xt, run.xv = frames(run.train_trajs, run.cfg), frames(run.val_trajs, run.cfg)
    run.epochs_of = T.parse_epochs(args.epochs, ("phasenet", "behavrnn"))
    for name in args.networks.split(","):
        seed = args.seed + (11 if name == "phasenet" else 12)
        rng = np.random.default_rng(seed)
        torch.manual_seed(seed)
        net = setup(run, name)
        print(
            f"{name}: {len(net.tr_items)} training sequences, {len(net.va_items)} validation",
            flush=True,
        )
        rows, best = train_epochs(run, name, net, rng)
        write_network(run, name, net, rows, best, seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())
