#!/usr/bin/env bash
# check_install.sh BUILD_DIR SOURCE_DIR [install|package]
# install: cmake --install into a temporary prefix; the installed binary runs a
#   shipped scenario from an unrelated directory and writes its outputs and
#   plots without the source tree (it holds no path into it); a consumer
#   (tests/consumer) configures with find_package(reemvs), builds, and runs
#   its own controller in the closed loop.
# package: cpack -G DEB; the package's file list and Depends are checked.
set -euo pipefail
BUILD="$(cd "$1" && pwd)"
SRC="$(cd "$2" && pwd)"
WHAT="${3:-install}"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

if [[ "$WHAT" == install ]]; then
  cmake --install "$BUILD" --prefix "$T/prefix" > "$T/install.log"
  P="$T/prefix"
  for f in bin/reemvs share/reemvs/models/scene_pregrasp.xml share/reemvs/scenarios/pregrasp.yaml \
           share/reemvs/scenarios/campaigns/robustness.yaml share/reemvs/tools/plot_run.py \
           include/reemvs/run/runner.hpp include/reemvs/core/version.hpp lib/libreemvs.a lib/cmake/reemvs/reemvsConfig.cmake; do
    [[ -e "$P/$f" ]] || fail "not installed: $f"
  done
  [[ ! -e "$P/include/reemvs/core/source_dir.hpp" ]] || fail "source_dir.hpp installed"
  # The installed API: the kernels, the world, the recorder, campaigns and
  # the application layer stay private; every installed header compiles
  # alone against the prefix (a public header that included a private one
  # would not).
  for private in perception/sensor.hpp perception/lens.hpp perception/bayer.hpp sim/world.hpp sim/renderer.hpp \
                 run/recorder.hpp app/run_directory.hpp campaign/campaign.hpp scenario/yaml_input.hpp; do
    [[ ! -e "$P/include/reemvs/$private" ]] || fail "private header installed: $private"
  done
  ( cd "$P/include" && find reemvs -name '*.hpp' | sort ) > "$T/headers.txt"
  xargs -P 2 -I{} sh -c 'printf "#include <%s>\n" "$1" | c++ -std=c++20 -fsyntax-only -x c++ - -I"$2/include" \
      -isystem /usr/include/eigen3 -isystem /usr/include/opencv4 > /dev/null 2>&1 || echo "$1"' _ {} "$P" \
    < "$T/headers.txt" > "$T/not_alone.txt"
  [[ ! -s "$T/not_alone.txt" ]] || fail "installed headers that do not compile alone: $(cat "$T/not_alone.txt")"
  echo "install: $(wc -l < "$T/headers.txt") headers installed, each compiles alone"
  # The installed binary knows no path into the source or build tree.
  if grep -aq -e "$SRC/" -e "$BUILD/" "$P/bin/reemvs"; then fail "bin/reemvs holds a path into $SRC or $BUILD"; fi
  mkdir -p "$T/elsewhere"
  ( cd "$T/elsewhere" && env -u REEMVS_DATA_DIR "$P/bin/reemvs" run "$P/share/reemvs/scenarios/pregrasp.yaml" \
      --perception ideal --duration 2 --out run > run.log 2>&1 ) || [[ $? -eq 1 ]] || fail "installed run failed: $(cat "$T/elsewhere/run.log")"
  for f in metrics.json trace.csv scenario.resolved.yaml plots/hand_error.png; do
    [[ -s "$T/elsewhere/run/$f" ]] || fail "installed run wrote no $f: $(ls -R "$T/elsewhere/run")"
  done
  [[ ! -e "$T/elsewhere/run/INCOMPLETE" ]] || fail "installed run left INCOMPLETE"
  grep -q "model: $P/share/reemvs/models/scene_pregrasp.xml" "$T/elsewhere/run/scenario.resolved.yaml" || fail "model not from the prefix"
  # The Python package from the prefix: found there, its data from the prefix, no path into the trees.
  PYDIR="$P/lib/python3/dist-packages"
  [[ -f "$PYDIR/reemvs/__init__.py" ]] || fail "the Python package is not installed: $(ls -R "$P/lib" | head)"
  if grep -aq -e "$SRC/" -e "$BUILD/" "$PYDIR"/reemvs/_reemvs*.so; then fail "the Python module holds a path into $SRC or $BUILD"; fi
  ( cd "$T/elsewhere" && env -u REEMVS_DATA_DIR PYTHONPATH="$PYDIR" /usr/bin/python3 - "$P" > python.log 2>&1 <<'PY' ) \
    || fail "import reemvs from the prefix: $(cat "$T/elsewhere/python.log")"
import os, sys
import reemvs
prefix = os.path.realpath(sys.argv[1])
assert os.path.realpath(reemvs.__file__).startswith(prefix), reemvs.__file__
assert os.path.realpath(os.environ["REEMVS_DATA_DIR"]).startswith(prefix), os.environ["REEMVS_DATA_DIR"]
r = reemvs.run(reemvs.data_path("scenarios/pregrasp.yaml"), perception="ideal", duration=1)
assert r.status == "timeout" and len(r.trace["time"]) > 20, r
print(f"python: installed reemvs {reemvs.__version__} ran {len(r.trace['time'])} cycles, data from {os.environ['REEMVS_DATA_DIR']}")
PY
  cat "$T/elsewhere/python.log"
  # A program of the user's, with its own controller.
  cmake -S "$SRC/tests/consumer" -B "$T/consumer" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_BUILD_TYPE=Release > "$T/consumer.log"
  cmake --build "$T/consumer" -j 2 >> "$T/consumer.log" 2>&1 || fail "consumer build: $(tail -20 "$T/consumer.log")"
  "$T/consumer/my_controller" "$P/share/reemvs/scenarios/pregrasp.yaml" 6 || fail "the consumer's controller did not reduce the error"
  # The same law as a plugin of the installed executable: the whole run directory, and a campaign.
  plugin="$T/consumer/libplain_pbvs.so"
  [[ -f "$plugin" ]] || fail "no plugin built: $(ls "$T/consumer")"
  ( cd "$T/elsewhere" && "$P/bin/reemvs" run "$P/share/reemvs/scenarios/pregrasp.yaml" --perception ideal --duration 6 \
      --controller "$plugin" --out plugin_run > plugin.log 2>&1 ) || [[ $? -eq 1 ]] || fail "run --controller: $(cat "$T/elsewhere/plugin.log")"
  R="$T/elsewhere/plugin_run"
  for f in metrics.json trace.csv plots/hand_error.png manifest.json; do [[ -s "$R/$f" ]] || fail "run --controller wrote no $f"; done
  grep -q '"controller": "plain_pbvs"' "$R/metrics.json" || fail "metrics.json does not name the plugin's controller"
  /usr/bin/python3 - "$R/trace.csv" <<'PY' || fail "the plugin's controller did not reduce the true error"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
first, last = float(rows[0]["true_err_t"]), float(rows[-1]["true_err_t"])
print(f"plugin: true hand error {1e3 * first:.1f} mm -> {1e3 * last:.1f} mm over {rows[-1]['time']} s")
peaks = [r["plain_peak_qdot"] for r in rows]
print(f"plugin: its own column plain_peak_qdot in {sum(1 for p in peaks if p)} of {len(rows)} rows")
sys.exit(0 if last < 0.5 * first and any(peaks) else 1)
PY
  printf 'name: plugin_sweep\nbase: %s\nseed: 4\ndraws: 6\nset:\n  perception.mode: ideal\n  stop.duration_s: 3\nfactors:\n  goal_turn_deg: {uniform: [-5, 5]}\n' \
    "$P/share/reemvs/scenarios/pregrasp.yaml" > "$T/plugin_sweep.yaml"
  "$P/bin/reemvs" sweep "$T/plugin_sweep.yaml" --out "$T/plugin_sweep" --jobs 2 --quiet --controller "$plugin" \
    > "$T/sweep.log" 2>&1 || fail "sweep --controller: $(cat "$T/sweep.log")"
  "$P/bin/reemvs" report "$T/plugin_sweep" --no-plots > "$T/report.log" || fail "report: $(cat "$T/report.log")"
  grep -q "6 of 6 runs finished" "$T/report.log" || fail "sweep --controller: $(cat "$T/report.log")"
  [[ $(grep -l '"controller": "plain_pbvs"' "$T"/plugin_sweep/runs/*/out/metrics.json | wc -l) -eq 6 ]] || fail "a draw ran another controller"
  # A detector of the user's, in a run and a 2-draw campaign (ArUco perception: it sees every image).
  detector="$T/consumer/libsubpix_detector.so"
  ( cd "$T/elsewhere" && "$P/bin/reemvs" run "$P/share/reemvs/scenarios/pregrasp.yaml" --perception aruco --duration 3 \
      --detector "$detector" --out detector_run > detector.log 2>&1 ) || [[ $? -eq 1 ]] || fail "run --detector: $(cat "$T/elsewhere/detector.log")"
  D="$T/elsewhere/detector_run"
  for f in metrics.json trace.csv plots/hand_error.png manifest.json; do [[ -s "$D/$f" ]] || fail "run --detector wrote no $f"; done
  grep -q '"detector": "subpix_aruco"' "$D/metrics.json" || fail "metrics.json does not name the plugin's detector"
  /usr/bin/python3 - "$D/trace.csv" <<'PY' || fail "the plugin's detector never saw both markers"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
seen = sum(int(r["both_visible"]) for r in rows)
print(f"detector plugin: both markers seen in {seen} of {len(rows)} images")
sys.exit(0 if seen > len(rows) // 2 else 1)
PY
  printf 'name: detector_sweep\nbase: %s\nseed: 4\ndraws: 2\nset:\n  perception.mode: aruco\n  stop.duration_s: 2\nfactors:\n  goal_turn_deg: {uniform: [-5, 5]}\n' \
    "$P/share/reemvs/scenarios/pregrasp.yaml" > "$T/detector_sweep.yaml"
  "$P/bin/reemvs" sweep "$T/detector_sweep.yaml" --out "$T/detector_sweep" --jobs 2 --quiet --detector "$detector" \
    > "$T/dsweep.log" 2>&1 || fail "sweep --detector: $(cat "$T/dsweep.log")"
  [[ $(grep -l '"detector": "subpix_aruco"' "$T"/detector_sweep/runs/*/out/metrics.json | wc -l) -eq 2 ]] || fail "a draw ran another detector"
  # Plugins that are not: another ABI, a file that is no library, no such file: exit 2, the reason named, nothing written.
  for bad in "$T/consumer/libwrong_abi.so" "$T/plugin_sweep.yaml" "$T/nothing.so"; do
    rc=0; "$P/bin/reemvs" run "$P/share/reemvs/scenarios/pregrasp.yaml" --controller "$bad" --out "$T/bad_run" > "$T/bad.log" 2>&1 || rc=$?
    [[ $rc -eq 2 && ! -e "$T/bad_run" ]] || fail "--controller $bad: exit $rc: $(cat "$T/bad.log")"
    grep -q -- "--controller" "$T/bad.log" || fail "--controller $bad: the message does not name the option: $(cat "$T/bad.log")"
  done
  grep -q "ABI" <("$P/bin/reemvs" run "$P/share/reemvs/scenarios/pregrasp.yaml" --controller "$T/consumer/libwrong_abi.so" 2>&1) \
    || fail "a plugin of another ABI is not refused for its ABI"
  for bad in "$T/consumer/libwrong_abi.so" "$plugin"; do  # another ABI; a controller plugin is no detector
    rc=0; "$P/bin/reemvs" run "$P/share/reemvs/scenarios/pregrasp.yaml" --detector "$bad" --out "$T/bad_run" > "$T/bad.log" 2>&1 || rc=$?
    [[ $rc -eq 2 && ! -e "$T/bad_run" ]] || fail "--detector $bad: exit $rc: $(cat "$T/bad.log")"
    grep -q -- "--detector" "$T/bad.log" || fail "--detector $bad: the message does not name the option: $(cat "$T/bad.log")"
  done
  echo "install: prefix complete, installed run and plots from $T/elsewhere, consumer built and run; controller plugin run and 6-draw sweep, detector plugin run and 2-draw sweep, bad plugins refused"
else
  ( cd "$BUILD" && cpack -G DEB -B "$T/pkg" > "$T/cpack.log" 2>&1 ) || fail "cpack: $(tail -20 "$T/cpack.log")"
  deb="$(ls "$T"/pkg/reemvs_*_amd64.deb)"
  [[ -n "$deb" ]] || fail "no reemvs_<version>_amd64.deb"
  dpkg-deb -c "$deb" > "$T/files"
  for f in ./usr/bin/reemvs ./usr/share/reemvs/models/scene_pregrasp.xml ./usr/share/reemvs/scenarios/pregrasp.yaml \
           ./usr/share/reemvs/tools/plot_run.py ./usr/include/reemvs/run/runner.hpp ./usr/lib/libreemvs.a \
           ./usr/lib/cmake/reemvs/reemvsConfig.cmake ./usr/lib/python3/dist-packages/reemvs/__init__.py; do
    grep -q " $f\$" "$T/files" || fail "$f not in the package"
  done
  depends="$(dpkg-deb -f "$deb" Depends)"
  for p in python3-matplotlib libmujoco libopencv-contrib libosmesa6 libyaml-cpp libavcodec libc6; do
    grep -q "$p" <<< "$depends" || fail "Depends lacks $p: $depends"
  done
  echo "package: $(basename "$deb"), $(wc -l < "$T/files") entries; Depends: $depends"
fi
