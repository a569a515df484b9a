"""gnbench's networks in PyTorch, their weight files, and the dataset reader (numpy alone).

Every architecture the C++ side loads (server/nn) is defined here once, beside the weight-file
writer, so the training scripts and the parity fixtures share them; what only the training
scripts share (their flags, checkpoints, curves) is in nn_training.py.

Profiles (see scripts/README.md):
  paper    the supplement's architecture on 320x240 stacks of 20 frames;
  compact  80x60 stacks of 8 frames and a quarter of the channels, so that each behaviour network
           trains on 2 CPU cores in well under 30 minutes, and one agent step costs ~1 ms in C++.

Weight file (.gnw), read by server/nn/weights.h:
  8 bytes  b"GNBNNW1\\n"
  4 bytes  little-endian uint32 N, the length of the JSON header
  N bytes  JSON: {"network", "kind", "profile", "config", "meta",
                  "tensors": [{"name", "shape", "offset", "crc32"}]}
  data     float32 little-endian, tensor i at (12 + N + offset_i), row-major (PyTorch's layout)
"""
import json
import os
import struct
import zlib

import numpy as np
import torch
from torch import nn

BEHAVIORS = ["cf", "fd", "tl", "tr", "s"]
RECURRENT = {"tl", "tr", "s"}
CLIP_M = 3.5

PROFILES = {
    "paper": {
        "width": 320,
        "height": 240,
        "stack": 20,
        "channels": [32, 64, 128, 256, 512, 512],
        "kernels": [5, 5, 3, 3, 3, 3],
        "head": [2, 3],
        "feature": 512,
        "hidden": 512,
        "seq_len": 20,
    },
    "compact": {
        "width": 80,
        "height": 60,
        "stack": 8,
        "channels": [16, 32, 64, 64],
        "kernels": [5, 5, 3, 3],
        "head": [2, 3],
        "feature": 128,
        "hidden": 128,
        "seq_len": 20,
    },
}


class ConvBlock(nn.Module):
    def __init__(self, cin, cout, k):
        super().__init__()
        self.conv = nn.Conv2d(cin, cout, k, stride=2)
        self.bn = nn.BatchNorm2d(cout)

    def forward(self, x):
        return torch.relu(self.bn(self.conv(x)))


class CNN(nn.Module):
    """conv k/2 blocks (BN, ReLU, no padding), then a conv over the remaining (h, w) to `out`."""

    def __init__(self, cin, out, cfg, relu_out=False):
        super().__init__()
        chans = [cin] + cfg["channels"]
        self.blocks = nn.ModuleList(
            [
                ConvBlock(chans[i], chans[i + 1], cfg["kernels"][i])
                for i in range(len(cfg["kernels"]))
            ]
        )
        self.head = nn.Conv2d(chans[-1], out, tuple(cfg["head"]))
        self.relu_out = relu_out

    def forward(self, x):
        for b in self.blocks:
            x = b(x)
        x = self.head(x)
        assert x.shape[-2:] == (
            1,
            1,
        ), f"the CNN's input does not reduce to 1x1 (got {tuple(x.shape)})"
        x = x.flatten(1)
        return torch.relu(x) if self.relu_out else x


class BehaviorCNN(nn.Module):
    """cf, fd: the depth stack [N, C, H, W] -> (v, w)."""

    kind = "cnn"

    def __init__(self, cfg):
        super().__init__()
        self.cnn = CNN(cfg["stack"], 2, cfg)

    def forward(self, x):
        return self.cnn(x)


class BehaviorLSTM(nn.Module):
    """tl, tr, s: each frame [N, T, 1, H, W] through a CNN encoder, a 2-layer LSTM, then fc -> (v, w)."""

    kind = "lstm"

    def __init__(self, cfg):
        super().__init__()
        self.encoder = CNN(1, cfg["feature"], cfg, relu_out=True)
        self.lstm = nn.LSTM(cfg["feature"], cfg["hidden"], num_layers=2, batch_first=True)
        self.fc = nn.Linear(cfg["hidden"], 2)

    def forward(self, x, state=None, mask=None):
        """mask [N, T] (optional): only the frames where it is set go through the encoder (padding
        neither costs a pass nor enters the batch-norm statistics); the others get zero features."""
        n, t = x.shape[:2]
        flat = x.reshape(n * t, *x.shape[2:])
        if mask is None:
            f = self.encoder(flat).reshape(n, t, -1)
        else:
            keep = mask.reshape(-1) > 0
            enc = self.encoder(flat[keep])
            f = enc.new_zeros((n * t, enc.shape[1]))
            f[keep] = enc
            f = f.reshape(n, t, -1)
        y, state = self.lstm(f, state)
        return self.fc(y), state


def make_network(name, profile):
    cfg = PROFILES[profile]
    return BehaviorLSTM(cfg) if name in RECURRENT else BehaviorCNN(cfg)


# ------------------------------------------------------------------ weight files


def write_weights(path, network, kind, profile, tensors, meta=None, config=None):
    """tensors: list of (name, numpy or torch array)."""
    entries, blobs, offset = [], [], 0
    for name, t in tensors:
        a = (t.detach().cpu().numpy() if torch.is_tensor(t) else np.asarray(t)).astype(
            "<f4", copy=False
        )
        b = np.ascontiguousarray(a).tobytes()
        entries.append(
            {"name": name, "shape": list(a.shape), "offset": offset, "crc32": zlib.crc32(b)}
        )
        blobs.append(b)
        offset += len(b)
    header = {
        "network": network,
        "kind": kind,
        "profile": profile,
        "config": config if config is not None else PROFILES.get(profile, {}),
        "meta": meta or {},
        "tensors": entries,
    }
    h = json.dumps(header, sort_keys=True).encode()
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(b"GNBNNW1\n")
        f.write(struct.pack("<I", len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)
    os.replace(tmp, path)


def read_weights(path):
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"GNBNNW1\n", f"{path}: not a gnbench weight file"
    (n,) = struct.unpack("<I", data[8:12])
    header = json.loads(data[12 : 12 + n])
    base = 12 + n
    out = {}
    for e in header["tensors"]:
        count = int(np.prod(e["shape"])) if e["shape"] else 1
        out[e["name"]] = np.frombuffer(data, "<f4", count, base + e["offset"]).reshape(e["shape"])
    return header, out


def state_tensors(model):
    """The exported tensors: the state dict without BatchNorm's step counters."""
    return [(k, v) for k, v in model.state_dict().items() if not k.endswith("num_batches_tracked")]


def export(model, path, network, profile, meta=None, config=None):
    """config: the header's configuration where it is not the profile's (e.g. with a burn_in)."""
    write_weights(path, network, model.kind, profile, state_tensors(model), meta, config)


# ------------------------------------------------------------------ the dataset


def load_dataset(folder):
    """Every trajectory of a gnbench-dataset folder: a list of dicts of numpy arrays."""
    with open(os.path.join(folder, "manifest.json")) as f:
        manifest = json.load(f)
    trajs = []
    for t in manifest["trajectories"]:
        z = np.load(os.path.join(folder, t["file"]))
        d = {k: z[k] for k in ("depth", "label", "behavior", "plan_behavior", "node", "edge")}
        d["area"] = t["area"]
        trajs.append(d)
    return manifest, trajs


def to_input(depth_mm):
    """uint16 millimetres -> float32 in [0, 1] (metres / 3.5), as server/nn does."""
    return np.minimum(depth_mm.astype(np.float32) / 1000.0, CLIP_M) / CLIP_M


def resize_nearest(depth, width, height):
    """[T, h, w] -> [T, height, width] by nearest pixel centres (only when the data is larger)."""
    t, h, w = depth.shape
    if (h, w) == (height, width):
        return depth
    rows = ((np.arange(height) + 0.5) * h / height).astype(int)
    cols = ((np.arange(width) + 0.5) * w / width).astype(int)
    return depth[:, rows][:, :, cols]


# ------------------------------------------------------------------ the graph localisation network

GLN_SIZES = {
    "paper": {"global": 512, "embed": 64, "hidden": 256},
    "compact": {"global": 128, "embed": 32, "hidden": 64},
}


class Mlp(nn.Module):
    """Linear layers with BatchNorm1d and ReLU between them; the last is plain."""

    def __init__(self, sizes):
        super().__init__()
        self.layers = nn.ModuleList(
            [nn.Linear(sizes[i], sizes[i + 1]) for i in range(len(sizes) - 1)]
        )
        self.norms = nn.ModuleList([nn.BatchNorm1d(sizes[i + 1]) for i in range(len(sizes) - 2)])

    def forward(self, x):
        for i, l in enumerate(self.layers):
            x = l(x)
            if i < len(self.norms):
                x = torch.relu(self.norms[i](x))
        return x


class GraphLocalizer(nn.Module):
    """The GLN (Sec. V-B, Algorithm 1): global feature = CNN(stack); learned embeddings of node
    categories (room, hallway, open space) and edge behaviours (cf, fd, tl, tr, s); two GN blocks
    (edge, node, global MLPs with three hidden layers, sum aggregation); the second block's edge
    MLP gives one logit per edge."""

    kind = "gln"

    def __init__(self, profile):
        super().__init__()
        cfg, s = PROFILES[profile], GLN_SIZES[profile]
        D, E, H = s["global"], s["embed"], s["hidden"]
        self.cnn = CNN(cfg["stack"], D, cfg, relu_out=True)
        self.node_embed = nn.Embedding(3, E)
        self.edge_embed = nn.Embedding(5, E)
        self.edge1 = Mlp([E + 2 * E + D, H, H, H, H])
        self.node1 = Mlp([H + E + D, H, H, H, H])
        self.global1 = Mlp([H + H + D, H, H, H, H])
        self.edge2 = Mlp([H + 2 * H + H, H, H, H, 1])

    def forward(self, stack, node_kind, edge_kind, senders, receivers):
        """One graph: stack [1, C, H, W]; node_kind [N]; edge_kind, senders, receivers [M]."""
        return self.forward_batch(
            stack,
            node_kind,
            edge_kind,
            senders,
            receivers,
            torch.zeros(len(node_kind), dtype=torch.long),
            torch.zeros(len(edge_kind), dtype=torch.long),
        )

    def forward_batch(
        self, stack, node_kind, edge_kind, senders, receivers, node_graph, edge_graph
    ):
        """B graphs at once: stack [B, C, H, W]; nodes and edges of all graphs concatenated
        (senders / receivers index the concatenated nodes), node_graph [N] and edge_graph [M] say
        which graph each belongs to. Each graph's sums are its own, as in a one-graph pass."""
        return self.graph_logits(
            self.cnn(stack), node_kind, edge_kind, senders, receivers, node_graph, edge_graph
        )

    def graph_logits(self, u, node_kind, edge_kind, senders, receivers, node_graph, edge_graph):
        """forward_batch from the global features u [B, D] = cnn(stack) on."""
        b = u.shape[0]
        v = self.node_embed(node_kind)
        e = self.edge_embed(edge_kind)
        e1 = self.edge1(torch.cat([e, v[receivers], v[senders], u[edge_graph]], 1))
        agg = torch.zeros(v.shape[0], e1.shape[1]).index_add_(0, receivers, e1)
        v1 = self.node1(torch.cat([agg, v, u[node_graph]], 1))
        esum = torch.zeros(b, e1.shape[1]).index_add_(0, edge_graph, e1)
        vsum = torch.zeros(b, v1.shape[1]).index_add_(0, node_graph, v1)
        u1 = self.global1(torch.cat([esum, vsum, u], 1))
        return self.edge2(torch.cat([e1, v1[receivers], v1[senders], u1[edge_graph]], 1))[:, 0]


# ------------------------------------------------------------------ topological maps and the crop

CATEGORY = {"PLACE_ROOM": 0, "PLACE_HALLWAY": 1, "PLACE_OPEN_SPACE": 2}
BEHAVIOR_ENUM = ["BEHAVIOR_CF", "BEHAVIOR_FD", "BEHAVIOR_TL", "BEHAVIOR_TR", "BEHAVIOR_S"]


class Topo:
    """An area's topological map as server/area reads it, from `gnbench-maps info --json` (so node
    and edge indices are the C++ ones the dataset stores)."""

    def __init__(self, info):
        t = info["topo_map"]
        self.names = [n["name"] for n in t["nodes"]]
        index = {n: i for i, n in enumerate(self.names)}
        self.node_kind = np.array([CATEGORY[n["category"]] for n in t["nodes"]], np.int64)
        self.src = np.array([index[e["source"]] for e in t["edges"]], np.int64)
        self.dst = np.array([index[e["target"]] for e in t["edges"]], np.int64)
        self.edge_kind = np.array(
            [BEHAVIOR_ENUM.index(e["behavior"]) for e in t["edges"]], np.int64
        )
        n = len(self.names)
        self.out = [[] for _ in range(n)]
        self.inn = [[] for _ in range(n)]
        for k, (a, b) in enumerate(zip(self.src, self.dst)):
            self.out[a].append(b)
            self.inn[b].append(a)
        self._crops = {}

    @staticmethod
    def load(gnbench_maps, yaml):
        import subprocess

        out = subprocess.run(
            [gnbench_maps, "info", "--json", yaml], check=True, capture_output=True, text=True
        ).stdout
        return Topo(json.loads(out))

    def _reach(self, start, nbrs, depth):
        seen = {start}
        frontier = [start]
        for _ in range(depth):
            nxt = []
            for a in frontier:
                for b in nbrs[a]:
                    if b not in seen:
                        seen.add(b)
                        nxt.append(b)
            frontier = nxt
        return seen

    def crop(self, centre, ahead=3, behind=2):
        """server/nav/subgraph.h: nodes at most `ahead` edges forwards and `behind` backwards of the
        centre (sorted), the edges between kept nodes (sorted), as local arrays."""
        key = (centre, ahead, behind)
        if key not in self._crops:
            nodes = sorted(
                self._reach(centre, self.out, ahead) | self._reach(centre, self.inn, behind)
            )
            local = {n: i for i, n in enumerate(nodes)}
            edges = [
                k for k in range(len(self.src)) if self.src[k] in local and self.dst[k] in local
            ]
            self._crops[key] = {
                "nodes": np.array(nodes, np.int64),
                "edges": np.array(edges, np.int64),
                "node_kind": self.node_kind[nodes],
                "edge_kind": self.edge_kind[edges],
                "senders": np.array([local[self.src[k]] for k in edges], np.int64),
                "receivers": np.array([local[self.dst[k]] for k in edges], np.int64),
            }
        return self._crops[key]

    def nearby(self, node, hops=2):
        """Nodes at most `hops` edges away, either direction."""
        both = [self.out[i] + self.inn[i] for i in range(len(self.names))]
        return sorted(self._reach(node, both, hops))


# ------------------------------------------------------------------ the baselines (Sec. VI-B)


class PhaseNet(nn.Module):
    """PhaseNet: each frame [N, T, 1, H, W] through a CNN encoder, concatenated with the one-hot
    behaviour being run [N, 5], a 2-layer LSTM, fc -> one logit whose sigmoid is the phase
    (progress, 0 .. 1) of that behaviour; the LSTM starts afresh with each behaviour."""

    kind = "phasenet"

    def __init__(self, cfg):
        super().__init__()
        self.encoder = CNN(1, cfg["feature"], cfg, relu_out=True)
        self.lstm = nn.LSTM(cfg["feature"] + 5, cfg["hidden"], num_layers=2, batch_first=True)
        self.fc = nn.Linear(cfg["hidden"], 1)

    def forward(self, x, behavior):
        n, t = x.shape[:2]
        f = self.encoder(x.reshape(n * t, *x.shape[2:])).reshape(n, t, -1)
        b = torch.nn.functional.one_hot(behavior, 5).float()[:, None].expand(n, t, 5)
        y, _ = self.lstm(torch.cat([f, b], 2))
        return self.fc(y)[..., 0]


class BehavRNN(nn.Module):
    """BehavRNN, a sequence-to-sequence model: a 2-layer LSTM encodes the plan's behaviours
    (one-hot, in order); its final state starts a 2-layer LSTM over the frames (CNN encoder per
    frame), whose fc gives the logits of the behaviour to run at each step."""

    kind = "behavrnn"

    def __init__(self, cfg):
        super().__init__()
        self.plan_lstm = nn.LSTM(5, cfg["hidden"], num_layers=2, batch_first=True)
        self.encoder = CNN(1, cfg["feature"], cfg, relu_out=True)
        self.lstm = nn.LSTM(cfg["feature"], cfg["hidden"], num_layers=2, batch_first=True)
        self.fc = nn.Linear(cfg["hidden"], 5)

    def forward(self, x, plan, plan_len):
        """x [N, T, 1, H, W]; plan [N, L] behaviours (padded), plan_len [N]."""
        n, t = x.shape[:2]
        p = torch.nn.functional.one_hot(plan.clamp(min=0), 5).float()
        packed = nn.utils.rnn.pack_padded_sequence(
            p, plan_len.cpu(), batch_first=True, enforce_sorted=False
        )
        _, state = self.plan_lstm(packed)
        f = self.encoder(x.reshape(n * t, *x.shape[2:])).reshape(n, t, -1)
        y, _ = self.lstm(f, state)
        return self.fc(y)


def plan_runs(node, plan_behavior):
    """A trajectory's plan segments from its per-frame annotated node. The plan is the nodes in the
    order they are first reached; segment i holds the frames whose furthest plan node reached so
    far is node i (a step back to an earlier node, e.g. the room / door alternation while the robot
    turns at the start, stays in the later segment; frames with no node join the segment they are
    in). Each segment has the behaviour of the plan edge leaving its node, the most common
    plan_behavior of its frames. [(start, end, behaviour)], end exclusive."""
    order, starts = {}, []
    for t, n in enumerate(node):
        if n >= 0 and int(n) not in order:
            order[int(n)] = len(order)
            starts.append(t)
    if not starts:
        return []
    starts[0] = 0
    ends = starts[1:] + [len(node)]
    out = []
    for s, e in zip(starts, ends):
        b = plan_behavior[s:e]
        b = b[b >= 0]
        out.append((s, e, int(np.bincount(b).argmax()) if len(b) else -1))
    return out
