#!/usr/bin/env bash
# Install what cpose needs on a fresh Debian machine, once: apt packages, a virtual environment
# (.venv) with the Python requirements, and the cpose Python package. Re-running does nothing
# that is already done (apt: dpkg-query check; pip: a stamp holding the hash of the inputs).
# Usage: tools/setup_env.sh [test|bench]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
KIND="${1:-test}"
# valgrind, clang and its libFuzzer runtime serve the reliability stage (tools/ci_reliability.sh).
APT_PKGS="cmake check pkg-config liblapacke-dev libopenblas-dev gcc make valgrind clang libclang-rt-14-dev"

missing=""
for p in $APT_PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "== apt-get install:$missing"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing >/dev/null
fi

PY="${CPOSE_PYTHON_BOOTSTRAP:-python3}"
# Debian's own python3 needs python3-venv: `-m venv --help` works without it, ensurepip does not.
if ! "$PY" -c "import ensurepip" >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >/dev/null
fi
VENV="$ROOT/.venv"
if [ ! -x "$VENV/bin/python" ]; then
  echo "== creating $VENV"
  "$PY" -m venv "$VENV"
fi
REQ="$ROOT/tools/requirements-$KIND.txt"
stamp="$VENV/.cpose-req-$KIND"
want=$(cat "$ROOT/tools/requirements-test.txt" "$REQ" | sha256sum | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "== pip install -r $(basename "$REQ")"
  "$VENV/bin/python" -m pip install -q --upgrade pip
  "$VENV/bin/python" -m pip install -q -r "$REQ"
  echo "$want" > "$stamp"
fi

# The binding compiles the C sources into the extension: reinstall only when they changed.
pstamp="$VENV/.cpose-pkg"
pwant=$(cd "$ROOT" && find include src bindings/python -type f \( -name '*.c' -o -name '*.h' -o -name '*.py' -o -name '*.toml' \) \
        -not -path '*/build/*' | LC_ALL=C sort | xargs sha256sum | sha256sum | cut -d' ' -f1)
if [ "$(cat "$pstamp" 2>/dev/null)" != "$pwant" ] || ! "$VENV/bin/python" -c "import cpose" 2>/dev/null; then
  echo "== pip install ./bindings/python"
  "$VENV/bin/python" -m pip install -q --no-build-isolation "$ROOT/bindings/python"
  echo "$pwant" > "$pstamp"
fi
