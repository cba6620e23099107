#!/usr/bin/env bash
# The main job: build cpose and run the demo on the real data bundled in data/.
# Extra arguments go to the demo (e.g. --gp3p my.csv, --relpose pairs.csv; see tools/demo/README.md).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
tools/setup_env.sh test >/dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCPOSE_WITH_LAPACKE=ON -DCPOSE_BUILD_PYTHON=ON \
      -DCPOSE_PYTHON="$ROOT/.venv/bin/python" >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)" --target cpose_demo >/dev/null
exec build/cpose_demo --data "$ROOT/data" "$@"
