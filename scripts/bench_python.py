#!/usr/bin/python3
"""bench_python: the Python package's speed and memory, each figure against the C++ loop measured
in the same run (bench_episode of gtl, which renders every step), on one area (area_5b, else the
demo area), one core unless said: Env.step at 80x60 with frame_stack 8 (the compact networks'
input) and at 320x240, VectorEnv(2) against one environment, and the resident memory over many
short episodes. The command: a constant (0.3 m/s, 0.2 rad/s), episodes of at most 40 steps.

    scripts/bench python [--maps DIR] [--steps N] [--episodes N] [--json]
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import gnbench  # noqa: E402


def cpp_steps_per_s(yaml):
    out = subprocess.run(
        [
            os.path.join(ROOT, "build", "bench_episode"),
            "--yaml",
            yaml,
            "--agent",
            "gtl",
            "--tasks",
            "10",
            "--json",
        ],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    rows = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    return [r for r in rows if r["render_every_step"]][0]["steps_per_s"]


def env_steps_per_s(steps, **kw):
    env = gnbench.make(max_steps=40, **kw)
    env.reset()
    a = np.array([0.3, 0.2])
    t = time.perf_counter()
    for _ in range(steps):
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    return steps / (time.perf_counter() - t)


def vector_steps_per_s(n, steps, **kw):
    vec = gnbench.VectorEnv(n, max_steps=40, threads=n, **kw)
    vec.reset()
    a = np.tile([0.3, 0.2], (n, 1))
    t = time.perf_counter()
    for _ in range(steps // n):
        vec.step(a)
    return (steps // n) * n / (time.perf_counter() - t)


def rss_mb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024


def memory(episodes, **kw):
    env = gnbench.make(max_steps=5, **kw)
    a = np.array([0.3, 0.2])

    def run(k):
        for _ in range(k):
            env.reset()
            for _ in range(5):
                _, _, term, trunc, _ = env.step(a)
                if term or trunc:
                    break

    run(200)  # warm
    start = rss_mb()
    run(episodes)
    return start, rss_mb()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default=os.path.join(ROOT, "..", "shared", "graphnav-maps"))
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--episodes", type=int, default=10000)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    area, maps = "area_5b", args.maps
    if not os.path.exists(os.path.join(maps, "area_5b.yaml")):
        area, maps = "demo", None
    yaml = os.path.join(maps, "area_5b.yaml") if maps else os.path.join(ROOT, "maps/demo/demo.yaml")
    kw = dict(maps=maps, area=area)
    base = cpp_steps_per_s(yaml)
    compact = env_steps_per_s(args.steps, depth=(80, 60), frame_stack=8, **kw)
    full = env_steps_per_s(args.steps, depth=(320, 240), frame_stack=1, **kw)
    one = vector_steps_per_s(1, args.steps, depth=(80, 60), frame_stack=8, **kw)
    two = vector_steps_per_s(2, args.steps, depth=(80, 60), frame_stack=8, **kw)
    start, end = memory(args.episodes, depth=(80, 60), frame_stack=8, **kw)
    rows = [
        ("C++ loop: bench_episode gtl, render every step (baseline)", "steps/s", base, 1.0),
        ("Env.step 80x60, frame_stack 8", "steps/s", compact, compact / base),
        ("Env.step 320x240", "steps/s", full, full / base),
        ("VectorEnv(1) 80x60x8", "steps/s", one, one / base),
        ("VectorEnv(2) 80x60x8, 2 threads", "steps/s", two, two / one),
        (f"RSS after 200 episodes / after {args.episodes} more", "MB", start, end / start),
    ]
    if args.json:
        print(
            json.dumps(
                {
                    "area": area,
                    "rows": [dict(zip(("measure", "unit", "value", "ratio"), r)) for r in rows],
                },
                indent=1,
            )
        )
        return 0
    print(
        f"bench_python on {area} (ratio: to the baseline; VectorEnv(2) to VectorEnv(1); RSS end to start)"
    )
    print(f"{'measure':58s} {'unit':8s} {'value':>10s} {'ratio':>7s}")
    for m, u, v, r in rows:
        print(f"{m:58s} {u:8s} {v:10.1f} {r:7.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
