"""gnbench.Client against a real gnbench-server: the areas and their maps, depth as the
environment sees it, a job from submit to report, the leaderboard's reads, errors and the
protocol check."""
import numpy as np
import pytest

import gnbench
import gnbench.client


def test_areas_maps_and_depth_as_the_environment_sees_it(server):
    c = gnbench.Client(server)
    assert c.server_version == gnbench.__version__
    assert "demo" in [a["name"] for a in c.areas()]
    env = gnbench.make(area="demo", depth=(64, 48), privileged=True)
    assert [n["name"] for n in c.area("demo")["topo_map"]["nodes"]] == env.node_names
    obs, info = env.reset(options={"task_id": 2})
    depth = c.render("demo", info["pose"], width=64, height=48)
    assert depth.dtype == np.float32 and np.array_equal(depth, obs["depth"][0])
    with pytest.raises(gnbench.Error) as e:
        c.render("atlantis", (0, 0, 0))
    assert e.value.code == "NOT_FOUND" or e.value.code == "INVALID_ARGUMENT"


def test_a_job_from_submit_to_report_and_the_leaderboard(server):
    c = gnbench.Client(server)
    job = c.submit(["demo"], agent="expert", tasks="random:2", seed=4)
    events = list(c.watch(job))
    assert events[-1]["job"]["state"] == "JOB_DONE" and events[-1]["job"]["done"] == 2
    assert sum("episode" in e for e in events) == 2
    report = c.report(job)
    assert report["job"]["id"] == job and "| demo |" in report["markdown"]
    assert "demo-v1" in [s["name"] for s in c.suites()]
    assert isinstance(c.standings("demo-v1", "val"), list)
    with pytest.raises(gnbench.Error) as e:
        c.submission("job-999999-000000")
    assert e.value.code == "NOT_FOUND"


def test_a_server_of_another_protocol_is_refused(server, monkeypatch):
    monkeypatch.setattr(gnbench.client, "PROTOCOL", gnbench.client.PROTOCOL + 1)
    with pytest.raises(gnbench.Error, match="speaks protocol 1 .* this package protocol 2") as e:
        gnbench.Client(server)
    assert e.value.code == "FAILED_PRECONDITION"
