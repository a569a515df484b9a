#!/usr/bin/env python3
"""The source tree's sizes: no source or test file over 500 lines (C++, Python, shell,
JavaScript), and no function over 80 lines (a C++ function defined at a namespace's top level, a
Python def, a shell function), tables of data being the only exception (EXEMPT below).

A C++ function is found by its signature starting in column 0 (the Google style of the tree:
namespaces are not indented) and ends at the next '}' in column 0; a Python def ends where the
indentation returns to the def's; a shell function ends at the '}' at its own indentation.
"""
import os
import re
import sys

SRC = os.environ.get("GNBENCH_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
)
FOLDERS = ["server", "client", "maps", "tests", "scripts", ".ci"]
MAX_FILE, MAX_FUNCTION = 500, 80
EXEMPT = {}  # "path:function" -> why (tables of data); none today
CPP = (".cc", ".h", ".cpp")
NOT_A_FUNCTION = re.compile(r"(//|#|}|namespace|using|template|extern|static_assert)")
DECLARATION = re.compile(r"(class|struct|enum|union)\b[^(]*$")


def is_shell(path):
    with open(path, "rb") as f:
        first = f.readline()
    return path.endswith(".sh") or first.startswith(b"#!") and b"bash" in first


def kind(path):
    if path.endswith(CPP):
        return "cpp"
    if path.endswith(".py"):
        return "python"
    if path.endswith(".js"):
        return "js"
    if os.access(path, os.X_OK) and os.path.isfile(path) and is_shell(path):
        return "shell"
    return None


def cpp_functions(lines):
    i = 0
    while i < len(lines):
        line = lines[i]
        if line and not line[0].isspace() and not NOT_A_FUNCTION.match(line):
            if not DECLARATION.match(line):
                k = i
                while (
                    k < len(lines) and not lines[k].rstrip().endswith(("{", ";", "}")) and k - i < 8
                ):
                    k += 1
                head = " ".join(lines[i : k + 1])
                if k < len(lines) and lines[k].rstrip().endswith("{") and "(" in head:
                    if not re.search(r"=\s*[\w:<>,\s]*\{$", lines[k].rstrip()):
                        j = k + 1
                        while j < len(lines) and not lines[j].startswith("}"):
                            j += 1
                        yield i, j - i + 1, line.strip()
                        i = j
        i += 1


def python_functions(lines):
    for i, line in enumerate(lines):
        m = re.match(r"(\s*)(async\s+)?def\s+(\w+)", line)
        if not m:
            continue
        indent, last = len(m.group(1)), i
        for j in range(i + 1, len(lines)):
            t = lines[j]
            if t.strip():
                if len(t) - len(t.lstrip()) <= indent and not t.lstrip().startswith((")", "]")):
                    break
                last = j
        yield i, last - i + 1, m.group(3)


def shell_functions(lines):
    for i, line in enumerate(lines):
        m = re.match(r"^(\s*)([A-Za-z_][\w-]*)\s*\(\)\s*\{", line)
        if not m or line.rstrip().endswith("}"):
            continue
        indent = m.group(1)
        j = i + 1
        while j < len(lines) and not re.match(re.escape(indent) + r"\}", lines[j]):
            j += 1
        yield i, j - i + 1, m.group(2)


FUNCTIONS = {"cpp": cpp_functions, "python": python_functions, "shell": shell_functions}


def main():
    failures, files = [], 0
    for folder in FOLDERS:
        for root, dirs, names in os.walk(os.path.join(SRC, folder)):
            dirs[:] = [d for d in dirs if d not in ("node_modules", "__pycache__", "regressions")]
            for name in sorted(names):
                path = os.path.join(root, name)
                k = kind(path)
                if not k:
                    continue
                files += 1
                rel = os.path.relpath(path, SRC)
                with open(path, encoding="utf-8", errors="replace") as f:
                    lines = f.read().split("\n")
                if len(lines) - 1 > MAX_FILE:
                    failures.append(f"{rel}: {len(lines) - 1} lines, over {MAX_FILE}")
                for start, n, fn in FUNCTIONS.get(k, lambda _: [])(lines):
                    if n > MAX_FUNCTION and f"{rel}:{fn}" not in EXEMPT:
                        failures.append(
                            f"{rel}:{start + 1}: {fn[:60]}: {n} lines, over {MAX_FUNCTION}"
                        )
    for f in failures:
        print("sizes:", f)
    print(f"sizes: {files} files, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
