#!/usr/bin/env bash
# Every benchmark of the solver issues in one command; JSON and PNG figures go to results/.
#   tools/bench/run_all.sh [quick|full]
# quick (default): reduced trial counts (about 6 min on the 2-core VM); full: the issues' counts
# (1e5-1e6 trials; 37 min there, 24 of them the SDP against Clarabel). Peers (poselib,
# opencv-python-headless, cvxpy/Clarabel) come from PyPI.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
MODE="${1:-quick}"
START=$SECONDS
hms() { printf '%02d:%02d:%02d' $(($1 / 3600)) $(($1 % 3600 / 60)) $(($1 % 60)); }
tools/setup_env.sh bench
PY="$ROOT/.venv/bin/python"
BUILD="$ROOT/build-bench"
OUT="$ROOT/results"
mkdir -p "$OUT"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCPOSE_BUILD_TESTS=OFF -DCPOSE_BUILD_TOOLS=ON >/dev/null
cmake --build "$BUILD" -j "$(nproc)" >/dev/null || { echo "build failed"; exit 1; }
# The Python benchmarks put bindings/python first on sys.path: build the extension there too.
"$PY" bindings/python/cpose_build.py --inplace >/dev/null || { echo "extension build failed"; exit 1; }

if [ "$MODE" = full ]; then T=100000; TH=1000000; TR=100; TS=100; TF=100000; else T=10000; TH=100000; TR=100; TS=20; TF=10000; fi
failed=()
NSTEPS=$(grep -c '^step ' "${BASH_SOURCE[0]}")   # the step lines below
K=0
# The Python loops draw a live progress bar (tools/bench/progress.py) on the terminal when there is
# one, while their logs get only a few plain lines.
if [ -t 1 ] && [ -z "${CPOSE_PROGRESS_TTY:-}" ] && (: > /dev/tty) 2>/dev/null; then export CPOSE_PROGRESS_TTY=/dev/tty; fi
step() {  # step NAME command...
  local name="$1"; shift
  K=$((K + 1))
  echo "== [step $K of $NSTEPS, elapsed $(hms $((SECONDS - START)))] $name: $*"
  local t0=$SECONDS
  if "$@" > "$OUT/$name.log" 2>&1; then
    echo "   ok ($((SECONDS - t0)) s), log: results/$name.log"
    tail -n 25 "$OUT/$name.log" | sed 's/^/   | /'
  else
    echo "   FAILED ($((SECONDS - t0)) s), log: results/$name.log"; failed+=("$name")
    tail -n 15 "$OUT/$name.log" | sed 's/^/   | /'
  fi
}
step linalg_c        "$BUILD/bench_linalg" --trials 51
step gp3p            "$PY" tools/bench/bench_gp3p.py --trials "$T" --json "$OUT/gp3p.json"
step gp3p_c_pep14    "$BUILD/bench_gp3p" --method pep14
step gp3p_c_octic    "$BUILD/bench_gp3p" --method octic
step octic           "$PY" tools/bench/bench_octic.py --trials "$T" --json "$OUT/octic.json"
step p3p             "$PY" tools/bench/bench_p3p.py --trials "$T" --json "$OUT/p3p.json"
step callgrind       tools/bench/callgrind_minimal.sh "$BUILD" 1000
step callgrind_peers "$PY" tools/bench/callgrind_peers.py "$BUILD" 1000
step homography      "$PY" tools/bench/bench_homography.py --trials "$T" --c-trials "$TH" --build "$BUILD" --json "$OUT/homography.json"
step relpose         "$PY" tools/bench/bench_relpose.py --trials "$TR" --json "$OUT/relpose.json"
step relpose_c       "$BUILD/bench_relpose" --trials 51 --json "$OUT/relpose_c.json"
step sdp             "$PY" tools/bench/bench_sdp.py --trials "$TS" --json "$OUT/sdp.json"
step sdp_c           "$BUILD/bench_sdp" --trials "$TS" --n 7 --n 8 --n 9 --n 12 --n 100 --n 1000
step sweeps          "$PY" tools/bench/degeneracy_sweeps.py --trials "$TR"
step threads         "$BUILD/thread_stress" 100000
step figures         "$PY" tools/bench/figures.py --trials "$TF" --results "$OUT"
echo
echo "wall time $(hms $((SECONDS - START))) ($MODE)"
if [ ${#failed[@]} -eq 0 ]; then echo "all benchmarks ran; results in results/"; else echo "failed: ${failed[*]}"; exit 1; fi
