"""The package as the build put it together (build/python), the source tree and the shared maps."""
import os
import sys

import pytest

SRC = os.environ.get("GNBENCH_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
)
BIN = os.environ.get("GNBENCH_BINARY_DIR") or os.path.join(SRC, "build")
MAPS = os.environ.get("GNBENCH_MAPS_DIR") or os.path.normpath(
    os.path.join(SRC, "..", "shared", "graphnav-maps")
)
sys.path.insert(0, os.path.join(BIN, "python"))


def have_shared_maps():
    return os.path.exists(os.path.join(MAPS, "area_3.yaml"))


shared = pytest.mark.skipif(not have_shared_maps(), reason="no ../shared/graphnav-maps")
