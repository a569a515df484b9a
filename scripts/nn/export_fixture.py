#!/usr/bin/python3
"""Random-weight networks and their PyTorch outputs, for the C++ parity tests: for each behaviour,
OUT/NAME.gnw (weights, BatchNorm statistics randomised so that folding is exercised) and
OUT/NAME.fixture.gnw (a fixed input and PyTorch's output); also the baselines phasenet and
behavrnn."""
import argparse
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gnbench_nn as G  # noqa: E402
from train_behaviors import fixture  # noqa: E402
import train_baselines  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="compact", choices=sorted(G.PROFILES))
    ap.add_argument("--out", required=True)
    ap.add_argument("--behaviors", default="cf,fd,tl,tr,s,phasenet,behavrnn")
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()
    torch.manual_seed(args.seed)
    torch.set_num_threads(2)
    os.makedirs(args.out, exist_ok=True)
    cfg = G.PROFILES[args.profile]
    for k, name in enumerate(args.behaviors.split(",")):
        baseline = name in ("phasenet", "behavrnn")
        model = (
            (G.PhaseNet(cfg) if name == "phasenet" else G.BehavRNN(cfg))
            if baseline
            else G.make_network(name, args.profile)
        )
        with torch.no_grad():
            for m in model.modules():
                if isinstance(m, torch.nn.BatchNorm2d):
                    m.running_mean.uniform_(-0.2, 0.2)
                    m.running_var.uniform_(0.5, 2.0)
                    m.weight.uniform_(0.5, 1.5)
                    m.bias.uniform_(-0.1, 0.1)
        G.export(model, os.path.join(args.out, f"{name}.gnw"), name, args.profile, {"random": True})
        write = train_baselines.fixture if baseline else fixture
        write(model, name, args.profile, cfg, os.path.join(args.out, f"{name}.fixture.gnw"), 99 + k)
        print(f"{args.out}/{name}.gnw", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
