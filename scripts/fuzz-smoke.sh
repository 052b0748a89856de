#!/usr/bin/env bash
# CI's short fuzz run: builds the libFuzzer targets (fuzz preset: the machine's clang, libstdc++) and runs
# each for SECONDS_EACH (default 30) on a corpus seeded from tests/data and tests/data/hostile. Fails on
# the first crash, leak, sanitizer report or timeout, printing the reproducer. Needs only what
# scripts/setup-deps.sh installs (clang, libclang-rt-14-dev, llvm for the symbolizer). Long runs:
# scripts/fuzz.sh (>= 600 s per target, figures in docs/validation.md).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
jobs="${FUZZ_BUILD_JOBS:-2}"
command -v clang++ >/dev/null || { echo "fuzz-smoke: clang++ not found (scripts/setup-deps.sh installs it)" >&2; exit 1; }
cmake --preset fuzz >/dev/null
targets=(fuzz_dmu_decoder fuzz_reader_dmu fuzz_reader_gyroview fuzz_reader_csv fuzz_reader_increments fuzz_reader_auto)
cmake --build --preset fuzz -j "$jobs" --target "${targets[@]}"
export ASAN_SYMBOLIZER_PATH="${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer || command -v llvm-symbolizer-14 || true)}"
work="build/fuzz/smoke"
rm -rf "$work" && mkdir -p "$work"
status=0
for t in "${targets[@]}"; do
  corpus="$work/corpus/$t"
  mkdir -p "$corpus"
  find tests/data tests/data/hostile -maxdepth 1 -type f ! -name README.md -exec cp {} "$corpus/" \;
  log="$work/$t.log"
  # -error_exitcode / -timeout_exitcode: any finding fails the run; artifacts go to $work.
  if (cd "$work" && "../fuzz/$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=1024 \
        -error_exitcode=77 -timeout_exitcode=77 -artifact_prefix="$t-" -print_final_stats=1 "corpus/$t" \
        >"$t.log" 2>&1); then
    execs=$(grep -m1 '^stat::number_of_executed_units' "$log" | awk '{print $2}')
    echo "fuzz-smoke: $t: ${seconds} s, ${execs:-?} runs, no finding"
  else
    status=1
    echo "fuzz-smoke: $t: FAILED" >&2
    grep -E "ERROR|SUMMARY|Test unit written|==[0-9]+==" "$log" | head -20 >&2 || tail -20 "$log" >&2
  fi
done
exit $status
