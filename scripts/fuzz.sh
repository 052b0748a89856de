#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz preset, clang) and runs each for SECONDS_EACH (default 600) on one
# core, with a corpus in build/fuzz/corpus/<target> seeded from tests/data. Prints exec counts and
# stops at the first crash (the reproducer is left in build/fuzz/crash-*).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
cmake --preset fuzz >/dev/null
targets=(fuzz_dmu_decoder fuzz_reader_dmu fuzz_reader_gyroview fuzz_reader_csv fuzz_reader_increments fuzz_reader_auto)
cmake --build --preset fuzz -j 2 --target "${targets[@]}"
for t in "${targets[@]}"; do
  corpus="build/fuzz/corpus/$t"
  mkdir -p "$corpus"
  find tests/data tests/data/hostile -maxdepth 1 -type f ! -name README.md -exec cp -n {} "$corpus/" \;
  echo "== $t: ${seconds} s"
  (cd build/fuzz && "./fuzz/$t" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=1024 \
      -print_final_stats=1 "corpus/$t" 2>&1 | grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|Done )|ERROR|SUMMARY|crash-" || true)
  if ls build/fuzz/crash-* >/dev/null 2>&1; then echo "crash found: $(ls build/fuzz/crash-*)"; exit 1; fi
done
