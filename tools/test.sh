#!/usr/bin/env bash
# tools/test.sh [ctest options]
# Installs what is missing, builds, and runs the whole test suite
# (unit tests and the convergence regression suite) with ctest.  In CI
# (CI=true), or with REEMVS_SANITIZERS=1, the same suites then run again built
# with AddressSanitizer + UBSan (tools/sanitize.sh, build-asan/).
set -euo pipefail
REEMVS_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export REEMVS_TEST_DEPS=1  # chromium too, for the HTML report's browser test
source "$REEMVS_ROOT/tools/build.sh"
cd "$REEMVS_ROOT/build"
ctest --output-on-failure -j 2 "$@"
if [[ "${CI:-}" == true || "${REEMVS_SANITIZERS:-0}" == 1 ]]; then
  bash "$REEMVS_ROOT/tools/sanitize.sh" "$@"
fi
