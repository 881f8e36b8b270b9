#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, clang, ASan + UBSan) in build-fuzz and runs each one.
# Usage: scripts/fuzz.sh [SECONDS]        each harness for SECONDS (default 60), corpus kept in
#                                         build-fuzz/corpus/<harness> between runs
#        scripts/fuzz.sh --runs N         each harness for N executions from the committed seeds
#                                         only, -seed=1 (deterministic; what CI runs)
#        scripts/fuzz.sh ... -- NAME...   only these harnesses (bvh, prompt, ...)
# Prints executions, coverage (cov = edges, ft = features) and crashes per harness; a crash
# leaves its input in build-fuzz/artifacts/<harness>/ and makes the script exit 1. The committed
# corpus fuzz/corpus/<harness> holds the seeds and every crash found so far (crash-*), which
# every run executes first.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=time; amount=60
if [ "${1:-}" = "--runs" ]; then mode=runs; amount=${2:?--runs needs a number}; shift 2
elif [ -n "${1:-}" ] && [ "$1" != "--" ]; then amount=$1; shift; fi
[ "${1:-}" = "--" ] && shift
all=(bvh asf_amc motion_json project_json stmc npz glb prompt edit fbx)
if [ $# -gt 0 ]; then harnesses=("$@"); else harnesses=("${all[@]}"); fi

if ! command -v clang++ >/dev/null; then echo "fuzz: clang++ not found (scripts/setup.sh installs it)" >&2; exit 1; fi
jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -gline-tables-only" \
    -DMARIONETTE_FUZZ=ON -DMARIONETTE_TESTS=OFF >/dev/null
fi
cmake --build build-fuzz -j"$jobs" --target fuzz_all >/dev/null

declare -A dict=([bvh]=bvh [asf_amc]=asf [motion_json]=json [project_json]=json [stmc]=stmc [prompt]=prompt [edit]=edit)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
printf '%-13s %10s %8s %8s %8s  %s\n' harness execs cov ft crashes note
for h in "${harnesses[@]}"; do
  exe=build-fuzz/fuzz/fuzz_$h
  art=build-fuzz/artifacts/$h; mkdir -p "$art"
  log=build-fuzz/logs/$h.log; mkdir -p build-fuzz/logs
  if [ "$mode" = runs ]; then
    work=$(mktemp -d); limit=(-runs="$amount" -seed=1)
  else
    work=build-fuzz/corpus/$h; mkdir -p "$work"; limit=(-max_total_time="$amount")
  fi
  opts=(-rss_limit_mb=2048 -timeout=10 -print_final_stats=1 -artifact_prefix="$art/" "${limit[@]}")
  [ -n "${dict[$h]:-}" ] && opts+=(-dict=fuzz/dict/${dict[$h]}.dict)
  before=$(find "$art" -type f | wc -l)
  rc=0
  "$exe" "${opts[@]}" "$work" "fuzz/corpus/$h" >"$log" 2>&1 || rc=$?
  [ "$mode" = runs ] && rm -rf "$work"
  crashes=$(( $(find "$art" -type f | wc -l) - before ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1 || true)
  covline=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1 || true)
  cov=$(echo "$covline" | awk '{print $2}'); ft=$(echo "$covline" | awk '{print $4}')
  note=""
  if [ "$rc" -ne 0 ]; then
    failed=1; note="FAILED (rc $rc): $(grep -m1 -E 'ERROR:|runtime error|SUMMARY' "$log" | cut -c1-100 || true) — see $log"
  fi
  printf '%-13s %10s %8s %8s %8s  %s\n' "$h" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$crashes" "$note"
done
exit "$failed"
