"""The built-in agents (expert, gtl, graphnav, graphnav_pf, phasenet, behavrnn) as policies over a
GraphNavEnv: gnbench.agents.make(name, env). Each runs in C++ beside the environment's episode and
sees what it asks for (the depth at its own size, the ground-truth pose where it is privileged:
the expert and gtl need privileged=True), so through the environment it gives the episodes
gnbench-eval --agent NAME gives."""
import os

import numpy as np

NAMES = ("expert", "gtl", "graphnav", "graphnav_pf", "phasenet", "behavrnn")


class BuiltinPolicy:
    """reset(episode_info) and act(obs) -> (v, w), as any policy. It is bound to its environment
    and reset by the environment itself at each reset (before the episode begins, as the executor
    resets an agent), from the first reset after make() on."""

    def __init__(self, env, name, models=None):
        self.name = name
        self._env = env
        self._id = env._core.bind_agent(name, os.fspath(models) if models else "")
        self._from = env._episodes + 1  # the first episode it was reset for

    def reset(self, episode_info=None):
        return None

    def act(self, obs=None):
        if self._env._episodes < self._from:
            raise RuntimeError(
                f"{self.name}: bound after this episode began; reset the environment"
            )
        return np.array(self._env._core.agent_act(self._id), dtype=np.float64)


def make(name, env, models=None):
    """The built-in agent `name` bound to `env`; its weights from `models` (default: the env's,
    the committed compact networks)."""
    if name not in NAMES:
        raise ValueError(f"agent: unknown agent {name!r} (the built-in agents: {', '.join(NAMES)})")
    return BuiltinPolicy(env, name, models)
