#!/usr/bin/env python3
"""scripts/bench replay: what replays and films cost.

1. Films: gnbench-eval on the demo area's 24 tasks, one worker, with and without --video, for the
   expert, gtl and graphnav_pf: the films' seconds per second of the episodes' own run time
   (gnbench-eval's own figure) and the whole run's wall time, both ways.
2. The page: a replay of a long episode (the first of at least 600 steps of a GTL submission to
   graphnav-v1's val split when the shared maps are there, else demo-v1's longest) opened in
   headless Chromium: seconds from navigation to the drawn marker, median of five, against the
   submission page's own load in the same run.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build")
os.environ.setdefault("GNBENCH_BINARY_DIR", BIN)
os.environ.setdefault("GNBENCH_SOURCE_DIR", ROOT)
sys.path.insert(0, os.path.join(ROOT, "tests", "web"))
import browser_test as bt  # noqa: E402
import replay_test as rt  # noqa: E402
from browser_test import pb, rpc  # noqa: E402
import grpc  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402


def films(tmp):
    rows = []
    for agent in ("expert", "gtl", "graphnav_pf"):
        walls, ratio = [], None
        for video in (False, True):
            out = os.path.join(tmp, f"{agent}-{video}")
            cmd = [os.path.join(BIN, "gnbench-eval"), "--area", "demo", "--agent", agent,
                   "--tasks", "authors", "--no-pictures", "--out", out]  # fmt: skip
            t = time.time()
            text = subprocess.run(cmd + (["--video"] if video else []), check=True,
                                  capture_output=True, text=True).stdout  # fmt: skip
            walls.append(time.time() - t)
            m = re.search(r"([0-9.]+) s of films per second of episodes", text)
            if m:
                ratio = float(m.group(1))
        rows.append((agent, walls[0], walls[1], ratio))
    print("| agent | run s | run --video s | wall ratio | film s per episode s |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for agent, a, b, r in rows:
        print(f"| {agent} | {a:.2f} | {b:.2f} | {b / a:.2f} | {r:.2f} |")


def page(tmp, maps):
    args = ["--maps", maps] if os.path.isdir(maps) else []
    out = open(os.path.join(tmp, "server.out"), "w+")
    server = subprocess.Popen(
        [os.path.join(BIN, "gnbench-server"), "--port", "0", "--http-port", "0", "--workers", "2",
         "--db", os.path.join(tmp, "jobs.sqlite")] + args, stdout=out, stderr=subprocess.DEVNULL)  # fmt: skip
    driver = None
    try:
        addrs = {}
        while len(addrs) < 2:
            time.sleep(0.2)
            out.seek(0)
            for line in out.read().splitlines():
                for key in ("http on ", "listening on "):
                    if line.startswith(key):
                        addrs[key] = line.split()[2]
        board = rpc.LeaderboardStub(grpc.insecure_channel(addrs["listening on "]))
        suite = "graphnav-v1" if args else "demo-v1"
        q = pb.SubmitEntryRequest(suite=suite, split="val", agent="gtl", entry=pb.Entry(name="GTL"))
        sid = board.Submit(q).submission.job.id
        g = bt.wait_done(board, sid)
        report = g.report
        steps = [int(r.split(",")[10]) for r in report.csv.splitlines()[1:]]
        n = next(
            (i for i, s in enumerate(steps) if s >= 600),
            max(range(len(steps)), key=steps.__getitem__),
        )
        base = f"http://{addrs['http on ']}"
        driver = bt.chromium()

        def timed(route, ready):
            driver.get(base + "/#/")
            WebDriverWait(driver, 60).until(
                lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-loaded")
            )
            t = time.time()
            driver.get(base + "/" + route)
            WebDriverWait(driver, 60).until(ready)
            return time.time() - t

        replay = [
            timed(
                f"#/replay/{sid}/{n}",
                lambda d: d.find_elements(By.CSS_SELECTOR, "#robot[data-step]"),
            )
            for _ in range(5)
        ]
        sub = [
            timed(f"#/submission/{sid}", lambda d: d.find_elements(By.ID, "gallery"))
            for _ in range(5)
        ]
        print(f"\n{suite} val, GTL, episode {n}: {steps[n]} steps")
        print("| page | median s | max s |")
        print("| --- | ---: | ---: |")
        print(
            f"| replay of episode {n} ({steps[n]} steps) | {statistics.median(replay):.3f} | {max(replay):.3f} |"
        )
        print(
            f"| submission page ({len(steps)} episodes, gallery) | {statistics.median(sub):.3f} | {max(sub):.3f} |"
        )
    finally:
        if driver:
            driver.quit()
        server.terminate()
        server.wait(timeout=30)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--maps", default=os.path.join(ROOT, "..", "shared", "graphnav-maps"))
    p.add_argument("--page-only", action="store_true", help="skip the films' part")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if not a.page_only:
            films(tmp)
        page(tmp, a.maps)


if __name__ == "__main__":
    main()
