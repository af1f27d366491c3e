#!/usr/bin/env bash
# Builds the libFuzzer targets in build-fuzz/ and runs each for a bounded time, one after
# the other, each a single process (no -jobs: libFuzzer would fork workers). Not part of CI nor of tools/setup.sh: it needs clang and
# clang's runtime libraries, which setup.sh does not install:
#   apt-get install clang-14 libclang-rt-14-dev     (Debian 12; `clang` is clang 14 there)
# Usage: tools/fuzz/run-fuzzers.sh [seconds-per-target] [target...]   (default 120; all)
# Seeds are read from tests/fuzz/corpus/<target> and tests/fuzz/regressions/<target>; what
# the fuzzer adds goes to build-fuzz/corpus/<target>, a crash or leak or timeout to
# build-fuzz/artifacts/<target>/. A finding is fixed, then its input is kept in
# tests/fuzz/regressions/<target>/ (tests/reliability/fuzz_regression_test replays it).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-120}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj path exr png)

CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DWT_FUZZ=ON -DWT_BUILD_TESTS=OFF > /dev/null
for t in "${targets[@]}"; do cmake --build build-fuzz -j"${JOBS:-1}" --target "fuzz_$t"; done

status=0
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/artifacts/$t" tests/fuzz/regressions/"$t"
  echo "== fuzz_$t for ${seconds} s"
  # -rss_limit_mb: a reader that allocates for a size it was only told about is a finding.
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 "build-fuzz/tools/fuzz/fuzz_$t" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$t/" \
      "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t" 2> "build-fuzz/fuzz_$t.log"; then
    status=1
    echo "fuzz_$t: FOUND something, see build-fuzz/fuzz_$t.log and build-fuzz/artifacts/$t/"
  fi
  grep -E "^#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb|^==[0-9]+==ERROR|runtime error" "build-fuzz/fuzz_$t.log" || true
done
exit $status
