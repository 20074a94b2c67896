#!/usr/bin/env bash
# Install missing Debian packages, then configure (once) and build Release in build/.
# Sourced by tools/run.sh and tools/test.sh.  Idempotent: with nothing changed it
# installs nothing and make rebuilds nothing.
set -euo pipefail
REEMVS_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=tools/deps.sh
source "$REEMVS_ROOT/tools/deps.sh"
reemvs_install_deps
if [[ ! -f "$REEMVS_ROOT/build/CMakeCache.txt" ]]; then
  cmake -S "$REEMVS_ROOT" -B "$REEMVS_ROOT/build" -DCMAKE_BUILD_TYPE=Release >&2
fi
cmake --build "$REEMVS_ROOT/build" -j "$(nproc)" >&2
