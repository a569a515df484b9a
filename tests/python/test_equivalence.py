"""One episode, three ways alike: gnbench-eval --agent NAME and the same built-in agent driving
gnbench.make's environment give the same poses, steps and outcome, task for task (the expert and
gtl, on the demo area and a shared area)."""
import csv
import os
import subprocess

import pytest

import gnbench
from conftest import BIN, MAPS, have_shared_maps, native_env

CASES = [("demo", "expert"), ("demo", "gtl")]
if have_shared_maps():
    CASES += [("area_3", "expert"), ("area_3", "gtl")]


def eval_episodes(tmp_path, area, agent):
    """gnbench-eval's episodes: outcome, steps and each pose (the start, then after each step), by
    task."""
    out = tmp_path / f"{area}-{agent}"
    subprocess.run(
        [
            os.path.join(BIN, "gnbench-eval"),
            "--maps",
            MAPS,
            "--area",
            area,
            "--agent",
            agent,
            "--tasks",
            "authors",
            "--traces",
            "--no-pictures",
            "--workers",
            "2",
            "--out",
            str(out),
        ],
        env=native_env(),
        check=True,
        capture_output=True,
    )
    episodes = {}
    with open(out / "episodes.csv") as f:
        for row in csv.DictReader(f):
            episodes[int(row["task_id"])] = {
                "outcome": row["outcome"],
                "steps": int(row["steps"]),
                "poses": [],
            }
    with open(out / "traces.csv") as f:
        for row in csv.DictReader(f):
            episodes[int(row["task_id"])]["poses"].append(
                (float(row["x"]), float(row["y"]), float(row["yaw"]))
            )
    return episodes


def env_episode(env, policy, task_id):
    obs, info = env.reset(options={"task_id": task_id})
    poses = [info["pose"]]
    while True:
        obs, _, term, trunc, info = env.step(policy.act(obs))
        poses.append(info["pose"])
        if term or trunc:
            return {"outcome": info["outcome"], "steps": info["step"], "poses": poses}


@pytest.mark.parametrize("area,agent", CASES)
def test_the_environment_gives_gnbench_evals_episodes(tmp_path, area, agent):
    want = eval_episodes(tmp_path, area, agent)
    env = gnbench.make(maps=MAPS, area=area, privileged=True)
    policy = gnbench.agents.make(agent, env)
    ran = 0
    for task_id, w in sorted(want.items()):
        if w["outcome"] in ("no plan", "invalid", "no plan-consistent path"):
            with pytest.raises(gnbench.TaskError):
                env.reset(options={"task_id": task_id})
            continue
        got = env_episode(env, policy, task_id)
        assert (got["outcome"], got["steps"]) == (w["outcome"], w["steps"]), f"task {task_id}"
        assert got["poses"] == w["poses"], f"task {task_id}: the poses differ"
        ran += 1
    assert ran >= 0.9 * len(want)
