#!/usr/bin/env python3
"""Replays, the failure gallery and films against a real gnbench-server, in headless Chromium.

A GTL submission to demo-v1's public split and an expert one to its hidden split run on a server;
gnbench-eval runs the same request (--traces --video --html). Checks that:
- the replay page opened at ?step=K puts the robot marker (id="robot") at traces.csv's pose of
  step K, the step button and the arrow keys move it to K+1 and back, and the depth panel's
  picture is, pixel for pixel, `gnbench render --preview` at that pose;
- the gallery lists every failed episode under its cause, and its link opens the replay at the
  failing step;
- the hidden split's replay, map, depth, gallery and film are refused (403, PERMISSION_DENIED);
- every film of gnbench-eval --video and gnbench replay is H.264 of 800x450 with a frame a step
  at 5 fps (20 fps with --video-speed 4);
- the offline index.html opens from file:// and replays, with 80x60 previews equal to
  `gnbench render --width 80 --height 60 --preview`.
Screenshot: build/replay.png.
"""
import csv
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import browser_test as bt  # noqa: E402
from browser_test import BIN, check, fail, get, pb, rpc  # noqa: E402
import grpc  # noqa: E402
from PIL import Image  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

SRC = os.environ["GNBENCH_SOURCE_DIR"]
DEMO = os.path.join(SRC, "maps", "demo")


def hidden_maps(tmp):
    """The demo bundle as the operator's hidden area "annex", with its tasks."""
    d = os.path.join(tmp, "hidden")
    os.makedirs(d)
    for f in ("demo.png", "demo.mat", "demo_graph_v1.json"):
        shutil.copy(os.path.join(DEMO, f), d)
    shutil.copy(os.path.join(DEMO, "demo.yaml"), os.path.join(d, "annex.yaml"))
    tasks = open(os.path.join(DEMO, "demo_tasks.json")).read()
    open(os.path.join(d, "annex_tasks.json"), "w").write(
        tasks.replace('"area": "demo"', '"area": "annex"', 1)
    )
    return d


def start_server(tmp):
    out = open(os.path.join(tmp, "server.out"), "w+")
    server = subprocess.Popen(
        [os.path.join(BIN, "gnbench-server"), "--port", "0", "--http-port", "0", "--workers", "2",
         "--db", os.path.join(tmp, "jobs.sqlite"), "--hidden-maps", hidden_maps(tmp)],
        stdout=out, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    addrs = {}
    for _ in range(600):
        out.seek(0)
        for line in out.read().splitlines():
            for key in ("http on ", "listening on "):
                if line.startswith(key):
                    addrs[key] = line.split()[2]
        if len(addrs) == 2:
            return server, addrs["listening on "], addrs["http on "]
        time.sleep(0.1)
    server.terminate()
    fail("the server did not print its addresses")


def traces(path):
    """traces.csv's step rows by (task id, step)."""
    rows = {}
    for r in csv.DictReader(open(path)):
        if r["v"] != "":
            rows[(int(r["task_id"]), int(r["step"]))] = r
    return rows


def probe(path):
    out = subprocess.run(
        ["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
         "stream=codec_name,width,height,nb_read_frames,r_frame_rate", "-of", "json", path],
        capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    s = json.loads(out)["streams"][0]
    return s["codec_name"], s["width"], s["height"], int(s["nb_read_frames"]), s["r_frame_rate"]


def render(grpc_addr, pose, out, size=None):
    """`gnbench render demo --pose ... --preview` as RGB bytes."""
    cmd = [os.path.join(BIN, "gnbench"), "--server", grpc_addr, "render", "demo", "--pose",
           ",".join(repr(v) for v in pose), "-o", out + ".mm.png", "--preview", out]  # fmt: skip
    if size:
        cmd += ["--width", str(size[0]), "--height", str(size[1])]
    subprocess.run(cmd, check=True, capture_output=True)
    return Image.open(out).convert("RGB").tobytes()


# The RGB bytes of an <img> or <canvas>, read through a canvas of its natural size.
PIXELS = """
const e = arguments[0], w = e.naturalWidth || e.width, h = e.naturalHeight || e.height;
const c = document.createElement("canvas"); c.width = w; c.height = h;
const g = c.getContext("2d"); g.drawImage(e, 0, 0);
const d = g.getImageData(0, 0, w, h).data;
let out = "";
for (let i = 0; i < d.length; i += 4) out += String.fromCharCode(d[i], d[i + 1], d[i + 2]);
return [w, h, btoa(out)];
"""


def pixels(driver, element):
    import base64

    w, h, data = driver.execute_script(PIXELS, element)
    return w, h, base64.b64decode(data)


def marker(driver):
    r = driver.find_element(By.ID, "robot")
    return (
        int(r.get_attribute("data-step")),
        float(r.get_attribute("data-x")),
        float(r.get_attribute("data-y")),
    )


def check_marker(driver, rows, task, k, what):
    step, x, y = marker(driver)
    row = rows[(task, k)]
    check(step == k, f"{what}: the marker shows step {step}, not {k}")
    check(abs(x - float(row["x"])) < 1e-9 and abs(y - float(row["y"])) < 1e-9,
          f"{what}: marker at ({x}, {y}), traces.csv has ({row['x']}, {row['y']})")  # fmt: skip


def run_eval(out):
    """The split's request (demo-v1 val: authors tasks and protocol, fatal contacts, seed 0)."""
    subprocess.run(
        [os.path.join(BIN, "gnbench-eval"), "--area", "demo", "--agent", "gtl", "--tasks",
         "authors", "--protocol", "authors", "--contacts", "fatal", "--seed", "0", "--traces",
         "--no-pictures", "--video", "--html", "--workers", "2", "--out", out],
        check=True, capture_output=True,
    )  # fmt: skip
    return json.load(open(os.path.join(out, "report.json")))["episodes"]


def check_films(out, episodes, grpc_addr, sid, board_failed):
    for e in episodes:
        film = os.path.join(out, "videos", f"episode_{e['task_id']}.mp4")
        got = probe(film)
        check(got == ("h264", 800, 450, e["steps"], "5/1"), f"{film}: {got}, {e['steps']} steps")
    n = board_failed[0]
    film = os.path.join(out, "replay.mp4")
    gnbench = os.path.join(BIN, "gnbench")
    subprocess.run([gnbench, "--server", grpc_addr, "replay", sid, str(n), "-o", film,
                    "--speed", "4"], check=True, capture_output=True)  # fmt: skip
    got = probe(film)
    check(got == ("h264", 800, 450, episodes[n]["steps"], "20/1"), f"gnbench replay: {got}")


def check_replay_page(driver, load, base, sid, rows, episodes, grpc_addr, tmp):
    n = next(i for i, e in enumerate(episodes) if e["outcome"] != "success")
    task, k = episodes[n]["task_id"], episodes[n]["steps"] // 2
    load(f"#/replay/{sid}/{n}?step={k}")
    check_marker(driver, rows, task, k, "?step=K")
    depth = driver.find_element(By.ID, "depth")
    WebDriverWait(driver, 30).until(
        lambda d: d.execute_script(
            "return arguments[0].complete && arguments[0].naturalWidth", depth
        )
    )
    row = rows[(task, k)]
    want = render(grpc_addr, (float(row["x"]), float(row["y"]), float(row["yaw"])), f"{tmp}/k.png")
    check(pixels(driver, depth) == (320, 240, want), "the depth panel is not RenderDepth's preview")
    driver.find_element(By.ID, "forward").click()
    check_marker(driver, rows, task, k + 1, "the step button")
    driver.find_element(By.TAG_NAME, "body").send_keys(Keys.ARROW_LEFT)
    check_marker(driver, rows, task, k, "the left arrow")
    driver.find_element(By.TAG_NAME, "body").send_keys(Keys.ARROW_RIGHT)
    check_marker(driver, rows, task, k + 1, "the right arrow")
    driver.save_screenshot(os.path.join(BIN, "replay.png"))


def check_gallery(driver, load, sid, episodes):
    load(f"#/submission/{sid}")
    figs = driver.find_elements(By.CSS_SELECTOR, "#gallery figure")
    shown = {int(f.get_attribute("data-index")): f.get_attribute("data-cause") for f in figs}
    failed = {i: e["outcome"] for i, e in enumerate(episodes) if e["outcome"] != "success"}
    check(failed and shown == failed, f"the gallery shows {shown}, the run failed {failed}")
    groups = driver.find_elements(By.CSS_SELECTOR, "#gallery .gallery")
    check(all(all(f.get_attribute("data-cause") == g.get_attribute("data-cause")
                  for f in g.find_elements(By.TAG_NAME, "figure")) for g in groups),
          "an episode is filed under another cause")  # fmt: skip
    first = figs[0]
    n = int(first.get_attribute("data-index"))
    first.find_element(By.TAG_NAME, "a").click()
    last = episodes[n]["steps"] - 1
    WebDriverWait(driver, 30).until(lambda d: d.find_elements(By.ID, "robot"))
    check(
        marker(driver)[0] == last, f"the gallery's link opens step {marker(driver)[0]}, not {last}"
    )
    return sorted(failed)


def check_hidden(base, grpc_addr, hid):
    for path in ("replay", "map.png", "depth/0.png"):
        status, _, _ = get(f"{base}/api/submissions/{hid}/episodes/0/{path}")
        check(status == 403, f"a hidden split's {path}: {status}")
    status, _, _ = get(f"{base}/api/submissions/{hid}/failures")
    check(status == 403, f"a hidden split's gallery: {status}")
    stub = rpc.BenchmarkStub(grpc.insecure_channel(grpc_addr))
    try:
        list(stub.GetFilm(pb.FilmRequest(job=hid, index=0)))
        fail("a hidden split's film was made")
    except grpc.RpcError as e:
        check(e.code() == grpc.StatusCode.PERMISSION_DENIED, f"hidden film: {e.code()}")


def check_offline(driver, out, rows, episodes, grpc_addr, tmp):
    n = next(i for i, e in enumerate(episodes) if e["outcome"] != "success")
    task, k = episodes[n]["task_id"], episodes[n]["steps"] // 3
    route = f"#/replay/{n}?step={k}"
    driver.get("file://" + os.path.join(out, "index.html") + route)
    WebDriverWait(driver, 60).until(
        lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-loaded") == route
    )
    check_marker(driver, rows, task, k, "offline ?step=K")
    row = rows[(task, k)]
    want = render(grpc_addr, (float(row["x"]), float(row["y"]), float(row["yaw"])),
                  f"{tmp}/small.png", (80, 60))  # fmt: skip
    check(pixels(driver, driver.find_element(By.ID, "depth")) == (80, 60, want),
          "the offline preview is not RenderDepth's at 80x60")  # fmt: skip
    driver.find_element(By.ID, "forward").click()
    check_marker(driver, rows, task, k + 1, "offline step button")
    size = os.path.getsize(os.path.join(out, "index.html"))
    print(f"offline index.html: {size / 1e3:.0f} kB, {size / 1e3 / len(episodes):.0f} kB/episode")


def main():
    tmp = tempfile.mkdtemp()
    server, grpc_addr, http_addr = start_server(tmp)
    driver = None
    try:
        base = f"http://{http_addr}"
        board = rpc.LeaderboardStub(grpc.insecure_channel(grpc_addr))
        sid = bt.submit(board, "gtl", "GTL")
        hid = board.Submit(pb.SubmitEntryRequest(suite="demo-v1", split="test", agent="expert",
                                                 entry=pb.Entry(name="E"))).submission.job.id  # fmt: skip
        out = os.path.join(tmp, "eval")
        episodes = run_eval(out)
        rows = traces(os.path.join(out, "traces.csv"))
        for i in (sid, hid):
            check(bt.wait_done(board, i).submission.job.state == pb.JOB_DONE, f"{i} failed")
        driver = bt.chromium()
        wait = WebDriverWait(driver, 60)

        def load(route):
            driver.get(base + "/" + route)
            wait.until(
                lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-loaded") == route
            )

        check_replay_page(driver, load, base, sid, rows, episodes, grpc_addr, tmp)
        failed = check_gallery(driver, load, sid, episodes)
        check_hidden(base, grpc_addr, hid)
        check_films(out, episodes, grpc_addr, sid, failed)
        check_offline(driver, out, rows, episodes, grpc_addr, tmp)
        print(f"replays: ok ({len(failed)} failed episodes in the gallery)")
    finally:
        if driver:
            driver.quit()
        server.terminate()
        server.wait(timeout=30)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
