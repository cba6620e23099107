#!/usr/bin/env bash
# Reliability stage of the test suite (issue 7), <= 8 minutes on 2 cores:
#   (a) sanitizer build (cmake -DCPOSE_SANITIZE=ON: ASan + UBSan, -fno-sanitize-recover) of the Check
#       suites, run through ctest, and the pytest suite against an ASan/UBSan build of the cffi
#       extension (the interpreter itself is not instrumented, so libasan is LD_PRELOADed and leak
#       detection is off for the Python process: CPython's own allocations are not leaks of cpose);
#   (b) valgrind memcheck (--error-exitcode=99 --exit-on-first-error=yes) over every Check executable
#       of an uninstrumented build, each run to the end: memcheck is ~50x slower, so the randomised
#       tests run on CPOSE_TEST_TRIALS_SCALE (default 0.05) of their trials (at least 200 each,
#       tests/c/testutil.h: tu_trials) and the thread test on CPOSE_THREAD_CALLS (default 400) calls
#       per thread; set CPOSE_TEST_TRIALS_SCALE=1 for the full counts. An executable that outlives
#       CPOSE_VALGRIND_CAP seconds (default 300, 0 = none) fails the stage;
#   (c) the symbol check (no heap, no I/O, and no writable global data in the core objects);
#   (d) the short fuzz run: every libFuzzer harness for CPOSE_FUZZ_SECONDS (default 30) s, after
#       replaying the recorded findings in tests/fuzz/regressions.
# Usage: tools/ci_reliability.sh            (all stages)
#        tools/ci_reliability.sh asan valgrind symbols fuzz   (a subset, in this order)
# Environment: CPOSE_VALGRIND_CAP (s, default 300), CPOSE_TEST_TRIALS_SCALE (valgrind stage, default
# 0.05), CPOSE_THREAD_CALLS (valgrind stage, default 400), CPOSE_FUZZ_SECONDS (default 30), JOBS.
# Build directories: build-reliability/{asan,release,fuzz,pyasan}. Exit status: number of failed stages.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"
PY="${CPOSE_PYTHON:-$ROOT/.venv/bin/python}"
OUT="$ROOT/build-reliability"
CAP="${CPOSE_VALGRIND_CAP:-300}"
VG_SCALE="${CPOSE_TEST_TRIALS_SCALE:-0.05}"
VG_THREAD_CALLS="${CPOSE_THREAD_CALLS:-400}"
FUZZ_SECONDS="${CPOSE_FUZZ_SECONDS:-30}"
STAGES="${*:-asan valgrind symbols fuzz}"
mkdir -p "$OUT"
failed=0
T0=$(date +%s)
stamp() { echo "   [$(( $(date +%s) - T0 )) s]"; }

for stage in $STAGES; do
case "$stage" in
asan)
  echo "== (a) ASan + UBSan build of the Check suites"
  if cmake -S . -B "$OUT/asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCPOSE_SANITIZE=ON -DCPOSE_WITH_LAPACKE=ON \
        -DCPOSE_BUILD_TOOLS=OFF -DCPOSE_BUILD_PYTHON=OFF >"$OUT/asan-cmake.log" 2>&1 \
     && cmake --build "$OUT/asan" -j "$JOBS" >"$OUT/asan-build.log" 2>&1; then
    # halt_on_error: the first report fails the test; OpenBLAS (the LAPACKE oracle) is not instrumented.
    if ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1" \
       UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
       ctest --test-dir "$OUT/asan" -R '^c_' -j "$JOBS" --output-on-failure >"$OUT/asan-ctest.log" 2>&1; then
      echo "   Check suites clean under ASan+UBSan: $(grep -c 'Passed' "$OUT/asan-ctest.log") executables"
    else
      echo "   FAIL: Check suites under ASan+UBSan (log $OUT/asan-ctest.log)"; grep -E 'Failed|ERROR|runtime error' "$OUT/asan-ctest.log" | head -20
      failed=$((failed + 1))
    fi
  else
    echo "   FAIL: sanitizer build (logs $OUT/asan-*.log)"; tail -20 "$OUT/asan-build.log"; failed=$((failed + 1))
  fi
  stamp
  echo "== (a) pytest against an ASan+UBSan build of the extension"
  LIBASAN="$(${CC:-cc} -print-file-name=libasan.so)"
  if [ ! -x "$PY" ] || [ ! -f "$LIBASAN" ]; then
    echo "   FAIL: need $PY and libasan ($LIBASAN)"; failed=$((failed + 1))
  else
    PYB="$OUT/pyasan/bindings/python"
    rm -rf "$OUT/pyasan"; mkdir -p "$PYB/cpose"
    cp bindings/python/cpose_build.py "$PYB/"
    cp bindings/python/cpose/*.py "$PYB/cpose/"
    if CPOSE_SOURCE_DIR="$ROOT" CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g" \
       LDFLAGS="-fsanitize=address,undefined" "$PY" "$PYB/cpose_build.py" --inplace >"$OUT/pyasan-build.log" 2>&1; then
      # The extension is linked with --unresolved-symbols=ignore-all (dev build): check it is complete.
      if LD_PRELOAD="$LIBASAN" ASAN_OPTIONS=detect_leaks=0 PYTHONPATH="$PYB" "$PY" -c "import cpose, sys; print(cpose.__file__)" \
           >"$OUT/pyasan-import.log" 2>&1 && grep -q "$PYB" "$OUT/pyasan-import.log"; then
        if LD_PRELOAD="$LIBASAN" ASAN_OPTIONS="detect_leaks=0:halt_on_error=1:abort_on_error=1" \
           UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" PYTHONPATH="$PYB" CPOSE_SOURCE_DIR="$ROOT" \
           "$PY" -m pytest -q -p no:cacheprovider tests/python >"$OUT/pyasan-pytest.log" 2>&1; then
          echo "   pytest clean under ASan+UBSan: $(tail -1 "$OUT/pyasan-pytest.log")"
        else
          echo "   FAIL: pytest under ASan+UBSan (log $OUT/pyasan-pytest.log)"; tail -15 "$OUT/pyasan-pytest.log"; failed=$((failed + 1))
        fi
      else
        echo "   FAIL: the ASan extension does not import"; cat "$OUT/pyasan-import.log" | tail -5; failed=$((failed + 1))
      fi
    else
      echo "   FAIL: ASan build of the extension (log $OUT/pyasan-build.log)"; tail -10 "$OUT/pyasan-build.log"; failed=$((failed + 1))
    fi
  fi
  stamp
  ;;
valgrind)
  echo "== (b) valgrind memcheck over every Check executable, to the end (trials x ${VG_SCALE}, cap ${CAP}s each)"
  if ! command -v valgrind >/dev/null; then echo "   FAIL: valgrind not installed"; failed=$((failed + 1)); continue; fi
  # An uninstrumented build with debug info: reuse the main build when run_tests.sh made one.
  if [ -f build/CMakeCache.txt ] && grep -q 'CPOSE_SANITIZE:BOOL=OFF' build/CMakeCache.txt; then VB=build; else VB="$OUT/release"; fi
  if ! { cmake -S . -B "$VB" -DCPOSE_WITH_LAPACKE=ON >"$OUT/vg-cmake.log" 2>&1 && cmake --build "$VB" -j "$JOBS" >"$OUT/vg-build.log" 2>&1; }; then
    echo "   FAIL: build $VB"; tail -10 "$OUT/vg-build.log"; failed=$((failed + 1)); continue
  fi
  mkdir -p "$OUT/valgrind"
  vg_one() {
    local exe="$1" name log rc
    name=$(basename "$exe"); log="$OUT/valgrind/$name.log"
    local to=()
    [ "$CAP" != 0 ] && to=(timeout -k 5 -s TERM "$CAP")
    # memcheck errors exit with 99 (the suite's own failures exit with 1); CK_FORK=no: one process.
    local t0=$SECONDS
    # OPENBLAS_NUM_THREADS=1: the LAPACKE oracle's worker threads only slow memcheck down
    CK_FORK=no OPENBLAS_NUM_THREADS=1 CPOSE_SOURCE_DIR="$ROOT" CPOSE_TEST_TRIALS_SCALE="$VG_SCALE" CPOSE_THREAD_CALLS="$VG_THREAD_CALLS" \
      "${to[@]}" valgrind --tool=memcheck --error-exitcode=99 --exit-on-first-error=yes \
      --track-origins=yes --leak-check=full --errors-for-leak-kinds=definite --show-leak-kinds=definite \
      "$exe" >"$log" 2>&1
    rc=$?
    case $rc in
      0) echo "   $name: complete, 0 memcheck errors ($((SECONDS - t0)) s; $(grep -o '[0-9]*%: Checks: [0-9]*' "$log" | head -1))";;
      1) echo "   FAIL $name: 0 memcheck errors, but the suite itself reports failures under memcheck (log $log)"
         grep -m5 ':[FE]:' "$log"; return 1;;
      124|137|143) echo "   FAIL $name: did not finish within ${CAP}s under memcheck (log $log)"; return 1;;
      *) echo "   FAIL $name: memcheck rc $rc (log $log)"; grep -m5 -A6 '==[0-9]*== [A-Z][a-z]' "$log" | grep -v 'Memcheck\|Copyright\|Using Valgrind\|Command' | head -14; return 1;;
    esac
  }
  vg_fail=0
  # The slowest under memcheck first, then the rest, JOBS at a time as slots free up (the stage takes
  # about max(longest, total / JOBS)).
  exes=$( { for h in test_sdp test_sdp_lapacke test_gp3p test_homography; do [ -x "$VB/tests/$h" ] && echo "$VB/tests/$h"; done
            find "$VB/tests" -maxdepth 1 -type f -executable -name 'test_*' | sort; } | awk '!seen[$0]++')
  running=0
  for exe in $exes; do
    if [ "$running" -ge "$JOBS" ]; then wait -n || vg_fail=1; running=$((running - 1)); fi
    vg_one "$exe" &
    running=$((running + 1))
  done
  while [ "$running" -gt 0 ]; do wait -n || vg_fail=1; running=$((running - 1)); done
  [ $vg_fail -ne 0 ] && failed=$((failed + 1))
  stamp
  ;;
symbols)
  echo "== (c) symbol check of the core: no heap, no I/O, no writable global or static data"
  LIB=""
  for d in "$OUT/release" build "$OUT/asan"; do [ -f "$d/libcpose.a" ] && { LIB="$d/libcpose.a"; break; }; done
  if [ -z "$LIB" ]; then
    cmake -S . -B "$OUT/release" -DCPOSE_WITH_LAPACKE=ON >/dev/null 2>&1 && cmake --build "$OUT/release" -j "$JOBS" --target cpose >/dev/null 2>&1
    LIB="$OUT/release/libcpose.a"
  fi
  if cmake -DLIB="$LIB" -P tests/check_symbols.cmake >"$OUT/symbols.log" 2>&1; then
    echo "   no heap / I/O references ($(grep -o 'core external references: .*' "$OUT/symbols.log" | cut -c1-160)...)"
  else
    echo "   FAIL: $(grep -i 'forbidden' "$OUT/symbols.log")"; failed=$((failed + 1))
  fi
  # Writable data: a non-empty .data / .bss / .tdata / .tbss section (.data.rel.ro is read-only after
  # relocation and allowed) or a D/B/C symbol in any core object.
  W=$(size -A "$LIB" 2>/dev/null | awk '/\(ex / {obj=$1} $1 ~ /^\.(data|bss|tdata|tbss)/ && $1 !~ /^\.data\.rel\.ro/ && $2 > 0 {print obj, $1, $2}')
  W="$W$(nm -A --defined-only "$LIB" 2>/dev/null | awk '$3 ~ /^[DBC]$/')"
  if [ -n "$W" ]; then
    echo "   FAIL: writable global/static data in the core:"; echo "$W" | head -20; failed=$((failed + 1))
  else
    echo "   no writable global or static data (size -A: .data/.bss/.tdata/.tbss empty in every object of $(basename "$LIB"))"
  fi
  stamp
  ;;
fuzz)
  echo "== (d) short fuzz run: every harness ${FUZZ_SECONDS}s (ASan+UBSan, tests/fuzz/run_fuzz.sh)"
  # A fixed seed (reproducible CI), and the output checks skipped for inputs beyond 1e150 / below
  # 1e-150 (FZ_SKIP_EXTREME: results there may not be representable; that class is covered by the
  # x 1e+-150 columns of test_bad_input and by strict runs of tests/fuzz/run_fuzz.sh).
  if FUZZ_OUT="$OUT/fuzz" FUZZ_JOBS="$JOBS" FZ_SKIP_EXTREME="${FZ_SKIP_EXTREME:-1}" FUZZ_EXTRA="${FUZZ_EXTRA:--seed=20261212}" \
     tests/fuzz/run_fuzz.sh "$FUZZ_SECONDS" >"$OUT/fuzz.log" 2>&1; then
    grep -E '^(linalg|gp3p|homography|relpose|sdp) ' "$OUT/fuzz.log" | cut -c1-80
  else
    echo "   FAIL: fuzz run (log $OUT/fuzz.log)"; grep -E 'FAIL|CONTRACT|ERROR|does not' "$OUT/fuzz.log" | head -20; failed=$((failed + 1))
  fi
  stamp
  ;;
*) echo "unknown stage $stage"; failed=$((failed + 1));;
esac
done
echo "== reliability: $failed failed stage(s), $(( $(date +%s) - T0 )) s"
exit $failed
