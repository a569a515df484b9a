#!/usr/bin/python3
"""bench_python: the Python package's speed and memory, each figure against the C++ loop measured
in the same run (bench_episode of gtl, which renders every step), on one area (area_5b, else the
demo area), one core unless said: Env.step at 80x60 with frame_stack 8 (the compact networks'
input) and at 320x240, VectorEnv(2) against one environment (medians of three alternating runs,
beside gnbench-eval's own scaling from one worker to two), and the resident memory over many
short episodes; and remote.run's cost per step beyond the server's own, against bench_server's C++
remote client over the same episodes (320x240, turning in place, 16 episodes of at most 100 steps,
medians of three alternating runs). The command elsewhere: a constant (0.3 m/s, 0.2 rad/s),
episodes of at most 40 steps.

    scripts/bench python [--maps DIR] [--steps N] [--episodes N] [--json]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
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


class Turn:
    """bench_server's remote client's commands: turning in place."""

    def reset(self, episode_info):
        pass

    def act(self, obs):
        return 0.0, 0.3


def cpp_remote_steps_per_s(area, maps, episodes, steps):
    """bench_server's C++ remote client (320x240, turning in place, random tasks of seed 1)."""
    cmd = [os.path.join(ROOT, "build", "bench_server"), "--area", area, "--json"]
    cmd += ["--tasks", str(episodes), "--remote-episodes", str(episodes), "--renders", "1"]
    cmd += ["--steps", str(steps)]
    cmd += ["--maps", maps] if maps else []
    rows = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return [r for r in rows if r["measure"].startswith("agent steps")][0]["server"]


def python_remote_steps_per_s(area, maps, episodes, steps):
    """The same episodes through gnbench.remote.run, on a server of the same arguments."""
    cmd = [os.path.join(ROOT, "build", "gnbench-server"), "--port", "0", "--workers", "2"]
    cmd += ["--maps", maps] if maps else []
    server = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        line = server.stdout.readline()
        while line and not line.startswith("listening on "):
            line = server.stdout.readline()
        address = line.split()[2]
        kw = dict(server=address, areas=[area], seed=1, depth=(320, 240), name="bench")
        # Warm: bench_server's remote row runs after jobs that loaded the area's scene.
        gnbench.remote.run(Turn(), tasks="random:1", max_steps=1, **kw)
        t = time.perf_counter()
        r = gnbench.remote.run(Turn(), tasks=f"random:{episodes}", max_steps=steps, **kw)
        elapsed = time.perf_counter() - t
    finally:
        server.terminate()
        server.wait(timeout=30)
    return sum(e["steps"] for e in r.episodes) / elapsed


def eval_seconds(maps, area, workers):
    """gnbench-eval's expert on 16 random tasks: the C++ executor's own scaling over workers (the
    machine's), the yardstick for VectorEnv's."""
    cmd = [os.path.join(ROOT, "build", "gnbench-eval"), "--area", area, "--agent", "expert"]
    cmd += ["--tasks", "random:16", "--no-pictures", "--workers", str(workers)]
    cmd += ["--maps", maps] if maps else []
    with tempfile.TemporaryDirectory() as out:
        t = time.perf_counter()
        subprocess.run(cmd + ["--out", out], check=True, capture_output=True)
        return time.perf_counter() - t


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
    ones, twos = [], []
    for _ in range(3):  # alternating, the median of each: this machine's second core varies
        ones.append(vector_steps_per_s(1, args.steps, depth=(80, 60), frame_stack=8, **kw))
        twos.append(vector_steps_per_s(2, args.steps, depth=(80, 60), frame_stack=8, **kw))
    one, two = sorted(ones)[1], sorted(twos)[1]
    eval_scaling = eval_seconds(maps, area, 1) / eval_seconds(maps, area, 2)
    start, end = memory(args.episodes, depth=(80, 60), frame_stack=8, **kw)
    cpps, pys = [], []
    for _ in range(3):  # alternating, the median of each
        cpps.append(cpp_remote_steps_per_s(area, maps, 16, 100))
        pys.append(python_remote_steps_per_s(area, maps, 16, 100))
    cpp_remote, py_remote = sorted(cpps)[1], sorted(pys)[1]
    overhead_ms = 1000 * (1 / py_remote - 1 / cpp_remote)
    rows = [
        ("C++ loop: bench_episode gtl, render every step (baseline)", "steps/s", base, 1.0),
        ("Env.step 80x60, frame_stack 8", "steps/s", compact, compact / base),
        ("Env.step 320x240", "steps/s", full, full / base),
        ("VectorEnv(1) 80x60x8", "steps/s", one, one / base),
        ("VectorEnv(2) 80x60x8, 2 threads", "steps/s", two, two / one),
        (
            "gnbench-eval expert, 2 workers over 1 (the machine's scaling)",
            "x",
            eval_scaling,
            eval_scaling,
        ),
        (f"RSS after 200 episodes / after {args.episodes} more", "MB", start, end / start),
        ("remote: bench_server's C++ client, 320x240 (baseline)", "steps/s", cpp_remote, 1.0),
        (
            "remote: gnbench.remote.run, the same episodes",
            "steps/s",
            py_remote,
            py_remote / cpp_remote,
        ),
        ("remote.run's cost per step beyond the C++ client's", "ms", overhead_ms, float("nan")),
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
        f"bench_python on {area} (ratio: to the baseline; VectorEnv(2) to VectorEnv(1); RSS end to start; remote.run to the C++ client)"
    )
    print(f"{'measure':58s} {'unit':8s} {'value':>10s} {'ratio':>7s}")
    for m, u, v, r in rows:
        print(f"{m:58s} {u:8s} {v:10.1f} {r:7.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
