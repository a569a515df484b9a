"""gnbench.data against the npz files gnbench-dataset writes: the same frames, stacks, labels and
commands, one file read at a time."""
import os
import subprocess

import numpy as np
import pytest
import torch

import gnbench
from conftest import BIN


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("data") / "demo"
    subprocess.run(
        [
            os.path.join(BIN, "gnbench-dataset"),
            "--areas",
            "demo",
            "--trajectories",
            "3",
            "--seed",
            "4",
            "--width",
            "32",
            "--height",
            "24",
            "--workers",
            "1",
            "--out",
            str(out),
        ],
        check=True,
        capture_output=True,
    )
    return str(out)


def test_samples_are_the_files_frames(folder):
    ds = gnbench.data.TrajectoryDataset(folder, frame_stack=3)
    files = sorted(f for f in os.listdir(folder) if f.endswith(".npz"))
    npz = [np.load(os.path.join(folder, f)) for f in files]
    assert len(ds) == sum(len(z["label"]) for z in npz) == ds.manifest["frames"]
    i = 0
    for z in npz:
        for t in range(len(z["label"])):
            depth, behavior, velocity = ds[i]
            want = [z["depth"][max(0, t - 2 + j)] / 1000.0 for j in range(3)]
            assert depth.shape == (3, 24, 32) and depth.dtype == np.float32
            assert np.array_equal(depth, np.stack(want).astype(np.float32))
            assert behavior == int(z["plan_behavior"][t])
            assert np.array_equal(velocity, z["label"][t])
            i += 1
    assert ds.loads == len(files), "each file read once, in order"
    heuristic = gnbench.data.TrajectoryDataset(folder, labels="heuristic")
    assert heuristic[0][1] == int(npz[0]["behavior"][0])


def test_a_small_cache_and_a_data_loader(folder):
    ds = gnbench.data.TrajectoryDataset(folder, frame_stack=2, cache=1)
    last = len(ds) - 1
    for i in (0, last, 0, last):
        ds[i]
    assert ds.loads == 4 and len(ds._cache) == 1, "one file kept"
    loader = torch.utils.data.DataLoader(
        ds, batch_size=16, shuffle=True, generator=torch.Generator().manual_seed(0)
    )
    depth, behavior, velocity = next(iter(loader))
    assert depth.shape == (16, 2, 24, 32) and behavior.shape == (16,) and velocity.shape == (16, 2)
    with pytest.raises(IndexError):
        ds[len(ds)]
    with pytest.raises(ValueError, match="not a gnbench-dataset folder"):
        gnbench.data.TrajectoryDataset(os.path.dirname(folder))
