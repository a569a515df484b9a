"""gnbench.VectorEnv against n single environments: the same observations, rewards, ends and
autoresets, step for step."""
import numpy as np
import pytest

import gnbench

KW = dict(area="demo", depth=(32, 24), frame_stack=2, privileged=True, max_steps=25)


def test_vector_env_steps_as_n_single_environments():
    n = 3
    vec = gnbench.VectorEnv(n, **KW)
    singles = [gnbench.make(**KW) for _ in range(n)]
    ids = singles[0].task_ids()
    vobs, vinfo = vec.reset()
    sobs = [s.reset(options={"task_id": ids[i]})[0] for i, s in enumerate(singles)]
    ended = [False] * n
    rng = np.random.default_rng(0)
    resets = 0
    for t in range(120):
        for i, s in enumerate(singles):
            for k in ("depth", "plan_nodes", "plan_behaviors", "plan_mask", "step", "pose", "node"):
                assert np.array_equal(vobs[k][i], sobs[i][k]), f"step {t}, env {i}: {k}"
        actions = np.column_stack([rng.uniform(0, 0.5, n), rng.uniform(-1, 1, n)])
        vobs, vrew, vterm, vtrunc, vinfo = vec.step(actions)
        for i, s in enumerate(singles):
            if ended[i]:  # NEXT_STEP: this step resets, its action ignored
                sobs[i], info = s.reset()
                r, term, trunc = 0.0, False, False
                resets += 1
            else:
                sobs[i], r, term, trunc, info = s.step(actions[i])
            assert (vrew[i], bool(vterm[i]), bool(vtrunc[i])) == (
                r,
                term,
                trunc,
            ), f"step {t}, env {i}"
            assert vinfo["task_id"][i] == info["task_id"]
            if term or trunc:
                assert gnbench.vector.OUTCOMES[vinfo["outcome"][i]] == info["outcome"]
            ended[i] = term or trunc
    assert resets >= n, "every environment went through an autoreset"


def test_vector_env_bad_input():
    vec = gnbench.VectorEnv(2, area="demo", depth=(16, 12))
    with pytest.raises(RuntimeError, match="call reset first"):
        vec.step(np.zeros((2, 2)))
    vec.reset()
    with pytest.raises(ValueError, match=r"expected shape \(2, 2\)"):
        vec.step(np.zeros(2))
    obs, rew, term, _, info = vec.step(np.array([[np.nan, 0.0], [0.1, 0.0]]))
    assert term[0] and gnbench.vector.OUTCOMES[info["outcome"][0]] == "invalid action"
    assert not term[1]
    vec.close()
    with pytest.raises(RuntimeError, match="closed"):
        vec.reset()
    with pytest.raises(ValueError, match="unknown area"):
        gnbench.VectorEnv(2, area="atlantis")
