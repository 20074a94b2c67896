#!/usr/bin/env bash
# tools/sanitize.sh [ctest options]
# The unit and regression suites again, built with AddressSanitizer and
# UndefinedBehaviorSanitizer (-DREEMVS_SANITIZE=ON) in build-asan/.  Any
# report fails the run: UBSan halts on its first error, ASan on any error,
# LeakSanitizer on any leak except those inside Mesa's OSMesa / llvmpipe
# (tools/lsan.supp: the GL driver's own per-process state, no reemvs frame).
# tools/test.sh runs this in CI (CI=true) or with REEMVS_SANITIZERS=1.  Every
# test but installing, packaging, the trace hashes and Python (below).
set -euo pipefail
REEMVS_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$REEMVS_ROOT/tools/deps.sh"
reemvs_install_deps
B="$REEMVS_ROOT/build-asan"
if [[ ! -f "$B/CMakeCache.txt" ]]; then
  cmake -S "$REEMVS_ROOT" -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DREEMVS_SANITIZE=ON >&2
fi
cmake --build "$B" -j "$(nproc)" >&2
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$REEMVS_ROOT/tools/lsan.supp:print_suppressions=0"
cd "$B"
# Installing and packaging are left out here: a consumer linked against a
# sanitized static library needs the sanitizer's runtime on its own link line,
# which the exported target does not carry (they run in the plain pass); and
# the trace hashes, which are a Release build's (another optimisation may
# round otherwise); and the Python package's tests: a sanitized extension
# module loads only into a python3 started with the sanitizer's runtime
# preloaded, which would then report the interpreter's own allocations; and
# the independent metrics check, which runs the same CLI runs as the tests
# above and compares numbers (nothing a sanitizer would add to); and the noisy
# camera's two 40 s ArUco runs (47 s plain, minutes here), whose code (the
# image chain, the stop rule) the other tests run under the sanitizers; and the
# hand view's two 25 s ArUco runs through the realistic camera, whose code (the
# view's descent, the memory gate) the control unit tests run here; and the
# view plan's two 30-35 s ArUco runs (its planner: ViewPlan.* here); and the
# plates' gate's two 37-49 s ArUco runs and the reconfiguration's two 42-54 s
# ones (the controller's code paths: ViewPlan.*, ServoController.AViewTheNullSpaceDidNotReachIsGoneToInJointSpace and the closed-loop unit
# tests here), and the 3,000 rendered poses that
# measure each hand member's accuracy against its gate (the gates themselves:
# HandMarkerSet.IsReadFromTheModel and the detector's tests here); and the
# clutter's three 26-60 s ArUco runs (a distractor hiding the lid, markers of
# other ids), whose code (the scene's slots, the mocap schedule, the oracle's
# view of them) Scene.*, Feasibility.* and Campaign.* run here; and the lid
# under the palm's two ArUco runs (50 s and 24 s), whose clearing move
# ServoController.TheRobustClearsTheViewWithTheArmUntilTheObjectIsFirstSeen
# runs here.
ctest --output-on-failure -j 2 -E 'cli\.(install_and_consumer|debian_package)|regression\.(trace_hashes|metrics_independent)|python\.|Regression\.(NoisyCameraStopsConvergedWithTheMovingMean|HandViewKeepsTheHandSeenAtAGrazingGoal|ObjectMemoryCarriesTheServoPastADistractorHidingTheLid|MarkersOfOtherIdsInViewAreIgnored|ViewPlanBringsTheHandIntoSightAtItsGoal|ThePlatesGateConvergesOnDetectionsWhereTheOldGateRemembered|AViewOnAnotherBranchIsReachedInJointSpace|ClearingTheViewFindsTheLidUnderThePalm)|HandMarkerSet\.EachMembersGateIsWhereItsAccuracyEnds' "$@"
