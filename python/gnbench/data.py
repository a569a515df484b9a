"""gnbench.data: a gnbench-dataset folder (docs/ and scripts/README.md give its format) as a
PyTorch Dataset of (depth stack, behaviour label, velocity) samples, one per frame. It reads one
trajectory file at a time, keeping the last few in a small cache, and never loads a whole folder;
the files stay as they are.

    ds = gnbench.data.TrajectoryDataset("build/data/train", frame_stack=8)
    depth, behavior, velocity = ds[0]    # (8, H, W) float32 metres, int, (2,) float32 (v, w)
    loader = torch.utils.data.DataLoader(ds, batch_size=32, shuffle=True)

The depth is in metres (the files' millimetres / 1000) as gnbench.make's observations hold it, the
stack the frame and the frame_stack - 1 before it (the trajectory's first frame repeated before
its start), so a policy trained on it sees what the environment gives."""
import bisect
import collections
import json
import os

import numpy as np

try:
    from torch.utils.data import Dataset as _Base
except ImportError:  # pragma: no cover - Debian's python3-torch is a dependency of the tests
    _Base = object

BEHAVIORS = ("cf", "fd", "tl", "tr", "s")


class TrajectoryDataset(_Base):
    """labels: "plan" (the behaviour of the plan edge the robot is on, what GTL runs its networks
    on) or "heuristic" (the annotation heuristics'); -1 where there is none. velocity: the expert's
    command of the frame (the label it was collected with)."""

    def __init__(self, folder, frame_stack=1, labels="plan", cache=4):
        if labels not in ("plan", "heuristic"):
            raise ValueError(f"labels: {labels!r} is not 'plan' or 'heuristic'")
        if frame_stack < 1 or cache < 1:
            raise ValueError("frame_stack and cache: at least 1")
        path = os.path.join(folder, "manifest.json")
        try:
            with open(path) as f:
                self.manifest = json.load(f)
        except (OSError, ValueError) as e:
            raise ValueError(f"{path}: not a gnbench-dataset folder ({e})") from None
        self.folder, self.frame_stack, self.cache_size = folder, int(frame_stack), int(cache)
        self._key = "plan_behavior" if labels == "plan" else "behavior"
        self.files = [t["file"] for t in self.manifest["trajectories"]]
        self.areas = [t["area"] for t in self.manifest["trajectories"]]
        self._starts = np.cumsum([0] + [t["frames"] for t in self.manifest["trajectories"]])
        self._cache = collections.OrderedDict()
        self.loads = 0  # trajectory files read so far

    def __len__(self):
        return int(self._starts[-1])

    def trajectory(self, k):
        """Trajectory k's arrays (depth in metres), read once while it stays in the cache."""
        if k in self._cache:
            self._cache.move_to_end(k)
            return self._cache[k]
        with np.load(os.path.join(self.folder, self.files[k])) as z:
            t = {
                "depth": z["depth"].astype(np.float32) / 1000.0,
                "label": z["label"],
                "behavior": z[self._key].astype(np.int64),
            }
        self.loads += 1
        self._cache[k] = t
        if len(self._cache) > self.cache_size:
            self._cache.popitem(last=False)
        return t

    def locate(self, i):
        """(trajectory, frame) of sample i."""
        if not 0 <= i < len(self):
            raise IndexError(f"sample {i}: the dataset has {len(self)}")
        k = bisect.bisect_right(self._starts, i) - 1
        return k, i - int(self._starts[k])

    def __getitem__(self, i):
        k, f = self.locate(int(i))
        t = self.trajectory(k)
        idx = np.clip(np.arange(f - self.frame_stack + 1, f + 1), 0, None)
        return t["depth"][idx], int(t["behavior"][f]), t["label"][f].astype(np.float32)
