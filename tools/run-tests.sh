#!/usr/bin/env bash
# Sets up (tools/setup.sh) and runs the default test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cd build
ctest --output-on-failure -j2 --timeout 600
