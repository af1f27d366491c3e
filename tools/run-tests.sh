#!/usr/bin/env bash
# Sets up (tools/setup.sh) and runs the default test suite, then prints its size and how
# many tests skipped. With CI=true a skip fails the run unless the README names the test
# and why (the list below).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cd build
# May skip on CI too: it needs `unshare -rm` (user and mount namespaces), which some
# sandboxes refuse (README, "Outputs that fail mid-run").
allowed_skips=(BadInput.AFullTmpfsKeepsTheFramesWrittenBeforeItWhole)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
set +e
ctest --output-on-failure -j2 --timeout 600 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
total=$(grep -oE 'tests failed out of [0-9]+' "$log" | grep -oE '[0-9]+$' || echo 0)
# ctest's closing list: "The following tests did not run:", then "  N - Name (Skipped)".
mapfile -t skipped < <(grep -E '^[[:space:]]+[0-9]+ - .* \(Skipped\)$' "$log" |
  sed -E 's/^[[:space:]]+[0-9]+ - (.*) \(Skipped\)$/\1/' | sort -u)
echo "suite: ${total} tests, ${#skipped[@]} skipped${skipped:+: ${skipped[*]}}"
if [ "${CI:-}" = true ]; then
  for t in "${skipped[@]}"; do
    ok=false
    for a in "${allowed_skips[@]}"; do [ "$t" = "$a" ] && ok=true; done
    if [ "$ok" = false ]; then
      echo "run-tests: $t skipped under CI=true, and the README does not say why" >&2
      status=1
    fi
  done
fi
exit "$status"
