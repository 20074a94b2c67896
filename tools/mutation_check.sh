#!/usr/bin/env bash
# tools/mutation_check.sh [WORK_DIR]   (default /tmp/reemvs-mutation)
# Does the regression suite catch a real regression?  Each of five behaviours
# is broken in turn, in a scratch copy of this tree (WORK_DIR/src, built
# Release in WORK_DIR/build; the checkout itself is never touched), and the
# closed-loop suite (ctest -L regression, less the trace hashes, which any
# change of behaviour fails) is run on it.  The unbroken copy must pass; each
# mutation must fail at least one test.  Prints which tests caught each, and
# writes WORK_DIR/mutations.txt; exits 1 if a mutation survived or the
# unbroken copy failed.  On 2 cores: about 15 minutes for the copy's first
# build, then about 10 for the six suites (an incremental build each).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-/tmp/reemvs-mutation}"
SRC="$WORK/src"
B="$WORK/build"
mkdir -p "$SRC"
# The tracked files as they are now (committed or not), nothing else.
(cd "$ROOT" && git ls-files -z | tar --null -T - -cf -) | tar -xf - -C "$SRC"
if [[ ! -f "$B/CMakeCache.txt" ]]; then
  cmake -S "$SRC" -B "$B" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi

# name | file | exact text | its replacement: each a behaviour a test should guard.
# (The files it mutates are touched after the copy: the copy keeps the
# checkout's times, older than an object an earlier mutation left built.)
MUTATIONS=(
  "hand-memory offset on the wrong side|src/control/servo_controller.cpp|belief_.cameraPose().inverse() * belief_.handMarkerPose() * *hand_offset_;|belief_.cameraPose().inverse() * *hand_offset_ * belief_.handMarkerPose();"
  "loop gain x0.85|src/control/hand_task.cpp|out.qdot_primary = -out.lambda * Jp * err.e;|out.qdot_primary = -0.85 * out.lambda * Jp * err.e;"
  "JLA command dropped (still computed)|src/control/hand_task.cpp|out.qdot_secondary = jla.qdot2;|out.qdot_secondary = VecX::Zero(n);"
  "feed-forward sign flipped|src/control/gaze_task.cpp|rhs -= Jh * qdot_h;|rhs += Jh * qdot_h;"
  "object memory in the camera frame|src/control/servo_controller.cpp|wMo_remembered_ = cameraPoseAt(ob.stamp) * ob.cMx.cMx();|wMo_remembered_ = ob.cMx.cMx();"
)

for m in "${MUTATIONS[@]}"; do
  IFS='|' read -r _ file _ _ <<<"$m"
  touch "$SRC/$file"
done
# Each mutated file is put back, whatever ends this script.
restore() {
  for m in "${MUTATIONS[@]}"; do
    IFS='|' read -r _ file _ _ <<<"$m"
    cp "$ROOT/$file" "$SRC/$file"
  done
}
trap restore EXIT

# Replaces the text once in the scratch copy's file (it must be there exactly once).
mutate() {
  /usr/bin/python3 - "$SRC/$1" "$2" "$3" <<'PY'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
if text.count(old) != 1:
    sys.exit(f"mutation_check: '{old}' is in {path} {text.count(old)} times, not once: update the mutation")
open(path, "w").write(text.replace(old, new))
PY
}

# Builds the scratch copy and runs the suite; prints the failed tests' names.
suite() {
  cmake --build "$B" --target reemvs regression_tests -j "$(nproc)" >"$WORK/build.log" 2>&1 ||
    { echo "BUILD-FAILED(see $WORK/build.log)"; return; }
  (cd "$B" && ctest -L regression -E 'regression\.trace_hashes' -j "$(nproc)" >"$WORK/ctest.log" 2>&1) || true
  grep -qE 'tests passed, [0-9]+ tests failed out of [1-9]' "$WORK/ctest.log" || { echo "NO-TESTS-RAN(see $WORK/ctest.log)"; return; }
  { grep -E '^\s+[0-9]+ - ' "$WORK/ctest.log" || true; } | sed -E 's/^\s+[0-9]+ - ([^ ]+).*/\1/' | tr '\n' ' ' 
}

report="$WORK/mutations.txt"
: >"$report"
status=0
echo "unbroken copy: building and running the regression suite..." >&2
failed="$(suite)"
echo "unbroken: ${failed:-all passed}" | tee -a "$report"
[[ -z "$failed" ]] || status=1
for m in "${MUTATIONS[@]}"; do
  IFS='|' read -r name file old new <<<"$m"
  cp "$ROOT/$file" "$SRC/$file"
  mutate "$file" "$old" "$new"
  echo "mutation '$name': building and running the regression suite..." >&2
  failed="$(suite)"
  cp "$ROOT/$file" "$SRC/$file"  # restored for the next one
  if [[ -z "$failed" ]]; then
    echo "SURVIVED: $name" | tee -a "$report"
    status=1
  elif [[ "$failed" == BUILD-FAILED* || "$failed" == NO-TESTS-RAN* ]]; then
    echo "NOT BUILT: $name: $failed" | tee -a "$report"
    status=1
  else
    echo "caught: $name by $failed" | tee -a "$report"
  fi
done
exit $status
