#!/usr/bin/env python3
"""scripts/bench repair OLD NEW: the builder's repair (gnbench-maps topo) of two builds, in one run.

    scripts/bench repair OLD NEW [--maps DIR] [--areas area_3,area_5b] [--threads 1,2]

OLD and NEW are git revisions (built as scripts/bench compare builds them, with gnbench-maps), or
`.` for this checkout's build/. On each area, `gnbench-maps topo AREA.yaml` (the default repair,
robust) runs with OLD (with its default threads: OLD may have no --threads) and then with NEW at
each --threads count. Each row: the wall seconds, the peak resident memory, the check's problems
before and after the repair, and whether the repaired graph and the printed report are byte for
byte the OLD build's (the repair's output must not depend on the build or the threads). Exit
status 1 when an output differs, 2 on bad input (naming the argument).
"""
import argparse
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_compare  # noqa: E402  (the builds of revisions)

ROOT = bench_compare.ROOT


def run_topo(bindir, yaml, out, threads):
    """(seconds, peak RSS in MiB, graph bytes, report lines) of one gnbench-maps topo run."""
    graph = os.path.join(out, "graph.json")
    cmd = [os.path.join(bindir, "gnbench-maps"), "topo", yaml, "-o", graph]
    if threads is not None:
        cmd += ["--threads", str(threads)]
    log, err = os.path.join(out, "topo.txt"), os.path.join(out, "topo.err")
    t0 = time.monotonic()
    with open(log, "w") as lo, open(err, "w") as le:
        proc = subprocess.Popen(cmd, stdout=lo, stderr=le)
        _, status, usage = os.wait4(proc.pid, 0)  # the child's own peak RSS
        proc.returncode = os.waitstatus_to_exitcode(status)
    seconds = time.monotonic() - t0
    if proc.returncode != 0:
        sys.exit(f"repair: {' '.join(cmd)} failed ({proc.returncode}): {open(err).read().strip()}")
    rss = usage.ru_maxrss / 1024
    stdout = open(log).read()
    with open(graph, "rb") as f:
        data = f.read()
    # The report without the line naming the output file (the paths differ).
    report = [line for line in stdout.splitlines() if not line.startswith("wrote ")]
    return seconds, rss, data, report


def problems(report):
    """The check's problem counts before and after, from the printed report."""
    counts = [re.search(r": (\d+) problems", line) for line in report]
    found = [int(m.group(1)) for m in counts if m]
    return f"{found[0]} -> {found[-1]}" if len(found) >= 2 else "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--maps", default=os.path.join(ROOT, "..", "shared", "graphnav-maps"))
    ap.add_argument("--areas", default="area_3,area_5b")
    ap.add_argument("--threads", default="1,2", help="NEW's --threads counts (comma-separated)")
    a = ap.parse_args()
    try:
        threads = [int(t) for t in a.threads.split(",")]
    except ValueError:
        bench_compare.die(f"repair: --threads: {a.threads!r}: give counts such as 1,2")
    if any(t < 1 for t in threads):
        bench_compare.die(f"repair: --threads: {a.threads!r}: each at least 1")
    for area in a.areas.split(","):
        if not os.path.exists(os.path.join(a.maps, area + ".yaml")):
            bench_compare.die(
                f"repair: {os.path.join(a.maps, area + '.yaml')}: no such area bundle"
            )
    bench_compare.TARGETS[:] = ["gnbench-maps"]  # the only target this bench runs
    old, new = bench_compare.build(a.old), bench_compare.build(a.new)
    work = os.path.join(ROOT, "build", "compare", "repair")
    os.makedirs(work, exist_ok=True)
    print(
        f"{'area':<8} {'build':<5} {'threads':>7} {'seconds':>8} {'ratio':>6} {'RSS MiB':>8} "
        f"{'problems':>12}  same as OLD"
    )
    differ = False
    for area in a.areas.split(","):
        yaml = os.path.join(a.maps, area + ".yaml")
        base = run_topo(old, yaml, work, None)
        print(
            f"{area:<8} {'OLD':<5} {'-':>7} {base[0]:>8.1f} {1:>5.2f}x {base[1]:>8.0f} "
            f"{problems(base[3]):>12}  -"
        )
        sys.stdout.flush()
        for t in threads:
            r = run_topo(new, yaml, work, t)
            same = r[2] == base[2] and r[3] == base[3]
            differ = differ or not same
            print(
                f"{area:<8} {'NEW':<5} {t:>7} {r[0]:>8.1f} {base[0] / r[0]:>5.2f}x {r[1]:>8.0f} "
                f"{problems(r[3]):>12}  {'yes' if same else 'NO'}"
            )
            sys.stdout.flush()
    sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()
