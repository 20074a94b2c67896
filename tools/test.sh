#!/usr/bin/env bash
# tools/test.sh [ctest options]
# Installs what is missing, builds, and runs the whole test suite
# (unit tests and the convergence regression suite) with ctest.
set -euo pipefail
REEMVS_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$REEMVS_ROOT/tools/build.sh"
cd "$REEMVS_ROOT/build"
ctest --output-on-failure -j 2 "$@"
