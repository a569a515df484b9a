"""What the training scripts share: their common flags, epoch and average specs, the best
checkpoint and weight averaging, several dataset folders at once, loss curves and the models
manifest."""
import json
import os

import torch

import gnbench_nn as G


def add_training_args(ap):
    """The flags every training script takes."""
    ap.add_argument("--profile", default="compact", choices=sorted(G.PROFILES))
    ap.add_argument("--train", required=True, action="append", help="dataset folder (repeatable)")
    ap.add_argument("--val", required=True, help="validation dataset folder")
    ap.add_argument("--out", required=True, help="models folder")
    ap.add_argument("--lr", type=float, default=1e-4)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument(
        "--max-steps", type=int, default=0, help="stop after this many batches (smoke tests)"
    )


def parse_epochs(spec, names):
    """--epochs: N for every network of `names`, or NAME=N,... (what makes a run reproducible)."""
    if "=" in spec:
        return {k: int(v) for k, v in (kv.split("=") for kv in spec.split(","))}
    return {n: int(spec) for n in names}


class BestCheckpoint:
    """The weights of the epoch with the lowest validation loss so far (a NaN loss, when there is no
    validation data, always replaces them: the last epoch is kept)."""

    def __init__(self):
        self.loss, self.epoch, self.state = float("inf"), 0, None

    def offer(self, model, loss, epoch):
        if not (loss >= self.loss):
            self.loss, self.epoch = loss, epoch
            self.state = {k: t.clone() for k, t in model.state_dict().items()}

    def keep(self, model, loss, epoch):
        """Unconditionally: the last epoch offered is the one kept."""
        self.loss, self.epoch = loss, epoch
        self.state = {k: t.clone() for k, t in model.state_dict().items()}

    def restore(self, model):
        model.load_state_dict(self.state)


def parse_average(spec, epochs, what, limit):
    """'FIRST-LAST' -> (FIRST, LAST), 1 <= FIRST <= LAST <= epochs; errors begin with `what` and
    name `limit` (where the epochs come from)."""
    try:
        first, last = (int(x) for x in spec.split("-"))
    except ValueError:
        raise SystemExit(f"{what} '{spec}': expected FIRST-LAST, e.g. 10-20")
    if not 1 <= first <= last <= epochs:
        raise SystemExit(f"{what} '{spec}': needs 1 <= FIRST <= LAST <= {limit} ({epochs})")
    return first, last


class WeightAverage:
    """The running mean (float64) of every tensor of the state dict over the epochs added; batch
    norm's step counter keeps the last value (stochastic weight averaging)."""

    def __init__(self):
        self.count, self.sums = 0, None

    def add(self, model):
        state = model.state_dict()
        if self.sums is None:
            self.sums = {
                k: torch.zeros_like(t, dtype=torch.float64)
                for k, t in state.items()
                if t.is_floating_point()
            }
        for k, acc in self.sums.items():
            acc += state[k].double()
        self.count += 1

    def restore(self, model):
        state = model.state_dict()
        model.load_state_dict(
            {
                k: (self.sums[k] / self.count).to(t.dtype) if k in self.sums else t
                for k, t in state.items()
            }
        )


def load_datasets(folders):
    """Several dataset folders: (their manifests, all their trajectories)."""
    manifests, trajs = [], []
    for folder in folders:
        m, t = G.load_dataset(folder)
        manifests.append(m)
        trajs += t
    return manifests, trajs


def plot_curves(path, rows, title, panels):
    """Loss curves: one panel per (train key, validation key, y label), against rows' epoch."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 3.2), dpi=100, squeeze=False)
    ep = [r["epoch"] for r in rows]
    for ax, (tk, vk, ylabel) in zip(axes[0], panels):
        ax.plot(ep, [r[tk] for r in rows], label="train")
        ax.plot(ep, [r[vk] for r in rows], label="validation (area 3)")
        ax.set_xlabel("epoch")
        ax.set_ylabel(ylabel)
        ax.legend()
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def update_manifest(path, name, entry):
    """Sets networks[name] of the manifest at `path` (created when missing), keeping the rest."""
    summary = {}
    if os.path.exists(path):
        with open(path) as f:
            summary = json.load(f)
    summary.setdefault("networks", {})[name] = entry
    with open(path, "w") as f:
        json.dump(summary, f, indent=1, sort_keys=True)
        f.write("\n")
