"""gnbench's networks in PyTorch, their weight files, and the dataset reader (numpy alone).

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
    "paper": {"width": 320, "height": 240, "stack": 20, "channels": [32, 64, 128, 256, 512, 512],
              "kernels": [5, 5, 3, 3, 3, 3], "head": [2, 3], "feature": 512, "hidden": 512, "seq_len": 20},
    "compact": {"width": 80, "height": 60, "stack": 8, "channels": [16, 32, 64, 64],
                "kernels": [5, 5, 3, 3], "head": [2, 3], "feature": 128, "hidden": 128, "seq_len": 20},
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
        self.blocks = nn.ModuleList([ConvBlock(chans[i], chans[i + 1], cfg["kernels"][i]) for i in range(len(cfg["kernels"]))])
        self.head = nn.Conv2d(chans[-1], out, tuple(cfg["head"]))
        self.relu_out = relu_out

    def forward(self, x):
        for b in self.blocks:
            x = b(x)
        x = self.head(x)
        assert x.shape[-2:] == (1, 1), f"the CNN's input does not reduce to 1x1 (got {tuple(x.shape)})"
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

    def forward(self, x, state=None):
        n, t = x.shape[:2]
        f = self.encoder(x.reshape(n * t, *x.shape[2:])).reshape(n, t, -1)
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
        a = (t.detach().cpu().numpy() if torch.is_tensor(t) else np.asarray(t)).astype("<f4", copy=False)
        b = np.ascontiguousarray(a).tobytes()
        entries.append({"name": name, "shape": list(a.shape), "offset": offset, "crc32": zlib.crc32(b)})
        blobs.append(b)
        offset += len(b)
    header = {"network": network, "kind": kind, "profile": profile,
              "config": config if config is not None else PROFILES.get(profile, {}),
              "meta": meta or {}, "tensors": entries}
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
    header = json.loads(data[12:12 + n])
    base = 12 + n
    out = {}
    for e in header["tensors"]:
        count = int(np.prod(e["shape"])) if e["shape"] else 1
        out[e["name"]] = np.frombuffer(data, "<f4", count, base + e["offset"]).reshape(e["shape"])
    return header, out


def state_tensors(model):
    """The exported tensors: the state dict without BatchNorm's step counters."""
    return [(k, v) for k, v in model.state_dict().items() if not k.endswith("num_batches_tracked")]


def export(model, path, network, profile, meta=None):
    write_weights(path, network, model.kind, profile, state_tensors(model), meta)


# ------------------------------------------------------------------ the dataset

def load_dataset(folder):
    """Every trajectory of a gnbench-dataset folder: a list of dicts of numpy arrays."""
    with open(os.path.join(folder, "manifest.json")) as f:
        manifest = json.load(f)
    trajs = []
    for t in manifest["trajectories"]:
        z = np.load(os.path.join(folder, t["file"]))
        trajs.append({k: z[k] for k in ("depth", "label", "behavior", "plan_behavior")})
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

GLN_SIZES = {"paper": {"global": 512, "embed": 64, "hidden": 256},
             "compact": {"global": 128, "embed": 32, "hidden": 64}}


class Mlp(nn.Module):
    """Linear layers with BatchNorm1d and ReLU between them; the last is plain."""

    def __init__(self, sizes):
        super().__init__()
        self.layers = nn.ModuleList([nn.Linear(sizes[i], sizes[i + 1]) for i in range(len(sizes) - 1)])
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
        u = self.cnn(stack)[0]
        v = self.node_embed(node_kind)
        e = self.edge_embed(edge_kind)
        n, m = v.shape[0], e.shape[0]
        e1 = self.edge1(torch.cat([e, v[receivers], v[senders], u.expand(m, -1)], 1))
        agg = torch.zeros(n, e1.shape[1]).index_add_(0, receivers, e1)
        v1 = self.node1(torch.cat([agg, v, u.expand(n, -1)], 1))
        u1 = self.global1(torch.cat([e1.sum(0), v1.sum(0), u])[None])[0]
        return self.edge2(torch.cat([e1, v1[receivers], v1[senders], u1.expand(m, -1)], 1))[:, 0]
