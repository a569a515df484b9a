"""gnbench.remote.run: a local agent benchmarked by a gnbench-server over RemoteAgent.Run, as a
job or as a leaderboard submission. The agent is any object with reset(episode_info) and
act(obs) -> (v, w); obs is the dict gnbench.make's environment gives (without privileged data),
with the same values and dtypes, so one policy object gives the same episodes here and in the
environment.

    result = gnbench.remote.run(agent, server="127.0.0.1:50051", areas=["demo"], tasks="random:5")
    result.episodes[0]["outcome"], result.summary["success"]
"""
import numpy as np

from . import _core
from .errors import Error


def _stubs():
    import grpc

    from ._proto import gnbench_pb2 as pb
    from ._proto import gnbench_pb2_grpc as rpc

    return grpc, pb, rpc


class RemoteResult:
    """episodes: per episode task_id, area, outcome, reason, steps, plan_completion (as far as the
    server tells: a hidden split tells none); summary: the finished job's figures; job: its id."""

    def __init__(self):
        self.episodes, self.summary, self.job = [], {}, None

    def __repr__(self):
        return (
            f"RemoteResult(job={self.job!r}, episodes={len(self.episodes)}, summary={self.summary})"
        )


class _Observer:
    """Turns the server's episode and observation messages into the environment's obs."""

    def __init__(self, node_index, width, height, frame_stack, max_plan_len):
        self.node_index, self.w, self.h, self.k, self.L = (
            node_index,
            width,
            height,
            frame_stack,
            max_plan_len,
        )
        self.stack = np.zeros((frame_stack, height, width), np.float32)

    def episode(self, e):
        plan = list(e.plan)
        if len(plan) > self.L:
            raise Error(
                f"task {e.task_id}: a plan of {len(plan)} nodes, over max_plan_len {self.L}"
            )
        self.nodes = np.full(self.L, -1, np.int32)
        self.behaviors = np.full(self.L, -1, np.int32)
        self.mask = np.zeros(self.L, np.uint8)
        for i, p in enumerate(plan):
            self.nodes[i] = self.node_index[e.area].get(p.node, -1)
            self.behaviors[i] = int(p.behavior) if i + 1 < len(plan) else -1
            self.mask[i] = 1
        self.first = True
        return {
            "episode": e.episode,
            "area": e.area,
            "task_id": e.task_id,
            "start_node": e.start_node,
            "goal_node": e.goal_node,
            "plan": [p.node for p in plan],
            "max_steps": e.max_steps,
        }

    def observation(self, frame, step):
        """The obs of a step whose newest depth frame (metres, float32) is `frame`."""
        if self.first:
            self.stack[:] = frame
            self.first = False
        else:
            self.stack[:-1] = self.stack[1:]
            self.stack[-1] = frame
        return {
            "depth": self.stack.copy(),
            "plan_nodes": self.nodes.copy(),
            "plan_behaviors": self.behaviors.copy(),
            "plan_mask": self.mask.copy(),
            "step": np.int32(step),
        }


def _spec(pb, areas, tasks, seed, protocol, max_steps, name):
    spec = pb.JobSpec(
        areas=list(areas),
        agent=name,
        seed=int(seed),
        max_steps=int(max_steps),
        protocol=pb.Protocol.Value("PROTOCOL_" + protocol.upper()),
    )
    if tasks == "authors":
        spec.tasks.authors = True
    elif str(tasks).startswith("random:"):
        spec.tasks.random.count = int(str(tasks)[7:])
    else:
        raise ValueError(f"tasks: {tasks!r} is not 'authors' or 'random:N'")
    return spec


def run(
    agent,
    server,
    areas=("demo",),
    tasks="authors",
    seed=0,
    depth=(80, 60),
    frame_stack=1,
    protocol="authors",
    max_steps=0,
    max_plan_len=64,
    suite=None,
    split=None,
    entry=None,
    token=None,
    name="python",
    step_timeout_ms=5000,
):
    """Runs the job (or, with suite and split, the leaderboard submission: entry names its row)
    with `agent` answering every observation; Ctrl-C cancels it. Raises gnbench.Error carrying the
    gRPC code and the server's message when the server refuses or cuts the run."""
    grpc, pb, rpc = _stubs()
    width, height = (int(d) for d in depth)
    channel = grpc.insecure_channel(server)
    metadata = [("authorization", f"Bearer {token}")] if token else []
    try:
        start = pb.RemoteStart(width=width, height=height, step_timeout_ms=int(step_timeout_ms))
        if suite or split:
            start.suite, start.split = suite or "", split or ""
            start.spec.agent = name
            if entry:
                start.entry.CopyFrom(pb.Entry(**entry) if isinstance(entry, dict) else entry)
        else:
            start.spec.CopyFrom(_spec(pb, areas, tasks, seed, protocol, max_steps, name))
        stream = _core.RemoteStream(server, token or "")
        return _drive(
            grpc, pb, rpc, channel, metadata, stream, start, agent, frame_stack, max_plan_len
        )
    finally:
        channel.close()


def _node_index(rpc, pb, channel, metadata, area, cache):
    if area not in cache:
        a = rpc.AreasStub(channel).GetArea(pb.GetAreaRequest(name=area), metadata=metadata).area
        cache[area] = {n.name: i for i, n in enumerate(a.topo_map.nodes)}
    return cache


def _drive(grpc, pb, rpc, channel, metadata, stream, start, agent, frame_stack, max_plan_len):
    """The call: the C++ stream (python/remote_stream.h) reads ahead and converts each
    observation's depth into `frame`; the other messages come as bytes."""
    stream.write(pb.AgentMessage(start=start).SerializeToString())
    frame = np.zeros((start.height, start.width), np.float32)
    result, index, observer = RemoteResult(), {}, None
    try:
        while (m := stream.read(frame)) is not None:
            if isinstance(m, tuple):
                episode, step = m
                v, w = agent.act(observer.observation(frame, step))
                action = pb.RemoteAction(episode=episode, step=step, v=float(v), w=float(w))
                stream.write(pb.AgentMessage(action=action).SerializeToString())
                continue
            m = pb.ServerMessage.FromString(m)
            kind = m.WhichOneof("kind")
            if kind == "started":
                result.job = m.started.id
            elif kind == "episode":
                _node_index(rpc, pb, channel, metadata, m.episode.area, index)
                if observer is None:
                    observer = _Observer(
                        index, start.width, start.height, frame_stack, max_plan_len
                    )
                agent.reset(observer.episode(m.episode))
            elif kind == "result":
                result.episodes.append(_episode(m.result))
            elif kind == "finished":
                result.summary = _summary(pb, m.finished)
                stream.writes_done()
    except KeyboardInterrupt:
        stream.cancel()
        raise
    except grpc.RpcError as e:  # the area's map (GetArea)
        stream.cancel()
        raise Error(e.details(), code=e.code().name) from None
    code, message = stream.finish()
    if code != 0:
        names = {c.value[0]: c.name for c in grpc.StatusCode}
        raise Error(message, code=names.get(code, str(code)))
    return result


def _episode(r):
    return {
        "task_id": r.task_id,
        "area": r.area,
        "outcome": r.outcome,
        "reason": r.reason,
        "steps": r.steps,
        "plan_completion": r.plan_completion,
    }


def _summary(pb, f):
    return {
        "state": pb.JobState.Name(f.state),
        "done": f.done,
        "total": f.total,
        "successes": f.successes,
    }
