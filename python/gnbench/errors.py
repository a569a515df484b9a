"""The errors gnbench raises of its own."""


class Error(Exception):
    """A gnbench error. Where it comes from a server, `code` is the gRPC status code's name and
    `message` the server's message."""

    def __init__(self, message, code=None):
        super().__init__(message if code is None else f"{code}: {message}")
        self.code = code
        self.message = message


class TaskError(Error, ValueError):
    """A task that cannot run (no plan, an invalid start) or that the environment cannot hold."""
