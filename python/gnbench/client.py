"""gnbench.Client: the server's calls from Python, messages as dicts (protobuf's JSON names kept
as the proto's field names), errors as gnbench.Error carrying the gRPC code and the server's
message. Connecting compares the server's protocol with the package's."""
import numpy as np

from ._version import PROTOCOL, __version__
from .errors import Error


def _stubs():
    import grpc
    from google.protobuf import json_format

    from ._proto import gnbench_pb2 as pb
    from ._proto import gnbench_pb2_grpc as rpc

    return grpc, json_format, pb, rpc


class Client:
    def __init__(self, server, token=None, tls=None):
        """tls: None (plain), True (the system's roots) or the path of a PEM file of roots."""
        grpc, self._json, self._pb, rpc = _stubs()
        self._grpc = grpc
        if tls:
            roots = None if tls is True else open(tls, "rb").read()
            self._channel = grpc.secure_channel(server, grpc.ssl_channel_credentials(roots))
        else:
            self._channel = grpc.insecure_channel(server)
        self._meta = [("authorization", f"Bearer {token}")] if token else []
        self._areas, self._bench = rpc.AreasStub(self._channel), rpc.BenchmarkStub(self._channel)
        self._board = rpc.LeaderboardStub(self._channel)
        listed = self._call(self._areas.ListAreas, self._pb.ListAreasRequest())
        self.server_version = listed.server_version
        if listed.protocol != PROTOCOL:
            raise Error(
                f"protocol: the server {server} speaks protocol {listed.protocol} (gnbench "
                f"{listed.server_version or 'before 0.1.0'}), this package protocol "
                f"{PROTOCOL} (gnbench {__version__}): use the package of the server's "
                "version",
                code="FAILED_PRECONDITION",
            )

    def _call(self, method, request):
        try:
            return method(request, metadata=self._meta)
        except self._grpc.RpcError as e:
            raise Error(e.details(), code=e.code().name) from None

    def _dict(self, m):
        return self._json.MessageToDict(m, preserving_proto_field_name=True)

    def close(self):
        self._channel.close()

    def areas(self):
        return [
            self._dict(a)
            for a in self._call(self._areas.ListAreas, self._pb.ListAreasRequest()).areas
        ]

    def area(self, name):
        """The area's topology: its nodes (index order, as the environment's plan_nodes), edges,
        rooms (a hidden area's without coordinates)."""
        return self._dict(self._call(self._areas.GetArea, self._pb.GetAreaRequest(name=name)).area)

    def render(self, area, pose, width=320, height=240):
        """The depth image at pose (x, y, yaw) in metres, float32 (H, W): millimetres / 1000."""
        x, y, yaw = (float(v) for v in pose)
        d = self._call(
            self._areas.RenderDepth,
            self._pb.RenderDepthRequest(
                area=area, pose=self._pb.Pose2(x=x, y=y, yaw=yaw), width=width, height=height
            ),
        )
        mm = np.frombuffer(d.depth_mm, "<u2").reshape(d.height, d.width)
        return mm.astype(np.float32) / np.float32(1000)

    def submit(
        self, areas, agent="expert", tasks="authors", seed=0, protocol="authors", max_steps=0
    ):
        from .remote import _spec

        spec = _spec(self._pb, areas, tasks, seed, protocol, max_steps, agent)
        return self._call(self._bench.Submit, self._pb.SubmitRequest(spec=spec)).job.id

    def watch(self, job):
        """The job's events as dicts, until it ends."""
        try:
            for e in self._bench.Watch(self._pb.WatchRequest(job=job), metadata=self._meta):
                yield self._dict(e)
        except self._grpc.RpcError as e:
            raise Error(e.details(), code=e.code().name) from None

    def report(self, job):
        """The finished job's report: markdown, json (its text), csv and the Table I cells."""
        return self._dict(self._call(self._bench.GetReport, self._pb.ReportRequest(job=job)))

    def jobs(self, owner=""):
        """The jobs the server holds (everybody's, or `owner`'s), newest first, as dicts."""
        r = self._call(self._bench.ListJobs, self._pb.ListJobsRequest(owner=owner))
        return [self._dict(j) for j in r.jobs]

    def cancel(self, job):
        return self._dict(self._call(self._bench.Cancel, self._pb.CancelRequest(job=job)).job)

    def suites(self):
        return [
            self._dict(s)
            for s in self._call(self._board.ListSuites, self._pb.ListSuitesRequest()).suites
        ]

    def standings(self, suite, split):
        """The split's ranked rows, as dicts."""
        r = self._call(self._board.Standings, self._pb.StandingsRequest(suite=suite, split=split))
        return [self._dict(row) for row in r.rows]

    def submission(self, id):
        return self._dict(
            self._call(self._board.GetSubmission, self._pb.GetSubmissionRequest(id=id))
        )
