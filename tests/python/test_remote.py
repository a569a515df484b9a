"""gnbench.remote.run against a real gnbench-server on a loopback port: one Python policy gives the
same episodes through the server as in gnbench.make's environment; refusals are gnbench.Error."""
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import gnbench

SLOW_POLICY = textwrap.dedent(
    """
    import sys, time
    sys.path.insert(0, sys.argv[2])
    import gnbench

    class Slow:
        def reset(self, episode_info):
            pass

        def act(self, obs):
            print("acting", flush=True)
            time.sleep(0.02)
            return 0.0, 0.5

    gnbench.remote.run(Slow(), server=sys.argv[1], tasks="random:20", name="interrupted")
    """
)


class Steer:
    """A deterministic policy of the depth and the plan: towards the more open side, slower near
    walls; it counts its resets."""

    def __init__(self):
        self.resets = 0

    def reset(self, episode_info):
        self.resets += 1
        self.infos = getattr(self, "infos", []) + [episode_info]

    def act(self, obs):
        d = obs["depth"][-1]
        h, w = d.shape
        band = d[h // 3 : h // 2]
        left, right = float(band[:, : w // 2].mean()), float(band[:, w // 2 :].mean())
        ahead = float(band[:, w // 3 : 2 * w // 3].min())
        turn = 0.8 * (left - right) + 0.05 * float(obs["plan_behaviors"][0] - 2)
        return (0.4 if ahead > 0.6 else 0.05) * float(obs["plan_mask"].sum() > 0), turn


def test_one_policy_gives_the_same_episodes_remote_and_local(server):
    kw = dict(tasks="random:4", seed=3, depth=(32, 24), frame_stack=2)
    remote_policy = Steer()
    result = gnbench.remote.run(remote_policy, server=server, areas=["demo"], name="steer", **kw)
    assert result.job and result.summary["state"] == "JOB_DONE"
    assert len(result.episodes) == 4 and remote_policy.resets == 4
    env = gnbench.make(area="demo", **kw)
    local = Steer()
    for e in result.episodes:
        obs, info = env.reset(options={"task_id": e["task_id"]})
        local.reset(env.episode_info)
        while True:
            obs, _, term, trunc, info = env.step(local.act(obs))
            if term or trunc:
                break
        assert (info["outcome"], info["step"]) == (e["outcome"], e["steps"]), e
    assert result.summary["successes"] == sum(e["outcome"] == "success" for e in result.episodes)
    # Both hand the policy's reset the same episode_info, the episode's index aside.
    strip = lambda i: {k: v for k, v in i.items() if k != "episode"}  # noqa: E731
    assert [strip(i) for i in remote_policy.infos] == [strip(i) for i in local.infos]


def test_a_refused_run_is_a_gnbench_error(server):
    with pytest.raises(gnbench.Error) as refused:
        gnbench.remote.run(Steer(), server=server, areas=["atlantis"], tasks="random:1")
    assert refused.value.code == "INVALID_ARGUMENT"
    assert "unknown area 'atlantis'" in refused.value.message
    with pytest.raises(gnbench.Error) as gone:
        gnbench.remote.run(Steer(), server="127.0.0.1:1", tasks="random:1")
    assert gone.value.code == "UNAVAILABLE"


def test_ctrl_c_cancels_the_job(server, tmp_path):
    script = tmp_path / "slow.py"
    script.write_text(SLOW_POLICY)
    package = os.path.dirname(os.path.dirname(gnbench.__file__))
    p = subprocess.Popen(
        [sys.executable, str(script), server, package],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert p.stdout.readline() == "acting\n", p.stderr.read()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)
    finally:
        p.kill()
    assert p.returncode != 0 and "KeyboardInterrupt" in err, err
    client = gnbench.Client(server)
    for _ in range(100):  # the server sees the call cancelled and ends the job
        (job,) = [j for j in client.jobs() if j["spec"].get("agent") == "interrupted"]
        if job.get("state") not in (None, "JOB_QUEUED", "JOB_RUNNING"):
            break
        time.sleep(0.1)
    assert job["state"] == "JOB_CANCELLED" and job.get("done", 0) < 20, job
