#!/usr/bin/env python3
"""scripts/bench compare OLD NEW: the episode figures of two builds, in one run, with their ratios.

    scripts/bench compare OLD NEW [--maps DIR] [--runs 3] [--areas area_5b,...] [--identical]

OLD and NEW are git revisions (built from `git archive` into build/compare/SHA/, once, the targets
bench_render, bench_episode and gnbench-eval), or `.` for this checkout's build/. The figures of
OLD and NEW alternate, run after run, so that the machine's drift falls on both alike:

- bench_render: the fast path's median ms per 320x240 frame;
- bench_episode --tasks 20: steps per second, the real-time factor and the agent's ms per step of
  the expert, gtl and graphnav_pf;

each the median of --runs runs, with NEW / OLD (time: OLD / NEW, so above 1 is faster).
With --identical it also runs gnbench-eval --traces (two workers) with both builds on each area's
authors' tasks, for the expert, gtl and graphnav_pf under the default protocol and for the expert
under gnbench's, and compares every file they write (report.json, episodes.csv, traces.csv,
pictures/; not timings.json, the wall times) byte for byte. Exit status 1 when a file differs, 2
on bad input (naming the argument).
"""
import argparse
import filecmp
import json
import os
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGETS = ["bench_render", "bench_episode", "gnbench-eval"]
AGENTS = ["expert", "gtl", "graphnav_pf"]


def die(message):
    """Bad input: the message on stderr, exit status 2."""
    print(message, file=sys.stderr)
    sys.exit(2)


def build(rev):
    """The build folder holding TARGETS for `rev` (`.`: this checkout's, built by scripts/bench)."""
    if rev == ".":
        return os.path.join(ROOT, "build")
    found = subprocess.run(
        ["git", "-C", ROOT, "rev-parse", "--short=12", "--verify", "--quiet", rev + "^{commit}"],
        capture_output=True,
        text=True,
    )
    if found.returncode != 0:
        die(f"compare: {rev!r}: not a commit of this repository (OLD and NEW: a revision or .)")
    sha = found.stdout.strip()
    top = os.path.join(ROOT, "build", "compare", sha)
    src, out = os.path.join(top, "src"), os.path.join(top, "build")
    if all(os.path.exists(os.path.join(out, t)) for t in TARGETS):
        return out
    shutil.rmtree(src, ignore_errors=True)
    os.makedirs(src)
    archive = subprocess.Popen(["git", "-C", ROOT, "archive", sha], stdout=subprocess.PIPE)
    subprocess.run(["tar", "-x", "-C", src], stdin=archive.stdout, check=True)
    archive.wait()
    print(f"compare: building {rev} ({sha}) into {out}", file=sys.stderr)
    log = open(os.path.join(top, "build.log"), "w")
    subprocess.run(
        ["cmake", "-S", src, "-B", out, "-DCMAKE_BUILD_TYPE=Release"], check=True, stdout=log
    )
    subprocess.run(["cmake", "--build", out, "-j2", "--target"] + TARGETS, check=True, stdout=log)
    return out


def json_lines(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def figures(bindir, maps, area):
    """One run's figures of one build: {name: value}."""
    yaml = os.path.join(maps, area + ".yaml")
    f = {}
    render = [os.path.join(bindir, "bench_render"), "--yaml", yaml, "--poses", "100", "--json"]
    for j in json_lines(render):
        f["depth ms"] = j["fast_ms_median"]
    for agent in AGENTS:
        cmd = [os.path.join(bindir, "bench_episode"), "--yaml", yaml, "--agent", agent]
        for j in json_lines(cmd + ["--tasks", "20", "--json"]):
            if j["render_every_step"] and agent == "expert":
                continue
            f[f"{agent} realtime x"] = j["realtime_factor"]
            f[f"{agent} agent ms"] = j["agent_ms"]
    return f


def compare_figures(old, new, maps, areas, runs):
    for area in areas:
        samples = {"old": [], "new": []}
        for _ in range(runs):
            samples["old"].append(figures(old, maps, area))
            samples["new"].append(figures(new, maps, area))
        print(f"\n{area}: median of {runs} runs, OLD and NEW alternating")
        print(f"{'figure':<24} {'OLD':>10} {'NEW':>10} {'ratio':>7}")
        for name in samples["old"][0]:
            o = statistics.median(s[name] for s in samples["old"])
            n = statistics.median(s[name] for s in samples["new"])
            faster = n / o if name.endswith(" x") else o / n
            print(f"{name:<24} {o:>10.4g} {n:>10.4g} {faster:>6.2f}x")
        sys.stdout.flush()


def run_eval(bindir, maps, area, agent, protocol, out):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [os.path.join(bindir, "gnbench-eval"), "--maps", maps, "--area", area, "--agent", agent]
    cmd += ["--tasks", "authors", "--workers", "2", "--traces", "--out", out]
    cmd += ["--protocol", protocol]
    subprocess.run(cmd, check=True, capture_output=True)


SKIP = {"timings.json"}  # wall times: the one file that differs from run to run


def differing(a, b):
    """Files under a and b (but SKIP) that differ or exist on one side only."""
    bad = []
    for top, _, files in os.walk(a):
        for f in files:
            if f in SKIP:
                continue
            pa = os.path.join(top, f)
            pb = os.path.join(b, os.path.relpath(pa, a))
            if not os.path.exists(pb) or not filecmp.cmp(pa, pb, shallow=False):
                bad.append(os.path.relpath(pa, a))
    for top, _, files in os.walk(b):
        for f in files:
            if not os.path.exists(os.path.join(a, os.path.relpath(os.path.join(top, f), b))):
                bad.append(os.path.relpath(os.path.join(top, f), b))
    return bad


def compare_outputs(old, new, maps, areas):
    work = os.path.join(ROOT, "build", "compare", "outputs")
    print(f"\n{'area':<8} {'agent':<12} {'protocol':<9} {'files':>5} {'episodes':>8}  identical")
    failed = False
    for area in areas:
        runs = [(a, "authors") for a in AGENTS] + [("expert", "gnbench")]
        for agent, protocol in runs:
            outs = [os.path.join(work, side, area, agent, protocol) for side in ("old", "new")]
            run_eval(old, maps, area, agent, protocol, outs[0])
            run_eval(new, maps, area, agent, protocol, outs[1])
            bad = differing(*outs)
            files = sum(len(f) for _, _, f in os.walk(outs[0]))
            with open(os.path.join(outs[0], "report.json")) as f:
                episodes = json.load(f)["summary"]["episodes"]
            verdict = "yes" if not bad else "NO: " + ", ".join(sorted(bad)[:5])
            failed = failed or bool(bad)
            print(f"{area:<8} {agent:<12} {protocol:<9} {files:>5} {episodes:>8}  {verdict}")
            sys.stdout.flush()
    return failed


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--maps", default=os.path.join(ROOT, "..", "shared", "graphnav-maps"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--areas", default="area_5b", help="areas of the figures (comma-separated)")
    ap.add_argument("--identical", action="store_true", help="also compare gnbench-eval's files")
    ap.add_argument("--identical-areas", default="area_1,area_3,area_5b,area_6")
    ap.add_argument("--no-figures", action="store_true", help="only the byte comparison")
    a = ap.parse_args()
    if a.runs < 1:
        die(f"compare: --runs: {a.runs}: at least 1")
    for area in a.areas.split(",") + a.identical_areas.split(","):
        if not os.path.exists(os.path.join(a.maps, area + ".yaml")):
            die(f"compare: {os.path.join(a.maps, area + '.yaml')}: no such area bundle")
    old, new = build(a.old), build(a.new)
    if not a.no_figures:
        compare_figures(old, new, a.maps, a.areas.split(","), a.runs)
    if a.identical and compare_outputs(old, new, a.maps, a.identical_areas.split(",")):
        sys.exit(1)


if __name__ == "__main__":
    main()
