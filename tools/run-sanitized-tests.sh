#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer, in build-asan/
# (a second build directory). Run after tools/setup.sh has installed the packages. The
# 10,000-frame memory test runs in the Release suite only (under ASan it takes most of an hour),
# and so do the hybrid's quality tests on the atrium (figures, deterministic; the hybrid's
# code runs under the sanitizers in its other tests).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWT_SANITIZE=ON
cmake --build build-asan -j2
cd build-asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j2 --timeout 900 -E "TenThousandFrames|HybridAtrium|HybridAgainstTheReference"
