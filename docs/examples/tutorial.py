#!/usr/bin/python3
"""The Python tutorial (docs/python.md, "Tutorial"), five steps:
  1. generate a small dataset with gnbench-dataset;
  2. train a small behaviour-cloning policy in PyTorch on the CPU;
  3. evaluate it in gnbench.make on the demo area against the open-space example policy;
  4. run one DAgger round with gnbench.agents.make("expert") as the teacher;
  5. submit the policy to demo-v1's val split with gnbench.remote.run.

    docs/examples/tutorial.py --out build/tutorial                # minutes on 2 cores
    docs/examples/tutorial.py --out build/tutorial --small        # what CTest runs (seconds)
    docs/examples/tutorial.py --out build/tutorial --server HOST:PORT   # step 5 on your server

Without --server, step 5 starts a gnbench-server of its own on a free loopback port.
"""
import argparse
import os
import signal
import subprocess
import sys
import time

import numpy as np
import torch

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("GNBENCH_BINARY_DIR") or os.path.join(ROOT, "build")
sys.path.insert(0, os.path.join(BIN, "python"))
sys.path.insert(0, os.path.join(ROOT, "client", "python"))
import gnbench  # noqa: E402
from remote_agent import OpenSpacePolicy  # noqa: E402  (the example remote agent's policy)

STACK, W, H = 4, 80, 60


# ---------------------------------------------------------------- 1. a dataset
def generate_dataset(out, trajectories, seed):
    """The noisy expert's trajectories on the demo area (gnbench-dataset; --maps for others)."""
    subprocess.run(
        [
            os.path.join(BIN, "gnbench-dataset"),
            "--areas",
            "demo",
            "--trajectories",
            str(trajectories),
            "--seed",
            str(seed),
            "--width",
            str(W),
            "--height",
            str(H),
            "--out",
            out,
        ],
        check=True,
        capture_output=True,
    )
    return gnbench.data.TrajectoryDataset(out, frame_stack=STACK)


# ---------------------------------------------------------------- 2. behaviour cloning
class Net(torch.nn.Module):
    """Depth stack and the plan's first behaviour in, (v, w) out."""

    def __init__(self):
        super().__init__()
        self.conv = torch.nn.Sequential(
            torch.nn.Conv2d(STACK, 16, 5, stride=2),
            torch.nn.ReLU(),
            torch.nn.Conv2d(16, 32, 5, stride=2),
            torch.nn.ReLU(),
            torch.nn.Conv2d(32, 32, 3, stride=2),
            torch.nn.ReLU(),
            torch.nn.AdaptiveAvgPool2d((3, 4)),
            torch.nn.Flatten(),
        )
        self.head = torch.nn.Sequential(
            torch.nn.Linear(32 * 12 + 5, 64), torch.nn.ReLU(), torch.nn.Linear(64, 2)
        )

    def forward(self, depth, behavior):
        b = torch.nn.functional.one_hot(behavior.clamp(min=0), 5).float()
        return self.head(torch.cat([self.conv(depth / 3.5), b], 1))


def train(net, samples, steps, seed):
    """Adam on the MSE of (v, w), batches of 32; samples: (depth, behaviour, velocity) items."""
    g = torch.Generator().manual_seed(seed)
    loader = torch.utils.data.DataLoader(samples, batch_size=32, shuffle=True, generator=g)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    done, losses = 0, []
    while done < steps:
        for depth, behavior, velocity in loader:
            loss = torch.nn.functional.mse_loss(net(depth, behavior), velocity)
            opt.zero_grad()
            loss.backward()
            opt.step()
            losses.append(float(loss))
            done += 1
            if done >= steps:
                break
    return losses


class ClonedPolicy:
    """The trained network as a policy: reset(episode_info) and act(obs), as remote.run wants."""

    def __init__(self, net):
        self.net = net.eval()

    def reset(self, episode_info=None):
        pass

    def act(self, obs):
        with torch.no_grad():
            depth = torch.from_numpy(obs["depth"])[None]
            behavior = torch.tensor([int(obs["plan_behaviors"][0])])
            v, w = self.net(depth, behavior)[0].tolist()
        return v, w


# ---------------------------------------------------------------- 3. evaluation
def evaluate(policy, episodes):
    """Success rate and mean plan completion over the demo area's first tasks."""
    env = gnbench.make(area="demo", depth=(W, H), frame_stack=STACK)
    successes, completion = 0, 0.0
    for task in env.task_ids()[:episodes]:
        obs, info = env.reset(options={"task_id": task})
        policy.reset(env.episode_info)  # what remote.run hands it
        while True:
            obs, _, terminated, truncated, info = env.step(policy.act(obs))
            if terminated or truncated:
                break
        successes += info["outcome"] == "success"
        completion += info["max_index"] / (info["plan_length"] - 1)
    return successes / episodes, completion / episodes


# ---------------------------------------------------------------- 4. DAgger
def dagger_round(policy, episodes):
    """The learner drives; the expert, bound to the same privileged environment, labels every
    frame it visits. The learner sees only what an unprivileged environment gives."""
    env = gnbench.make(area="demo", depth=(W, H), frame_stack=STACK, privileged=True)
    expert = gnbench.agents.make("expert", env)
    samples = []
    for task in env.task_ids()[:episodes]:
        obs, info = env.reset(options={"task_id": task})
        while True:
            label = np.asarray(expert.act(obs), np.float32)
            samples.append((obs["depth"], int(obs["plan_behaviors"][0]), label))
            obs, _, terminated, truncated, info = env.step(policy.act(obs))
            if terminated or truncated:
                break
    return samples


# ---------------------------------------------------------------- 5. a leaderboard submission
def submit(policy, server):
    """The policy's run of demo-v1's val split, ranked on the server's leaderboard."""
    result = gnbench.remote.run(
        policy,
        server=server,
        suite="demo-v1",
        split="val",
        entry={"name": "tutorial BC"},
        name="tutorial-bc",
        depth=(W, H),
        frame_stack=STACK,
    )
    rows = gnbench.Client(server).standings("demo-v1", "val")
    return result, rows


def start_server(out):
    log = open(os.path.join(out, "server.out"), "w")
    p = subprocess.Popen(
        [os.path.join(BIN, "gnbench-server"), "--port", "0", "--workers", "1"],
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    for _ in range(300):
        with open(log.name) as f:
            lines = [line for line in f if line.startswith("listening on ")]
        if lines:
            return p, lines[0].split()[2]
        time.sleep(0.1)
    p.kill()
    raise SystemExit("tutorial: the server did not start")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--small", action="store_true", help="CTest's counts: seconds, not minutes")
    ap.add_argument("--server", help="step 5's server (default: one started here)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    torch.manual_seed(0)
    trajectories, steps, episodes = (4, 60, 3) if args.small else (60, 3000, 24)
    data = generate_dataset(os.path.join(args.out, "data"), trajectories, seed=1)
    print(f"1. dataset: {len(data.files)} trajectories, {len(data)} frames")
    net = Net()
    losses = train(net, data, steps, seed=0)
    print(f"2. trained {steps} batches: MSE {losses[0]:.4f} -> {np.mean(losses[-10:]):.4f}")
    policy = ClonedPolicy(net)
    sr, pc = evaluate(policy, episodes)
    base_sr, base_pc = evaluate(OpenSpacePolicy(), episodes)
    print(
        f"3. on {episodes} demo tasks: BC SR {100 * sr:.1f} % PC {100 * pc:.1f} %; open-space "
        f"example SR {100 * base_sr:.1f} % PC {100 * base_pc:.1f} %"
    )
    relabelled = dagger_round(policy, episodes)
    net.train()
    train(net, torch.utils.data.ConcatDataset([data, relabelled]), steps, seed=1)
    sr2, pc2 = evaluate(ClonedPolicy(net), episodes)
    print(
        f"4. DAgger: {len(relabelled)} frames labelled by the expert; SR {100 * sr2:.1f} % "
        f"PC {100 * pc2:.1f} %"
    )
    server, proc = args.server, None
    if not server:
        proc, server = start_server(args.out)
    try:
        result, rows = submit(ClonedPolicy(net), server)
        mine = [r for r in rows if r["job"]["id"] == result.job]
        print(
            f"5. demo-v1 val: job {result.job}, {result.summary['successes']} of "
            f"{result.summary['total']} succeeded; rank {mine[0]['rank'] if mine else '-'} of "
            f"{len(rows)}"
        )
    finally:
        if proc:
            proc.send_signal(signal.SIGTERM)
            proc.wait(timeout=30)
    return 0


if __name__ == "__main__":
    sys.exit(main())
