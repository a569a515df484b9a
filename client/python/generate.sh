#!/usr/bin/env bash
# Generates the Python stubs of proto/gnbench.proto into OUT (default: build/python) with protoc and
# Debian's grpc_python_plugin (packages protobuf-compiler, protobuf-compiler-grpc).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$root/build/python}
mkdir -p "$out"
protoc -I "$root" --python_out="$out" --grpc_out="$out" \
  --plugin=protoc-gen-grpc="$(command -v grpc_python_plugin)" "$root/proto/gnbench.proto"
echo "$out"
