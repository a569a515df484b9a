#!/usr/bin/python3
"""A random-weight GLN of a profile and its PyTorch logits on a fixed subgraph and stack, for the
C++ parity test: OUT/gln.gnw and OUT/gln.fixture.gnw (input stack, node and edge kinds, senders,
receivers as floats, and the logits)."""
import argparse
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gnbench_nn as G  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="compact", choices=sorted(G.PROFILES))
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=5)
    args = ap.parse_args()
    torch.manual_seed(args.seed)
    os.makedirs(args.out, exist_ok=True)
    cfg = G.PROFILES[args.profile]
    model = G.GraphLocalizer(args.profile)
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, (torch.nn.BatchNorm1d, torch.nn.BatchNorm2d)):
                m.running_mean.uniform_(-0.2, 0.2)
                m.running_var.uniform_(0.5, 2.0)
                m.weight.uniform_(0.5, 1.5)
                m.bias.uniform_(-0.1, 0.1)
    model.eval()
    g = torch.Generator().manual_seed(args.seed)
    stack = torch.rand((1, cfg["stack"], cfg["height"], cfg["width"]), generator=g)
    node_kind = torch.tensor([0, 1, 1, 2, 1])
    senders = torch.tensor([0, 1, 2, 1, 3, 4, 2])
    receivers = torch.tensor([1, 2, 1, 3, 4, 1, 4])
    edge_kind = torch.tensor([1, 0, 0, 2, 3, 4, 0])
    with torch.no_grad():
        logits = model(stack, node_kind, edge_kind, senders, receivers)
    G.write_weights(
        os.path.join(args.out, "gln.gnw"),
        "gln",
        "gln",
        args.profile,
        G.state_tensors(model),
        {"random": True},
        dict(cfg, **G.GLN_SIZES[args.profile]),
    )
    G.write_weights(
        os.path.join(args.out, "gln.fixture.gnw"),
        "gln",
        "fixture",
        args.profile,
        [
            ("stack", stack),
            ("node_kind", node_kind.float()),
            ("edge_kind", edge_kind.float()),
            ("senders", senders.float()),
            ("receivers", receivers.float()),
            ("logits", logits),
        ],
    )
    print(os.path.join(args.out, "gln.gnw"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
