#!/usr/bin/python3
"""Trains the five behaviour networks by behavioural cloning on a gnbench-dataset folder.

Each network learns the expert's (v, w) on the frames of its behaviour (by default the
behaviour of the plan edge the robot is on, which is what GTL runs the network on; --labels
heuristic takes the paper's annotation heuristics instead): Adam, lr 1e-4, batch 32, MSE; validation on the validation folder (area 3) after every
epoch, best checkpoint kept. cf and fd see a stack of the most recent frames; tl, tr and s see
sequences of up to 20 frames from the start of their behaviour's segment (an LSTM with its state
reset when the behaviour changes, as the agent runs it). Writes per network NAME.gnw (weights),
NAME.fixture.gnw (a fixed input and PyTorch's output, for the C++ parity test), NAME_loss.csv and
NAME_loss.png, and manifest.json. --member K (K >= 2) writes NAME.K.gnw, NAME.K.fixture.gnw,
NAME.K_loss.csv and NAME.K_loss.png instead, the manifest's entry NAME.K: a further member of the
behaviour's ensemble (the agents command the mean of a behaviour's members), trained like the
first from another --seed.
"""
import csv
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
from behaviors_setup import (  # noqa: E402
    TURNING,
    check_networks,
    describe_datasets,
    parse_args,
    start_summary,
)


LABELS = "plan_behavior"  # or "behavior" (the annotation heuristics), set by --labels
WHOLE_RUNS = False  # --sequences runs
BURN_IN = 0  # --burn-in K
LEAD_WEIGHT = 1.0  # --lead-weight W


# --mirror: a frame seen left-right mirrored, with w negated, is a frame of the mirrored behaviour
# (the camera is symmetric about its axis): cf, fd and s mirror into themselves, tl and tr into
# each other.
MIRROR_OF = {"cf": "cf", "fd": "fd", "tl": "tr", "tr": "tl", "s": "s"}


def frames_of(trajs, b, mirrored=False):
    return [(i, t, mirrored) for i, tr in enumerate(trajs) for t in np.nonzero(tr[LABELS] == b)[0]]


def segments_of(trajs, b, seq_len, stride, mirrored=False):
    """Windows (traj, start, length) inside contiguous runs of behaviour b, starting at the run's
    start and every `stride` frames after it; seq_len 0: each whole run from its start (what the
    agent runs: the LSTM state reset where the behaviour begins, kept to its end)."""
    out = []
    for i, tr in enumerate(trajs):
        lab = tr[LABELS] == b
        t = 0
        n = len(lab)
        while t < n:
            if not lab[t]:
                t += 1
                continue
            e = t
            while e < n and lab[e]:
                e += 1
            if seq_len == 0:
                out.append((i, t, e - t, mirrored))
            else:
                for s in range(t, e, stride):
                    out.append((i, s, min(seq_len, e - s), mirrored))
            t = e
    return out


def lead_frames(tr):
    """True on the frames of a tl or tr run before the expert begins to turn (the first label of the
    run with |w| > TURNING): where a turn is still driven straight on, as at a corridor junction."""
    lab = tr[LABELS]
    turns = [G.BEHAVIORS.index("tl"), G.BEHAVIORS.index("tr")]
    w = np.abs(tr["label"][:, 1])
    out = np.zeros(len(lab), bool)
    t, n = 0, len(lab)
    while t < n:
        e = t
        while e < n and lab[e] == lab[t]:
            e += 1
        if lab[t] in turns:
            k = t
            while k < e and w[k] <= TURNING:
                k += 1
            out[t:k] = True
        t = e
    return out


class Data:
    def __init__(self, trajs, cfg):
        self.trajs = trajs
        self.cfg = cfg
        self.x = [
            G.to_input(G.resize_nearest(tr["depth"], cfg["width"], cfg["height"])) for tr in trajs
        ]
        self.lead = [lead_frames(tr) for tr in trajs]

    def stack_batch(self, items):
        c = self.cfg["stack"]
        xs, ys = [], []
        for i, t, mirrored in items:
            idx = np.clip(np.arange(t - c + 1, t + 1), 0, None)
            x, y = self.x[i][idx], self.trajs[i]["label"][t]
            if mirrored:
                x, y = x[:, :, ::-1], y * np.array([1, -1], np.float32)
            xs.append(np.ascontiguousarray(x))
            ys.append(y)
        return torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(ys).astype(np.float32))

    def seq_batch(self, items, lead_weight=1.0):
        """Each window preceded by the BURN_IN frames before it (the first frame repeated before a
        trajectory's start, as the agent's frame history begins), which run through the LSTM
        without a loss (mask 0): the LSTM starts a window with the state those frames leave, as
        the agent primes it from its last frames (server/nav/behavior_executor.cc)."""
        K = BURN_IN
        L = K + max(n for _, _, n, _ in items)
        h, w = self.cfg["height"], self.cfg["width"]
        x = np.zeros((len(items), L, 1, h, w), np.float32)
        y = np.zeros((len(items), L, 2), np.float32)
        m = np.zeros((len(items), L), np.float32)
        for k, (i, s, n, mirrored) in enumerate(items):
            idx = np.clip(np.arange(s - K, s + n), 0, None)
            x[k, : K + n, 0] = self.x[i][idx][:, :, ::-1] if mirrored else self.x[i][idx]
            y[k, K : K + n] = self.trajs[i]["label"][s : s + n]
            if mirrored:
                y[k, K : K + n, 1] *= -1
            m[k, K : K + n] = np.where(self.lead[i][s : s + n], lead_weight, 1.0)
        return torch.from_numpy(x), torch.from_numpy(y), torch.from_numpy(m)


def loss_of(model, data, batch, recurrent, lead_weight=1.0):
    """lead_weight: the weight of a turn's frames before the expert begins to turn (training only;
    the validation loss weighs every frame alike)."""
    if recurrent:
        x, y, m = data.seq_batch(batch, lead_weight)
        out, _ = model(x, mask=(m > 0).float()) if WHOLE_RUNS else model(x)
        err = ((out - y) ** 2).sum(-1) * m
        return err.sum() / (2 * m.sum())
    x, y = data.stack_batch(batch)
    return torch.nn.functional.mse_loss(model(x), y)


def evaluate(model, data, items, recurrent, bs=64):
    model.eval()
    total, n = 0.0, 0
    with torch.no_grad():
        for k in range(0, len(items), bs):
            b = items[k : k + bs]
            total += float(loss_of(model, data, b, recurrent)) * len(b)
            n += len(b)
    model.train()
    return total / max(n, 1)


def sampling_weights(items, folder_of, folders, share_of, name):
    """--share: each item's probability of being drawn, so that each named folder's items make up its
    share of a draw and the others' the rest, in proportion to their numbers."""
    counts = np.bincount([folder_of[it[0]] for it in items], minlength=len(folders))
    rest = sum(c for k, c in enumerate(counts) if folders[k] not in share_of)
    left = 1 - sum(share_of.values())
    weight = []
    for k, folder in enumerate(folders):
        if folder in share_of:
            weight.append(share_of[folder] / counts[k] if counts[k] else 0.0)
        else:
            weight.append(left / rest if rest else 0.0)
    p = np.array([weight[folder_of[it[0]]] for it in items])
    if p.sum() <= 0:
        raise SystemExit(f"train_behaviors: --share: {name} has no samples to draw")
    for k, folder in enumerate(folders):
        print(
            f"{name}: {folder}: {counts[k]} samples ({counts[k] / max(len(items), 1):.3f} of them), "
            f"drawn as {counts[k] * weight[k] / p.sum():.3f} of each epoch",
            flush=True,
        )
    return p / p.sum()


def fixture(model, name, profile, cfg, path, seed):
    g = torch.Generator().manual_seed(seed)
    model.eval()
    with torch.no_grad():
        if name in G.RECURRENT:
            x = torch.rand((1, 5, 1, cfg["height"], cfg["width"]), generator=g)
            y, _ = model(x)
        else:
            x = torch.rand((1, cfg["stack"], cfg["height"], cfg["width"]), generator=g)
            y = model(x)
    G.write_weights(path, name, "fixture", profile, [("input", x), ("output", y)])


def check_sampling(ap, args):
    """--sequences, --burn-in, --labels and --lead-weight (set as the module's globals), and the
    --share of each folder."""
    global LABELS, WHOLE_RUNS, BURN_IN, LEAD_WEIGHT
    WHOLE_RUNS = args.sequences == "runs"
    BURN_IN = args.burn_in
    if not 0 <= BURN_IN <= G.PROFILES[args.profile]["seq_len"]:
        seq_len = G.PROFILES[args.profile]["seq_len"]
        ap.error(f"--burn-in: {BURN_IN} frames, at most the windows' {seq_len} (0 to {seq_len})")
    if BURN_IN and WHOLE_RUNS:
        ap.error("--burn-in: with --sequences windows only")
    LABELS = "plan_behavior" if args.labels == "plan" else "behavior"
    if not 0 < args.lead_weight <= 100:  # NaN too
        ap.error(f"--lead-weight: {args.lead_weight}, not a weight in (0, 100]")
    LEAD_WEIGHT = args.lead_weight
    share_of = {}
    for kv in args.share:
        folder, _, f = kv.rpartition("=")
        if folder in share_of:
            ap.error(f"--share: {folder} is given twice")
        try:
            share_of[folder] = float(f)
        except ValueError:
            ap.error(f"--share: '{kv}' is not DIR=F")
        if folder not in args.train:
            ap.error(f"--share: {folder} is not one of the --train folders")
        if not 0 < share_of[folder] < 1:  # NaN too
            ap.error(f"--share: {kv}: F must lie in (0, 1)")
    if share_of and sum(share_of.values()) >= 1:
        ap.error("--share: the shares add up to 1 or more, leaving none to the other folders")
    return share_of


def items_of(name, cfg, train_trajs, val_trajs, mirror):
    """The training and validation samples of a network: frames, or windows or runs of sequences."""
    b, mb = G.BEHAVIORS.index(name), G.BEHAVIORS.index(MIRROR_OF[name])
    if name in G.RECURRENT:
        if WHOLE_RUNS:
            tr_items = segments_of(train_trajs, b, 0, 0)
            va_items = segments_of(val_trajs, b, 0, 0)
            if mirror:
                tr_items += segments_of(train_trajs, mb, 0, 0, True)
        else:
            tr_items = segments_of(train_trajs, b, cfg["seq_len"], cfg["seq_len"] // 2)
            va_items = segments_of(val_trajs, b, cfg["seq_len"], cfg["seq_len"])
            if mirror:
                tr_items += segments_of(train_trajs, mb, cfg["seq_len"], cfg["seq_len"] // 2, True)
    else:
        tr_items = frames_of(train_trajs, b)
        va_items = frames_of(val_trajs, b)
        if mirror:
            tr_items += frames_of(train_trajs, mb, True)
    return tr_items, va_items


def train_epochs(run, name, model, rng, tr_items, va_items, draw_p, net_cfg):
    """The epochs of one network: each epoch's losses in rows, the kept weights offered to the
    best checkpoint (or kept last) and to the average."""
    args, cfg, rec = run.args, run.cfg, name in G.RECURRENT
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)
    rows, best, steps, averaged = [], T.BestCheckpoint(), 0, T.WeightAverage()
    t0 = time.time()
    for epoch in range(1, run.nets.epochs_of.get(name, 1) + 1):
        if draw_p is None:
            order = rng.permutation(len(tr_items))
        else:  # with replacement, each sample's chance its folder's share over its folder's samples
            order = rng.choice(len(tr_items), size=len(tr_items), replace=True, p=draw_p)
        if rec and WHOLE_RUNS:  # as many runs as make epoch_samples frames on average
            per_epoch = int(args.epoch_samples * len(tr_items) / sum(n for _, _, n, _ in tr_items))
        else:
            per_epoch = args.epoch_samples // (cfg["seq_len"] // 2 if rec else 1)
        order = order[: max(args.batch, per_epoch)]
        tot, n = 0.0, 0
        for k in range(0, len(order), args.batch):
            batch = [tr_items[j] for j in order[k : k + args.batch]]
            loss = loss_of(model, run.train, batch, rec, LEAD_WEIGHT)
            opt.zero_grad()
            loss.backward()
            opt.step()
            tot += float(loss) * len(batch)
            n += len(batch)
            steps += 1
            if args.max_steps and steps >= args.max_steps:
                break
        v = evaluate(model, run.val, va_items, rec) if va_items else float("nan")
        rows.append(
            {
                "epoch": epoch,
                "train": tot / max(n, 1),
                "val": v,
                "seconds": round(time.time() - t0, 1),
            }
        )
        print(
            f"{name} epoch {epoch}: train {rows[-1]['train']:.5f} val {v:.5f} ({rows[-1]['seconds']} s)",
            flush=True,
        )
        if (
            name in run.nets.average
            and run.nets.average[name][0] <= epoch <= run.nets.average[name][1]
        ):
            averaged.add(model)
        if name in run.nets.keep_last:
            best.keep(model, v, epoch)
        else:
            best.offer(model, v, epoch)
        if args.checkpoints:
            os.makedirs(args.checkpoints, exist_ok=True)
            G.export(
                model,
                os.path.join(args.checkpoints, f"{name}.e{epoch:02d}.gnw"),
                name,
                args.profile,
                {
                    "epoch": epoch,
                    "val_loss": v,
                    "train_items": len(tr_items),
                    "val_items": len(va_items),
                },
                net_cfg,
            )
            with open(os.path.join(args.checkpoints, f"{name}_val.json"), "w") as f:
                json.dump({r["epoch"]: r["val"] for r in rows}, f, indent=1)
        if (args.max_steps and steps >= args.max_steps) or (
            args.minutes and time.time() - t0 > 60 * args.minutes
        ):
            break
    return rows, best, averaged


def kept_weights(run, name, model, rows, best, averaged, va_items):
    """Restores the weights kept (the average, or the best or last epoch); their manifest entry."""
    rec = name in G.RECURRENT
    if name in run.nets.average:
        first, last = run.nets.average[name]
        if averaged.count != last - first + 1:
            raise SystemExit(
                f"train_behaviors: --average {name}={first}-{last}: training stopped after epoch {len(rows)}"
            )
        averaged.restore(model)
        v = evaluate(model, run.val, va_items, rec) if va_items else float("nan")
        print(f"{name} average of epochs {first}-{last}: val {v:.5f}", flush=True)
        return {
            "epochs": len(rows),
            "best_epoch": None,
            "val_loss": None if v != v else v,
            "averaged_epochs": [first, last],
        }
    best.restore(model)
    return {
        "epochs": len(rows),
        "best_epoch": best.epoch,
        "val_loss": None if best.loss != best.loss else best.loss,
    }


def write_network(run, name, model, meta, rows, net_cfg):
    """NAME.gnw, its fixture, its loss curve and its entry in the manifest."""
    args, b, stem = run.args, G.BEHAVIORS.index(name), run.nets.stem_of[name]
    G.export(model, os.path.join(args.out, f"{stem}.gnw"), name, args.profile, meta, net_cfg)
    fixture(
        model, name, args.profile, run.cfg, os.path.join(args.out, f"{stem}.fixture.gnw"), 1234 + b
    )
    with open(os.path.join(args.out, f"{stem}_loss.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["epoch", "train", "val", "seconds"])
        w.writeheader()
        w.writerows(rows)
    T.plot_curves(
        os.path.join(args.out, f"{stem}_loss.png"),
        rows,
        f"{stem} ({args.profile})",
        [("train", "val", "MSE on (v, w)")],
    )
    # the manifest's only: NAME.gnw stays as before
    kept = {"kept": "last"} if name in run.nets.keep_last else {}
    if name in run.nets.average:
        kept = {
            "kept": f"average of epochs {run.nets.average[name][0]}-{run.nets.average[name][1]}"
        }
    if (
        name in G.RECURRENT
    ):  # what the agent must repeat, and what the call's top-level "training" may not say of this network
        kept["burn_in"] = BURN_IN
        if name in ("tl", "tr") and LEAD_WEIGHT != 1:
            kept["lead_weight"] = LEAD_WEIGHT
    if run.share_of:
        kept["share"] = {os.path.basename(os.path.normpath(k)): v for k, v in run.share_of.items()}
    run.summary["networks"][stem] = dict(
        meta, dataset=run.dataset, seed=args.seed + b, threads=args.threads, **kept
    )
    with open(run.manifest_path, "w") as f:
        json.dump(run.summary, f, indent=1, sort_keys=True)
        f.write("\n")


def train_network(run, name):
    args, cfg = run.args, run.cfg
    b = G.BEHAVIORS.index(name)
    rec = name in G.RECURRENT
    # the header's configuration: a burn-in is the LSTM behaviours', which the agent must repeat
    net_cfg = dict(cfg, burn_in=BURN_IN) if rec and BURN_IN else None
    rng = np.random.default_rng(args.seed + b)
    torch.manual_seed(args.seed + b)
    tr_items, va_items = items_of(name, cfg, run.train_trajs, run.val_trajs, args.mirror)
    if not tr_items:
        print(f"{name}: no training frames, skipped", flush=True)
        return
    va_items = [va_items[k] for k in rng.permutation(len(va_items))[: args.val_samples]]
    model = G.make_network(name, args.profile)
    print(
        f"{name}: {len(tr_items)} training {'sequences' if rec else 'frames'}, {len(va_items)} validation",
        flush=True,
    )
    draw_p = None
    if run.share_of:
        draw_p = sampling_weights(tr_items, run.folder_of, args.train, run.share_of, name)
    rows, best, averaged = train_epochs(run, name, model, rng, tr_items, va_items, draw_p, net_cfg)
    meta = kept_weights(run, name, model, rows, best, averaged, va_items)
    meta.update(
        {"train_items": len(tr_items), "val_items": len(va_items), "seconds": rows[-1]["seconds"]}
    )
    write_network(run, name, model, meta, rows, net_cfg)


def main():
    ap, args = parse_args(__doc__.splitlines()[0])
    nets = check_networks(ap, args)
    share_of = check_sampling(ap, args)
    torch.set_num_threads(args.threads)
    cfg = G.PROFILES[args.profile]
    os.makedirs(args.out, exist_ok=True)
    train_manifests, train_trajs = T.load_datasets(args.train)
    val_manifest, val_trajs = G.load_dataset(args.val)
    run = SimpleNamespace(
        args=args,
        cfg=cfg,
        nets=nets,
        share_of=share_of,
        train_trajs=train_trajs,
        val_trajs=val_trajs,
        train=Data(train_trajs, cfg),
        val=Data(val_trajs, cfg),
    )
    run.folder_of = [
        k for k, m in enumerate(train_manifests) for _ in m["trajectories"]
    ]  # per trajectory
    run.dataset = describe_datasets(train_manifests, train_trajs, val_manifest, val_trajs)
    run.manifest_path = os.path.join(args.out, "manifest.json")
    run.summary = start_summary(args, cfg, run.dataset, run.manifest_path, nets)
    for name in nets.names:
        train_network(run, name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
