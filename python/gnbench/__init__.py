"""gnbench for Python: the benchmark's episodes as an environment to train and evaluate in.

    import gnbench
    env = gnbench.make("gnbench/GraphNav-v0", area="demo", depth=(80, 60), frame_stack=8)
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step([0.3, 0.0])

docs/python.md is the reference.
"""
from ._version import __version__
from .errors import Error, TaskError
from . import spaces
from .env import ENV_ID, GraphNavEnv, make
from .vector import VectorEnv
from . import agents
from . import data
from . import remote
from .client import Client
from .checker import check_env

__all__ = [
    "__version__",
    "Error",
    "TaskError",
    "spaces",
    "ENV_ID",
    "GraphNavEnv",
    "make",
    "VectorEnv",
    "agents",
    "data",
    "remote",
    "Client",
    "check_env",
]
