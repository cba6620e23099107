#!/usr/bin/env bash
# The main job: build cpose and run the demo on the real data bundled in data/.
# Extra arguments go to the demo (e.g. --gp3p my.csv, --relpose pairs.csv; see data/README.md);
# a first argument --python runs the Python counterpart tools/demo/cpose_demo.py instead of the C one.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CALLER="$PWD"   # user file arguments are relative to where the script was called from
cd "$ROOT"
tools/setup_env.sh test >/dev/null
if [ "${1:-}" = --python ]; then
  shift
  cd "$CALLER"
  exec "$ROOT/.venv/bin/python" "$ROOT/tools/demo/cpose_demo.py" --data "$ROOT/data" "$@"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCPOSE_WITH_LAPACKE=ON -DCPOSE_BUILD_PYTHON=ON \
      -DCPOSE_PYTHON="$ROOT/.venv/bin/python" >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)" --target cpose_demo >/dev/null
cd "$CALLER"
exec "$ROOT/build/cpose_demo" --data "$ROOT/data" "$@"
