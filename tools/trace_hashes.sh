#!/usr/bin/env bash
# tools/trace_hashes.sh [REEMVS_BINARY] [--check FILE]
# Runs every shipped scenario (scenarios/*.yaml) with ArUco and with ideal
# perception at its own seed, and prints "scenario perception sha256" of each
# trace.csv and of each scenario.resolved.yaml (model path made relative).
# With --check FILE, compares against FILE (written by an earlier run, e.g. of
# the commit before a refactor) and exits 1 on any difference: the proof that
# a change left behaviour alone.  Traces are byte-identical for a binary and a
# machine; another Mesa or CPU may render other pixels.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="$ROOT/build/reemvs"
CHECK=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --check) CHECK="$2"; shift 2 ;;
    *) BIN="$1"; shift ;;
  esac
done
SCEN_DIR="${SCEN_DIR:-$ROOT/scenarios}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
OUT="$WORK/hashes.txt"
for f in "$SCEN_DIR"/*.yaml; do
  name="$(basename "$f" .yaml)"
  for mode in aruco ideal; do
    dir="$WORK/$name-$mode"
    "$BIN" run "$f" --perception "$mode" --out "$dir" --quiet --no-plots || true
    t="$(sha256sum < "$dir/trace.csv" | cut -d' ' -f1)"
    y="$(sed -e 's|^model: .*/models/|model: models/|' "$dir/scenario.resolved.yaml" | sha256sum | cut -d' ' -f1)"
    echo "$name $mode trace $t" >> "$OUT"
    echo "$name $mode resolved $y" >> "$OUT"
  done
done
if [[ -n "$CHECK" ]]; then
  if diff "$CHECK" "$OUT"; then echo "trace_hashes: all $(wc -l < "$OUT") hashes unchanged"; else echo "trace_hashes: DIFFERENT" >&2; exit 1; fi
else
  cat "$OUT"
fi
