"""The package as the build put it together (build/python), the source tree and the shared maps."""
import os
import signal
import subprocess
import sys
import time

import pytest

SRC = os.environ.get("GNBENCH_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
)
BIN = os.environ.get("GNBENCH_BINARY_DIR") or os.path.join(SRC, "build")
MAPS = os.environ.get("GNBENCH_MAPS_DIR") or os.path.normpath(
    os.path.join(SRC, "..", "shared", "graphnav-maps")
)
sys.path.insert(0, os.path.join(BIN, "python"))


def native_env():
    """The environment for the build's programs: without the sanitizer runtime that
    python_sanitize_test preloads into Python (the programs link their own)."""
    env = dict(os.environ)
    env.pop("LD_PRELOAD", None)
    return env


def have_shared_maps():
    return os.path.exists(os.path.join(MAPS, "area_3.yaml"))


shared = pytest.mark.skipif(not have_shared_maps(), reason="no ../shared/graphnav-maps")


@pytest.fixture(scope="session")
def server(tmp_path_factory):
    log = tmp_path_factory.mktemp("server") / "out"
    with open(log, "w") as out:
        p = subprocess.Popen(
            [os.path.join(BIN, "gnbench-server"), "--port", "0", "--workers", "1"],
            stdout=out,
            stderr=subprocess.STDOUT,
            env=native_env(),
        )
    try:
        for _ in range(300):
            lines = [l for l in log.read_text().splitlines() if l.startswith("listening on ")]
            if lines:
                break
            time.sleep(0.1)
        assert lines, log.read_text()
        yield lines[0].split()[2]
    finally:
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=30)
