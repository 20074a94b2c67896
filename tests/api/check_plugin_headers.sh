#!/usr/bin/env bash
# check_plugin_headers.sh CXX BUILD_DIR SOURCE_DIR [EXTRA_FLAGS]
# The header a controller plugin includes (control/controller_plugin.hpp)
# compiles with only Eigen and reemvs's core and control headers on the
# include path: the plugin in minimal_controller_plugin.cpp is compiled
# against a copy of those two folders alone, and no MuJoCo, OpenCV, yaml-cpp
# or JSON header may be read on the way (g++ -H lists every one).  The .so
# it makes is then run in the loop, its own trace column recorded.  The same
# for a detector plugin (perception/detector_plugin.hpp): Eigen, OpenCV's
# core and reemvs's core and perception interface headers, no MuJoCo and no
# ArUco; it runs in the loop and sees nothing.
set -euo pipefail
CXX="$1"; BUILD="$2"; SRC="$3"; EXTRA=(${4:-})  # EXTRA: the sanitizers, when reemvs is built with them
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
fail() { echo "check_plugin_headers: $*" >&2; exit 1; }
mkdir -p "$T/include/reemvs"
cp -r "$SRC/include/reemvs/core" "$SRC/include/reemvs/control" "$T/include/reemvs/"
cp "$BUILD/generated/reemvs/core/version.hpp" "$T/include/reemvs/core/"
"$CXX" -std=c++20 -O1 -fPIC -shared -H "${EXTRA[@]}" -isystem /usr/include/eigen3 -I "$T/include" \
  "$SRC/tests/api/minimal_controller_plugin.cpp" -o "$T/libhold_still.so" 2> "$T/headers.txt" \
  || fail "the plugin does not compile with only Eigen and reemvs's core and control headers: $(grep -v '^\.' "$T/headers.txt" | head -20)"
if grep -E '^\.+ .*(mujoco|opencv|yaml-cpp|nlohmann)' "$T/headers.txt"; then
  fail "a controller plugin's headers read the headers above"
fi
echo "plugin headers: $(grep -c '^\.' "$T/headers.txt") headers read, none of MuJoCo, OpenCV, yaml-cpp or JSON"
rc=0
"$BUILD/reemvs" run "$SRC/scenarios/pregrasp.yaml" --perception ideal --duration 0.5 --controller "$T/libhold_still.so" \
  --out "$T/run" --quiet --no-plots || rc=$?
[[ $rc -eq 1 ]] || fail "run --controller libhold_still.so: exit $rc (expected 1: not converged)"
head -1 "$T/run/trace.csv" | tr ',' '\n' | tail -1 | grep -qx hold_joints || fail "trace.csv has no column hold_joints"
/usr/bin/python3 - "$T/run/trace.csv" <<'PY' || fail "the plugin's column or its stillness is not in the trace"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows and all(r["hold_joints"] == "9" for r in rows), "hold_joints is not the hand task's 9 joints (torso 2, arm 7)"
assert all(float(v) == 0.0 for r in rows for k, v in r.items() if k.startswith("qdot_cmd_")), "a joint was commanded"
print(f"plugin headers: hold_still ran {len(rows)} cycles, its column recorded")
PY

# The detector plugin: core, and the perception interface headers alone.
mkdir -p "$T/dinclude/reemvs/perception"
cp -r "$T/include/reemvs/core" "$T/dinclude/reemvs/"
for h in detector.hpp detector_plugin.hpp markers.hpp; do cp "$SRC/include/reemvs/perception/$h" "$T/dinclude/reemvs/perception/"; done
"$CXX" -std=c++20 -O1 -fPIC -shared -H "${EXTRA[@]}" -isystem /usr/include/eigen3 -isystem /usr/include/opencv4 -I "$T/dinclude" \
  "$SRC/tests/api/minimal_detector_plugin.cpp" -o "$T/libblind.so" 2> "$T/dheaders.txt" \
  || fail "the detector plugin does not compile with only Eigen, OpenCV core and reemvs's interface headers: $(grep -v '^\.' "$T/dheaders.txt" | head -20)"
if grep -E '^\.+ .*(mujoco|aruco|yaml-cpp|nlohmann)' "$T/dheaders.txt"; then
  fail "a detector plugin's headers read the headers above"
fi
echo "plugin headers: the detector plugin read $(grep -c '^\.' "$T/dheaders.txt") headers, none of MuJoCo, ArUco, yaml-cpp or JSON"
rc=0
"$BUILD/reemvs" run "$SRC/scenarios/pregrasp.yaml" --perception aruco --duration 0.5 --detector "$T/libblind.so" \
  --out "$T/drun" --quiet --no-plots || rc=$?
[[ $rc -eq 1 ]] || fail "run --detector libblind.so: exit $rc (expected 1: not converged)"
grep -q '"detector": "blind"' "$T/drun/metrics.json" || fail "metrics.json does not name the blind detector"
grep -q '"markers_visible_fraction": 0.0' "$T/drun/metrics.json" || fail "the blind detector's run saw markers"
echo "plugin headers: the blind detector ran, no marker seen"
