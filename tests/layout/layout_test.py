#!/usr/bin/env python3
"""The source tree's layout: each folder of server/ is one module and the arrows run one way.

Checks, on the files as they are:
- the modules' includes form no cycle (a module's files include another's headers: an arrow);
- server/eval, the judge, includes no agent (server/expert, server/nav, server/agents) and no
  server layer;
- server/service is only the gRPC layer: no SQLite, no Slurm, no digests;
- server/web includes nothing of server/service;
- server/jobs' and server/leaderboard's headers hold no gRPC server type.
"""
import os
import re
import sys

SRC = os.environ.get("GNBENCH_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
)
SERVER = os.path.join(SRC, "server")
failures = []


def sources(module, exts=(".cc", ".h")):
    for root, _, files in os.walk(os.path.join(SERVER, module)):
        for f in sorted(files):
            if f.endswith(exts):
                path = os.path.join(root, f)
                with open(path, encoding="utf-8") as fh:
                    yield os.path.relpath(path, SRC), fh.read()


def check(ok, what):
    if not ok:
        failures.append(what)


modules = sorted(d for d in os.listdir(SERVER) if os.path.isdir(os.path.join(SERVER, d)))
arrows = {m: {} for m in modules}  # module -> {included module: a file that includes it}
for m in modules:
    for path, text in sources(m):
        for inc in re.findall(r'#include "server/([a-z_]+)/', text):
            if inc != m:
                arrows[m].setdefault(inc, path)


def find_cycle():
    state = {}

    def visit(u, path):
        state[u] = 1
        for v in sorted(arrows.get(u, {})):
            if state.get(v) == 1:
                return path + [u, v]
            if not state.get(v):
                c = visit(v, path + [u])
                if c:
                    return c
        state[u] = 2
        return None

    for m in modules:
        if not state.get(m):
            c = visit(m, [])
            if c:
                return c
    return None


cycle = find_cycle()
check(cycle is None, "the modules' includes form a cycle: %s" % " -> ".join(cycle or []))
for bad in ("expert", "nav", "agents", "jobs", "service", "leaderboard", "web", "app", "workers"):
    check(
        bad not in arrows["eval"],
        "server/eval includes server/%s (%s)" % (bad, arrows["eval"].get(bad)),
    )
check(
    "service" not in arrows["web"],
    "server/web includes server/service (%s)" % arrows["web"].get("service"),
)
for path, text in sources("service"):
    for word in re.findall(r'sqlite3\.h|"sbatch|"squeue|sha256|digest', text, re.I):
        failures.append("%s: %r: server/service is only the gRPC layer" % (path, word))
for m in ("jobs", "leaderboard"):
    for path, text in sources(m, (".h",)):
        for t in re.findall(r"ServerContext|ServerReaderWriter|ServerWriter|ServerReader", text):
            failures.append("%s: %s: no gRPC server type in the job engine's interface" % (path, t))

for f in failures:
    print("FAIL:", f)
print(
    "layout: %d modules, %d arrows, %d failures"
    % (len(modules), sum(map(len, arrows.values())), len(failures))
)
sys.exit(1 if failures else 0)
