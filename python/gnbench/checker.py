"""check_env: what gymnasium.utils.env_checker.check_env checks, for where gymnasium is not
installed (docs/python.md lists them):
  1. observation_space and action_space are spaces (shape, dtype, sample, contains);
  2. reset(seed=...) returns (obs, info): obs in observation_space, each array of the space's dtype
     and shape, info a dict;
  3. reset with the same seed and options twice gives the same observation (determinism);
  4. step(action_space.sample()) returns (obs, reward, terminated, truncated, info): obs in the
     space, reward a float, terminated and truncated bools, info a dict;
  5. the same actions from the same reset give the same observations and rewards;
  6. an episode ends (terminated or truncated) within its step limit;
  7. render() gives None or an RGB uint8 array (H, W, 3) as its render_mode says;
  8. close() works and the environment refuses to step afterwards.
Raises AssertionError naming the check that failed."""
import numpy as np


def _is_space(s):
    return all(hasattr(s, a) for a in ("shape", "dtype", "sample", "contains"))


def _check_obs(env, obs, where):
    space = env.observation_space
    assert isinstance(obs, dict), f"{where}: the observation is a {type(obs).__name__}, not a dict"
    assert set(obs) == set(space.spaces), f"{where}: keys {sorted(obs)} != {sorted(space.spaces)}"
    for k, s in space.spaces.items():
        v = np.asarray(obs[k])
        assert v.dtype == s.dtype, f"{where}: obs[{k!r}] is {v.dtype}, the space says {s.dtype}"
        assert v.shape == s.shape, f"{where}: obs[{k!r}] has shape {v.shape}, the space {s.shape}"
        assert s.contains(v), f"{where}: obs[{k!r}] lies outside its space"
        if np.issubdtype(v.dtype, np.floating):
            assert np.all(np.isfinite(v)), f"{where}: obs[{k!r}] holds NaN or infinity"


def _same(a, b):
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def _rollout(env, options, actions):
    obs, _ = env.reset(seed=0, options=options)
    seen = [obs]
    rewards = []
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        seen.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return seen, rewards


def check_env(env, steps=40):
    assert _is_space(env.observation_space) and hasattr(
        env.observation_space, "spaces"
    ), "1: observation_space is not a Dict space"
    assert _is_space(env.action_space), "1: action_space is not a space"
    out = env.reset(seed=0)
    assert isinstance(out, tuple) and len(out) == 2, "2: reset must return (obs, info)"
    obs, info = out
    _check_obs(env, obs, "2: reset")
    assert isinstance(info, dict), "2: reset's info is not a dict"
    options = {"task_id": info["task_id"]}
    again, _ = env.reset(seed=0, options=options)
    first, _ = env.reset(seed=0, options=options)
    assert _same(again, first), "3: two resets with the same seed and task differ"
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(steps)]
    env.reset(seed=0, options=options)
    for k, a in enumerate(actions):
        out = env.step(a)
        assert isinstance(out, tuple) and len(out) == 5, "4: step must return 5 values"
        obs, reward, term, trunc, info = out
        _check_obs(env, obs, f"4: step {k}")
        assert isinstance(reward, float), f"4: reward is a {type(reward).__name__}, not a float"
        assert isinstance(term, bool) and isinstance(trunc, bool), "4: terminated, truncated: bools"
        assert isinstance(info, dict), "4: step's info is not a dict"
        if term or trunc:
            break
    a_obs, a_rew = _rollout(env, options, actions)
    b_obs, b_rew = _rollout(env, options, actions)
    assert len(a_obs) == len(b_obs) and all(
        _same(x, y) for x, y in zip(a_obs, b_obs)
    ), "5: the same actions gave other observations"
    assert a_rew == b_rew, "5: the same actions gave other rewards"
    env.reset(seed=0, options=options)
    for k in range(100000):
        _, _, term, trunc, info = env.step(np.zeros(2))
        if term or trunc:
            break
    assert term or trunc, "6: the episode did not end"
    frame = env.render()
    if env.render_mode is None:
        assert frame is None, "7: render() without a render_mode must give None"
    else:
        frame = np.asarray(frame)
        assert (
            frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
        ), "7: render() must give an RGB uint8 array (H, W, 3)"
    env.close()
    try:
        env.step(np.zeros(2))
    except RuntimeError:
        pass
    else:
        raise AssertionError("8: step after close() did not raise")
