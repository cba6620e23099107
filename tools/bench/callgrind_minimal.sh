#!/bin/sh
# Instructions per call of the minimal solvers, counted with callgrind as the difference between runs
# of N and 2N calls on the same pre-generated instances (tools/bench/bench_minimal_callgrind.c),
# plus the median wall time per call (not under valgrind).
#   tools/bench/callgrind_minimal.sh [BUILD_DIR] [N] [METHODS...]
# Defaults: build directory ./build, N = 2000, methods p3p p3p_persp gp3p_octic gp3p_pep14 gp3p_default
# octic_only pep14_only.
set -eu
BUILD=${1:-build}
N=${2:-2000}
shift 2 2>/dev/null || shift $# 2>/dev/null || true
METHODS=${*:-"p3p p3p_persp gp3p_octic gp3p_pep14 gp3p_default octic_only pep14_only"}
BIN="$BUILD/bench_minimal_callgrind"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
[ -x "$BIN" ] || { echo "missing $BIN (build the tools first)"; exit 1; }
count() { # method ncalls -> total Ir
    valgrind --tool=callgrind --callgrind-out-file="$TMP/cg.out" "$BIN" "$1" "$2" >/dev/null 2>"$TMP/log"
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$TMP/log"
}
printf "%-14s %14s %14s\n" method "instr/call" "median ns/call"
for m in $METHODS; do
    a=$(count "$m" "$N")
    b=$(count "$m" $((2 * N)))
    per=$(( (b - a) / N ))
    ns=$("$BIN" "$m" 100000 --time | sed -n 's/.*median \([0-9.]*\) ns.*/\1/p')
    printf "%-14s %14d %14s\n" "$m" "$per" "$ns"
done
echo "PoseLib (issue 9, gcc 12 -O3, same method): gp3p 11315, p3p (Ding) 1525 instructions per call; on these instances: tools/bench/callgrind_peers.py"
