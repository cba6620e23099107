#!/usr/bin/env bash
# The whole test suite: installs what it needs (tools/setup_env.sh), builds with the LAPACKE oracle
# and the Python binding, runs every Check suite and pytest through ctest, then the reliability
# stage (tools/ci_reliability.sh: ASan+UBSan build of the Check suites and pytest, valgrind
# memcheck, the symbol check, a 30 s fuzz run per harness). About 10 minutes on 2 cores.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
tools/setup_env.sh test
JOBS="$(nproc 2>/dev/null || echo 2)"

echo "== release build + ctest (Check suites, pytest, install consumer, symbol check, codegen)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCPOSE_WITH_LAPACKE=ON -DCPOSE_BUILD_PYTHON=ON \
      -DCPOSE_PYTHON="$ROOT/.venv/bin/python" >/dev/null
cmake --build build -j "$JOBS" >/dev/null
ctest --test-dir build --output-on-failure -j "$JOBS"

echo "== per-suite counts (from build/Testing/Temporary/LastTest.log)"
log=build/Testing/Temporary/LastTest.log
awk '/^[0-9]+\/[0-9]+ Testing: /{name=$3} /^[0-9]+%: Checks: /{print "  " name ": " $0} /^(=+ )?[0-9]+ passed/{print "  " name ": " $0}' "$log"
worst=$(grep -c '^worst ' "$log" || true)
echo "  ($worst worst-error lines in the log; grep '^worst ' $log)"
total=$(grep -c '^[0-9]*/[0-9]* Testing: ' "$log" || true)
failed_tests=$(grep -c '^Test Failed\|Test Failed' "$log" || true)

echo "== reliability stage (tools/ci_reliability.sh)"
tools/ci_reliability.sh   # memcheck runs every Check executable to the end on 5 % of the trials
echo "ctest: $((total - failed_tests)) passed, $failed_tests failed"
