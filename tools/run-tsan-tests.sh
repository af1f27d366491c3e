#!/usr/bin/env bash
# The stream's tests under ThreadSanitizer, in build-tsan/ (not part of CI: TSan slows the
# tracer tenfold). moodycamel's queues synchronise with fences and relaxed atomics that
# TSan may not model; what it reported is in the closing note of issue 5.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWT_TSAN=ON > /dev/null
cmake --build build-tsan -j2 --target frame_stream_test segment_recursion_test walkthrough
TSAN_OPTIONS="halt_on_error=0 second_deadlock_stack=1" build-tsan/tests/stream/frame_stream_test "$@"
TSAN_OPTIONS="halt_on_error=0" build-tsan/tests/stream/segment_recursion_test --gtest_filter=*HybridSource* "$@"
