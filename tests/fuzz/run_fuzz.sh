#!/usr/bin/env bash
# Build the libFuzzer harnesses (clang, -fsanitize=fuzzer,address,undefined) directly from src/ and
# run them.
#
# Usage: tests/fuzz/run_fuzz.sh [seconds_per_target] [runs]
#   seconds_per_target  -max_total_time of each run (default 30)
#   runs                -runs cap of each run (default: none, time only)
# Environment:
#   FUZZ_OUT=dir        build/corpus/artifact directory (default build-fuzz)
#   FUZZ_TARGETS="..."  harnesses to run (default: linalg gp3p homography relpose sdp)
#   FUZZ_SPLIT=1        one run per public entry point (FZ_ONLY=<name>) instead of one per harness
#   FUZZ_ENTRIES="..."  with FUZZ_SPLIT=1: only these entry points (names as in the harnesses)
#   FUZZ_JOBS=N         runs in parallel (default 1)
#   FUZZ_EXTRA="..."    extra libFuzzer flags
#   FZ_SKIP_EXTREME=1, FZ_ALLOW_STATUS=-8,..  passed to the harnesses (see fuzz_common.h)
#   FUZZ_CORE_CMP=0     compile the core without comparison tracing (-fno-sanitize-coverage=trace-cmp):
#                       edge coverage, ASan and UBSan stay; the harnesses keep it. In the dense
#                       kernels (eig, PEP14) the tracing of loop-bound compares was ~70 % of the time
#                       and guides nothing (the data are doubles), so long campaigns use this.
# The corpus of every run is kept in $FUZZ_OUT/corpus/<run> and grows across invocations; crashes
# go to $FUZZ_OUT/artifacts/<run>-crash-*. Per-harness runs first replay tests/fuzz/regressions/<harness>/*
# (recorded findings: a selector byte + the payload; replay one by hand with
# `FZ_DUMP=1 $FUZZ_OUT/bin/fuzz_<harness> tests/fuzz/regressions/<harness>/<file>`, which prints the arrays). Exit status 1 if any run found a contract violation,
# a sanitizer error or a crash, 2 if a harness does not build.
# Example (the CI short run): tests/fuzz/run_fuzz.sh 30
# Example (long campaign, one entry point): FUZZ_SPLIT=1 FUZZ_ENTRIES=p3p tests/fuzz/run_fuzz.sh 3600 10000000
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SECS="${1:-30}"
RUNS="${2:-}"
OUT="${FUZZ_OUT:-$ROOT/build-fuzz}"
TARGETS="${FUZZ_TARGETS:-linalg gp3p homography relpose sdp}"
JOBS="${FUZZ_JOBS:-1}"
CC="${FUZZ_CC:-clang}"
mkdir -p "$OUT/bin" "$OUT/corpus" "$OUT/artifacts" "$OUT/logs"

command -v "$CC" >/dev/null || { echo "run_fuzz: $CC not found (apt-get install clang libclang-rt-14-dev)"; exit 2; }

# The core sources (the optional LAPACKE backend is not part of the core).
SRCS=()
for f in "$ROOT"/src/*/*.c; do
  case "$f" in */src/lapacke/*) continue ;; esac
  SRCS+=("$f")
done

CFLAGS=(-std=c99 -g -O1 -Wall -Wextra -Wpedantic -Werror -fno-omit-frame-pointer
        -fsanitize=address,undefined -fno-sanitize-recover=all
        -I"$ROOT/include" -I"$ROOT/src")

# The core is compiled once (instrumented for coverage and the sanitizers) into objects, each
# rebuilt only when its source or a header is newer; the harnesses link against them.
mkdir -p "$OUT/obj"
CORE_COV=(-fsanitize=fuzzer-no-link)
[ "${FUZZ_CORE_CMP:-1}" = 0 ] && CORE_COV+=(-fno-sanitize-coverage=trace-cmp)
# Objects built with other flags are rebuilt.
flagstamp="$OUT/obj/flags"
if [ "$(cat "$flagstamp" 2>/dev/null)" != "$CC ${CFLAGS[*]} ${CORE_COV[*]}" ]; then
  rm -f "$OUT"/obj/*.o
  echo "$CC ${CFLAGS[*]} ${CORE_COV[*]}" >"$flagstamp"
fi
newest_hdr=$(find "$ROOT/include" "$ROOT/src" -name '*.h' -printf '%T@ %p\n' 2>/dev/null | sort -n | tail -1 | cut -d' ' -f2)
OBJS=()
tocompile=()
for f in "${SRCS[@]}"; do
  rel="${f#"$ROOT"/src/}"
  o="$OUT/obj/${rel//\//__}.o"
  OBJS+=("$o")
  if [ ! -f "$o" ] || [ "$f" -nt "$o" ] || { [ -n "$newest_hdr" ] && [ "$newest_hdr" -nt "$o" ]; }; then
    tocompile+=("$f")
  fi
done
build_rc=0
if [ ${#tocompile[@]} -gt 0 ]; then
  echo "== compile ${#tocompile[@]} core sources (sanitizers + fuzzer coverage)"
  printf '%s\n' "${tocompile[@]}" | xargs -P "$JOBS" -I{} sh -c '
    f="$1"; shift; root="$1"; shift; out="$1"; shift
    rel="${f#"$root"/src/}"; o="$out/obj/$(echo "$rel" | sed "s|/|__|g").o"
    "$@" -c "$f" -o "$o" 2>"$o.log" || { echo "run_fuzz: $rel does not compile:"; head -5 "$o.log"; rm -f "$o"; exit 1; }' _ {} "$ROOT" "$OUT" "$CC" "${CFLAGS[@]}" "${CORE_COV[@]}" \
    || build_rc=2
fi
# An archive, so that a harness pulls in only the objects it needs (a module that does not build
# breaks only the harnesses that use it).
rm -f "$OUT/obj/libcpose_fuzz.a"
present=()
for o in "${OBJS[@]}"; do [ -f "$o" ] && present+=("$o"); done
ar rcs "$OUT/obj/libcpose_fuzz.a" "${present[@]}"

for t in $TARGETS; do
  src="$ROOT/tests/fuzz/fuzz_$t.c"
  bin="$OUT/bin/fuzz_$t"
  echo "== link fuzz_$t"
  if ! "$CC" "${CFLAGS[@]}" -fsanitize=fuzzer "$src" "$OUT/obj/libcpose_fuzz.a" -lm -o "$bin" 2>"$OUT/logs/build_$t.log"; then
    echo "run_fuzz: fuzz_$t does not build:"; head -20 "$OUT/logs/build_$t.log"; build_rc=2
    rm -f "$bin"
  fi
done

# Entry point names of a harness: the string table `names[]` at its top.
entries_of() {
  sed -n '/static const char \*const names\[\] = {/,/};/p' "$ROOT/tests/fuzz/fuzz_$1.c" | grep -o '"[a-z0-9_]*"' | tr -d '"'
}

RUNLIST=()
for t in $TARGETS; do
  [ -x "$OUT/bin/fuzz_$t" ] || continue
  if [ "${FUZZ_SPLIT:-0}" = 1 ]; then
    for e in $(entries_of "$t"); do
      if [ -n "${FUZZ_ENTRIES:-}" ] && ! printf '%s\n' $FUZZ_ENTRIES | grep -qx "$e"; then continue; fi
      RUNLIST+=("$t:$e")
    done
  else
    RUNLIST+=("$t:")
  fi
done

run_one() {
  local t="${1%%:*}" e="${1#*:}"
  local name="$t${e:+-$e}"
  local corpus="$OUT/corpus/$name" log="$OUT/logs/$name.log"
  mkdir -p "$corpus"
  local args=(-max_total_time="$SECS" -max_len=4096 -print_final_stats=1 -timeout=60 -rss_limit_mb=2048
              -artifact_prefix="$OUT/artifacts/$name-")
  local regdir="$ROOT/tests/fuzz/regressions/$t" seeds=()
  if [ -z "$e" ] && [ -d "$regdir" ] && [ -n "$(ls -A "$regdir" 2>/dev/null)" ]; then
    # Replay the recorded findings first (each file: selector byte + payload), then seed the corpus with them.
    if ! "$OUT/bin/fuzz_$t" "$regdir"/* >"$OUT/logs/$name-replay.log" 2>&1; then
      printf '%-40s FAIL   replay of tests/fuzz/regressions/%s (log %s)\n' "$name" "$t" "$OUT/logs/$name-replay.log"
      grep -h -B1 -A2 'CONTRACT VIOLATION\|ERROR: AddressSanitizer\|runtime error' "$OUT/logs/$name-replay.log" | grep -v '^ *#' | head -6
      return 1
    fi
    seeds=("$regdir")
  fi
  [ -n "$RUNS" ] && args+=(-runs="$RUNS")
  local t0 t1
  t0=$(date +%s)
  # shellcheck disable=SC2086
  FZ_ONLY="$e" "$OUT/bin/fuzz_$t" "${args[@]}" ${FUZZ_EXTRA:-} "$corpus" "${seeds[@]}" >"$log" 2>&1
  local rc=$?
  t1=$(date +%s)
  local execs
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  local counts
  counts=$(grep 'FZ-COUNTS' "$log" | tail -1 | sed 's/ *(executions.*//')
  if [ $rc -eq 0 ]; then
    printf '%-40s ok     %10s execs %5ss %s\n' "$name" "${execs:-?}" "$((t1 - t0))" "$counts"
  else
    printf '%-40s FAIL   %10s execs %5ss (rc %s, log %s)\n' "$name" "${execs:-?}" "$((t1 - t0))" "$rc" "$log"
    grep -h -A2 'CONTRACT VIOLATION\|ERROR: AddressSanitizer\|runtime error\|ERROR: libFuzzer' "$log" | head -6
  fi
  return $rc
}

fail=0
if [ "$JOBS" -le 1 ]; then
  for r in "${RUNLIST[@]}"; do run_one "$r" || fail=1; done
else
  rm -f "$OUT"/logs/rc.*
  i=0
  for r in "${RUNLIST[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do sleep 0.5; done
    ( run_one "$r"; echo $? >"$OUT/logs/rc.$i" ) &
    i=$((i + 1))
  done
  wait
  for f in "$OUT"/logs/rc.*; do [ "$(cat "$f")" = 0 ] || fail=1; done
fi
[ $fail -ne 0 ] && { echo "run_fuzz: FAILED (artifacts in $OUT/artifacts)"; exit 1; }
[ "$build_rc" -ne 0 ] && { echo "run_fuzz: some harnesses did not build"; exit 2; }
echo "run_fuzz: all runs clean"
exit 0
