#!/usr/bin/env bash
# Robustness checks beyond the test suite, run by CI after `scripts/d3dmc.sh test`:
#   scripts/robustness.sh sanitize   the whole test suite built with ASan and UBSan (build-asan/)
#   scripts/robustness.sh fuzz [S]   every libFuzzer target for S seconds (default 40), seeded from
#                                    conformance/ (build-fuzz/); new crashes are saved in
#                                    build-fuzz/findings/ and fail the run
#   scripts/robustness.sh all [S]    both
# Environment: FUZZ_JOBS (default 1) parallel fuzzers. Findings that were fixed belong in
# fuzz/regressions/TARGET/, which the ordinary test suite replays.
set -euo pipefail
cd "$(dirname "$0")/.."

targets=(stream p_mesh i_mesh obj ply animation)

sanitize() {
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DD3DMC_SANITIZE=ON
  cmake --build build-asan -j"$(nproc)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
}

fuzz() {
  local seconds="${1:-40}"
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DD3DMC_FUZZ=ON
  cmake --build build-fuzz -j"$(nproc)"
  build-fuzz/fuzz/make_seeds build-fuzz/seeds >/dev/null
  mkdir -p build-fuzz/findings
  local failed=0
  for t in "${targets[@]}"; do
    mkdir -p "build-fuzz/corpus/$t"
    echo "== fuzz_$t for ${seconds} s"
    # Regressions first: each past finding must run clean.
    build-fuzz/fuzz/fuzz_"$t" -runs=0 fuzz/regressions/"$t" build-fuzz/seeds/"$t" 2>&1 | tail -1
    if ! build-fuzz/fuzz/fuzz_"$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
        -max_len=65536 -jobs="${FUZZ_JOBS:-1}" -workers="${FUZZ_JOBS:-1}" -print_final_stats=1 \
        -artifact_prefix="build-fuzz/findings/$t-" "build-fuzz/corpus/$t" "build-fuzz/seeds/$t" \
        > "build-fuzz/fuzz_$t.log" 2>&1; then
      echo "fuzz_$t found a problem: build-fuzz/fuzz_$t.log, build-fuzz/findings/"
      tail -40 "build-fuzz/fuzz_$t.log"
      failed=1
    fi
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/fuzz_$t.log" || true
  done
  return $failed
}

case "${1:-}" in
  sanitize) sanitize ;;
  fuzz) fuzz "${2:-}" ;;
  all) sanitize; fuzz "${2:-}" ;;
  *) echo "usage: $0 sanitize|fuzz [SECONDS]|all [SECONDS]" >&2; exit 2 ;;
esac
