#!/usr/bin/env bash
# tools/run.sh [SCENARIO] [reemvs run options]
# Installs what is missing, builds, runs the scenario (default scenarios/pregrasp.yaml)
# and prints where the outputs are.
set -euo pipefail
REEMVS_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$REEMVS_ROOT/tools/build.sh"
scenario="${1:-$REEMVS_ROOT/scenarios/pregrasp.yaml}"
[[ $# -gt 0 ]] && shift
name="$(basename "$scenario" .yaml)"
out="$REEMVS_ROOT/runs/$name"
set +e
"$REEMVS_ROOT/build/reemvs" run "$scenario" --out "$out" "$@"
rc=$?
set -e
echo "outputs: $out (index.html, metrics.json, trace.csv, plots/, scenario.resolved.yaml)"
exit $rc
