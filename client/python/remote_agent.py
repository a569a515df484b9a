#!/usr/bin/python3
"""A remote agent for gnbench-server, in Python, on gnbench.remote.run: it benchmarks a simple
depth-based policy.

The policy only looks at the depth: drive towards the most open direction, slow down near
obstacles, turn in place when blocked. It ignores the plan, so it scores little; it is the place
to put your own agent. Its observations are those of gnbench.make's environment (docs/python.md),
so the same policy object trains and runs there too.

    scripts/build                      # the gnbench package, into build/python
    client/python/remote_agent.py --server 127.0.0.1:PORT --area demo --tasks random:3

The token, where the server asks for one, comes from GNBENCH_TOKEN. Exit codes: 0 the run
finished, 2 the server refused it, 3 unreachable.
"""
import argparse
import os
import sys

import numpy as np


class OpenSpacePolicy:
    """(v, w) from the newest depth frame: steer to the most open third, stop and turn when
    blocked."""

    def reset(self, episode_info):
        plan = " ".join(episode_info["plan"])
        print(
            f"episode {episode_info['episode']}: task {episode_info['task_id']} on "
            f"{episode_info['area']}, plan {plan}",
            flush=True,
        )

    def act(self, obs):
        d = obs["depth"][-1]
        h, w = d.shape
        band = d[3 * h // 8 : h // 2]  # just above the horizon: walls and furniture, no floor
        left, centre, right = (
            float(np.percentile(band[:, c0:c1], 10))
            for c0, c1 in ((0, w // 3), (w // 3, 2 * w // 3), (2 * w // 3, w))
        )
        if centre < 0.6:
            return 0.0, 1.0 if left > right else -1.0
        v = max(0.1, min(0.4, 0.4 * (centre - 0.5)))
        return v, 0.8 * max(-1.0, min(1.0, (left - right) / 3.5))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--server",
        default=os.environ.get("GNBENCH_SERVER", "127.0.0.1:50051"),
        help="HOST:PORT (default: $GNBENCH_SERVER, else 127.0.0.1:50051)",
    )
    ap.add_argument("--area", action="append", default=None, help="repeatable; default demo")
    ap.add_argument("--tasks", default="random:3", help="authors | random:N")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-steps", type=int, default=0)
    ap.add_argument("--width", type=int, default=160)
    ap.add_argument("--height", type=int, default=120)
    ap.add_argument("--name", default="python-depth-policy", help="the agent's name in reports")
    ap.add_argument("--suite", help="a leaderboard submission to this suite's --split")
    ap.add_argument("--split", help="with --suite: the split (val, test)")
    ap.add_argument(
        "--entry", help="with --suite: the method's name in the standings (default --name)"
    )
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument(
        "--package",
        default=os.path.join(here, "..", "..", "build", "python"),
        help="the folder holding the gnbench package (default: build/python)",
    )
    args = ap.parse_args()
    if args.suite and not args.split:
        ap.error("--split: needed with --suite")
    sys.path.insert(0, args.package)
    import gnbench

    try:
        result = gnbench.remote.run(
            OpenSpacePolicy(),
            server=args.server,
            areas=args.area or ["demo"],
            tasks=args.tasks,
            seed=args.seed,
            max_steps=args.max_steps,
            depth=(args.width, args.height),
            suite=args.suite,
            split=args.split,
            entry={"name": args.entry or args.name},
            name=args.name,
            token=os.environ.get("GNBENCH_TOKEN"),
        )
    except gnbench.Error as e:
        print(f"remote_agent.py: {e}", file=sys.stderr)
        return 3 if e.code == "UNAVAILABLE" else 2
    print(f"job {result.job}: {len(result.episodes)} episodes")
    for e in result.episodes:
        print(
            f"  result: task {e['task_id']} {e['outcome']} after {e['steps']} steps ({e['reason']})"
        )
    s = result.summary
    print(f"{s['state']}: success {s['successes']}/{s['total']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
