#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: the normal build, the ASan+UBSan build, then a short
# deterministic run of every fuzz harness (scripts/fuzz.sh --runs).
# MARIONETTE_SKIP_ASAN=1 runs only the normal build (quicker local iterations).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
bash scripts/build.sh release
ctest --test-dir build --output-on-failure -j"$jobs"
if [ "${MARIONETTE_SKIP_ASAN:-0}" != "1" ]; then
  bash scripts/build.sh asan
  # intercept_tls_get_addr=0: LeakSanitizer's tracer crashed (signal 11) scanning a stale dynamic-TLS
  # entry left by a GL driver library the editor tests load and unload; the test itself had passed.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0 LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs"
fi
# Fuzz harnesses (fuzz/, clang): a fixed number of executions each, from the committed corpus
# (seeds + every crash found so far), deterministic. MARIONETTE_SKIP_FUZZ=1 skips it.
if [ "${MARIONETTE_SKIP_FUZZ:-0}" != "1" ]; then
  bash scripts/fuzz.sh --runs 1000
fi
