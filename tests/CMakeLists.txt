find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module; tests mirror src/.  LABEL is `unit`, or
# `regression` for whole closed-loop runs of the shipped scenarios (run apart
# with `ctest -L regression`; each may take minutes).
function(reemvs_test name label)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${REEMVS_WARNINGS})
  target_link_libraries(${name} PRIVATE reemvs_app GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${CMAKE_BINARY_DIR}/generated_build")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} TIMEOUT 900 DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB CORE_TESTS CONFIGURE_DEPENDS core/*_test.cpp)
reemvs_test(core_tests unit ${CORE_TESTS})
file(GLOB SIM_TESTS CONFIGURE_DEPENDS sim/*_test.cpp)
reemvs_test(sim_tests unit ${SIM_TESTS})
target_include_directories(sim_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)  # the renderer's internal mipmap header
file(GLOB CONTROL_TESTS CONFIGURE_DEPENDS control/*_test.cpp)
reemvs_test(control_tests unit ${CONTROL_TESTS})
# ViSP 3.5's headers are not valid C++20 (template-id constructors): the oracle tests build as C++17.
find_package(VISP 3.5 REQUIRED COMPONENTS core vs visual_features)
set_target_properties(control_tests PROPERTIES CXX_STANDARD 17)
target_include_directories(control_tests SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
target_link_libraries(control_tests PRIVATE ${VISP_LIBRARIES})
file(GLOB PERCEPTION_TESTS CONFIGURE_DEPENDS perception/*.cpp)
reemvs_test(perception_tests unit ${PERCEPTION_TESTS})
file(GLOB SCENARIO_TESTS CONFIGURE_DEPENDS scenario/*_test.cpp)
reemvs_test(scenario_tests unit ${SCENARIO_TESTS})
file(GLOB RUN_TESTS CONFIGURE_DEPENDS run/*_test.cpp)
reemvs_test(run_tests unit ${RUN_TESTS})
target_include_directories(run_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)  # the video's internal headers
file(GLOB REGRESSION_TESTS CONFIGURE_DEPENDS regression/*_test.cpp)
reemvs_test(regression_tests regression ${REGRESSION_TESTS})

# The CLI's contract: --version works, an unknown option is a one-line error with exit 2.
add_test(NAME cli.version COMMAND reemvs --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "reemvs [0-9]+\\.[0-9]+" LABELS unit)
add_test(NAME cli.unknown_option_exits_2
         COMMAND bash -c "$<TARGET_FILE:reemvs> --no-such-option; test $? -eq 2")
set_tests_properties(cli.unknown_option_exits_2 PROPERTIES LABELS unit)
add_test(NAME cli.check_shipped_scenarios
         COMMAND bash -c "for f in ${CMAKE_SOURCE_DIR}/scenarios/*.yaml; do $<TARGET_FILE:reemvs> check $f || exit 1; done")
set_tests_properties(cli.check_shipped_scenarios PROPERTIES LABELS unit)

# The floor meshes in models/meshes are what tools/make_floor.py writes (as the
# marker textures are checked against reemvs_make_markers).
add_test(NAME model.floor_meshes_current
         COMMAND bash -c "d=$(mktemp -d) && /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/make_floor.py $d && cmp $d/floor_light.obj ${CMAKE_SOURCE_DIR}/models/meshes/floor_light.obj && cmp $d/floor_dark.obj ${CMAKE_SOURCE_DIR}/models/meshes/floor_dark.obj; r=$?; rm -rf $d; exit $r")
set_tests_properties(model.floor_meshes_current PROPERTIES LABELS unit)

# reemvs bench's JSON: every figure present, finite and consistent (no speed asserted).
add_test(NAME cli.bench_json
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_bench.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.bench_json PROPERTIES LABELS unit TIMEOUT 300)

# A short run's files as a user's script reads them: trace/metrics schema and
# consistency, the video through ffprobe, the plots.
add_test(NAME cli.run_outputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_outputs.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.run_outputs PROPERTIES LABELS unit TIMEOUT 300)

# A scenario that asks more of its model than it has (an image larger than the
# off-screen buffer) is bad input: exit 2, file:line and key named, nothing written.
add_test(NAME cli.camera_larger_than_model_exits_2
         COMMAND bash -c "d=$(mktemp -d) && printf 'name: big\\nmodel: ${CMAKE_SOURCE_DIR}/models/scene_pregrasp.xml\\ncamera:\\n  width: 1280\\n' > $d/big.yaml && $<TARGET_FILE:reemvs> run $d/big.yaml --out $d/out 2> $d/err; rc=$?; cat $d/err; test $rc -eq 2 && grep -q 'big.yaml:4' $d/err && grep -q camera.width $d/err && test ! -e $d/out; r=$?; rm -rf $d; exit $r")
set_tests_properties(cli.camera_larger_than_model_exits_2 PROPERTIES LABELS unit)

# An invalid --set override is bad input like a bad file: exit 2, the argument named, nothing written.
add_test(NAME cli.bad_override_exits_2
         COMMAND bash -c "d=$(mktemp -d); $<TARGET_FILE:reemvs> run ${CMAKE_SOURCE_DIR}/scenarios/pregrasp.yaml --set camera.width=1280 --out $d/out 2> $d/err; rc=$?; cat $d/err; test $rc -eq 2 && grep -q -- '--set camera.width=1280: key .camera.width.' $d/err && test ! -e $d/out; r=$?; rm -rf $d; exit $r")
set_tests_properties(cli.bad_override_exits_2 PROPERTIES LABELS unit)

# Progress output: plain lines when stderr is not a terminal; nothing at all with --quiet.
add_test(NAME cli.progress_plain_and_quiet
         COMMAND bash -c "d=$(mktemp -d); s=${CMAKE_SOURCE_DIR}/scenarios/pregrasp.yaml; $<TARGET_FILE:reemvs> run $s --perception ideal --duration 1.2 --no-plots --out $d/a > $d/a.out 2> $d/a.err; $<TARGET_FILE:reemvs> run $s --perception ideal --duration 1.2 --no-plots --quiet --out $d/b > $d/b.out 2> $d/b.err; grep -Eq '^t [0-9.]+ / 1.2 s  rtf [0-9.]+  .e. [0-9.]+$' $d/a.err && ! grep -q $'\\r' $d/a.err && grep -q '^status ' $d/a.out && test ! -s $d/b.out && test ! -s $d/b.err; r=$?; rm -rf $d; exit $r")
set_tests_properties(cli.progress_plain_and_quiet PROPERTIES LABELS unit)

# Campaigns: the reader, the draws, the report's arithmetic (unit); the three
# engines on one small campaign, crash / hung / resume / partial report (cli).
file(GLOB CAMPAIGN_TESTS CONFIGURE_DEPENDS campaign/*_test.cpp)
reemvs_test(campaign_tests unit ${CAMPAIGN_TESTS})
add_test(NAME cli.campaign_engines
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign/check_campaign.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR} engines)
set_tests_properties(cli.campaign_engines PROPERTIES LABELS unit TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME cli.campaign_faults
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign/check_campaign.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR} faults)
set_tests_properties(cli.campaign_faults PROPERTIES LABELS unit TIMEOUT 300)

# Hostile and unlucky use of run, report and sweep: no shell, no data loss,
# sweeps that survive their own faults, hostile campaign files.
add_test(NAME cli.hostile
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign/check_hostile.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.hostile PROPERTIES LABELS unit TIMEOUT 600 RUN_SERIAL TRUE)

# Install and embed (README, "Install, package, embed"): the installed binary
# runs without the source tree; find_package(reemvs) and your own controller;
# the Debian package's files and Depends.
add_test(NAME cli.install_and_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} install)
set_tests_properties(cli.install_and_consumer PROPERTIES LABELS unit TIMEOUT 600)
add_test(NAME cli.debian_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} package)
set_tests_properties(cli.debian_package PROPERTIES LABELS unit TIMEOUT 600)

# The header a controller plugin includes needs only Eigen and reemvs's core
# and control headers; such a plugin runs in the loop with a column of its own.
# The plugins are built with the sanitizers when reemvs is: Eigen allocates
# otherwise under AddressSanitizer (no glibc-aligned malloc), and a vector
# made in the plugin is freed in the executable.
set(REEMVS_PLUGIN_TEST_FLAGS "")
if(REEMVS_SANITIZE)
  set(REEMVS_PLUGIN_TEST_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME api.plugin_headers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/api/check_plugin_headers.sh ${CMAKE_CXX_COMPILER} ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} "${REEMVS_PLUGIN_TEST_FLAGS}")
set_tests_properties(api.plugin_headers PROPERTIES LABELS unit TIMEOUT 300)

# The run says what it runs and how it ended.
add_test(NAME cli.run_header
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_header.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.run_header PROPERTIES LABELS unit TIMEOUT 300)

# The run's plots draw what happened: the scenario's JLA zone, a colour per
# joint, gaps where no error was measured.
add_test(NAME cli.plots_honest
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_plots.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.plots_honest PROPERTIES LABELS unit TIMEOUT 300)

# The Python package (python/): pytest over the bindings, and each example
# of examples/python run as a user would.
add_library(test_plain_pbvs MODULE ${CMAKE_CURRENT_SOURCE_DIR}/consumer/plain_pbvs_plugin.cpp)
target_link_libraries(test_plain_pbvs PRIVATE reemvs_plugin)
set(REEMVS_PYTHON_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "REEMVS_DATA_DIR=${CMAKE_SOURCE_DIR}"
    "REEMVS_TEST_PLAIN_PBVS=$<TARGET_FILE:test_plain_pbvs>")
add_test(NAME python.pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
set_tests_properties(python.pytest PROPERTIES LABELS unit TIMEOUT 600 ENVIRONMENT "${REEMVS_PYTHON_ENV}")
foreach(example plain_pbvs opencv_detector)
  add_test(NAME python.example_${example} COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/examples/python/${example}.py)
  set_tests_properties(python.example_${example} PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT "${REEMVS_PYTHON_ENV}")
endforeach()
add_test(NAME python.example_sweep_compare
         COMMAND bash -c "d=$(mktemp -d) && /usr/bin/python3 ${CMAKE_SOURCE_DIR}/examples/python/sweep_compare.py $d/c && test -s $d/c/compare.png; rc=$?; rm -rf $d; exit $rc")
set_tests_properties(python.example_sweep_compare PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT "${REEMVS_PYTHON_ENV}")

# Every subcommand's --help names each option with its default; check takes --set as run does.
add_test(NAME cli.help_complete COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_help.py $<TARGET_FILE:reemvs>)
set_tests_properties(cli.help_complete PROPERTIES LABELS unit)
# Each failed draw's cause in report's table, failures.csv and pages; the failed draws' plots and reruns with video.
add_test(NAME cli.failure_causes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_failures.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.failure_causes PROPERTIES LABELS unit TIMEOUT 600)
# The run's and the campaign's index.html loaded in chromium (installed by tools/test.sh); screenshots kept in the build.
add_test(NAME cli.html_report_in_browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_html.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/html_screenshots)
set_tests_properties(cli.html_report_in_browser PROPERTIES LABELS unit TIMEOUT 600 SKIP_RETURN_CODE 77)
# reemvs compare on runs and on campaigns; its --out as safe as run's.
add_test(NAME cli.compare
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_compare.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.compare PROPERTIES LABELS unit TIMEOUT 600)
add_test(NAME cli.readme_trace_columns
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_readme_columns.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR}/README.md)
set_tests_properties(cli.readme_trace_columns PROPERTIES LABELS unit)
add_test(NAME cli.check_takes_set
         COMMAND bash -c "s=${CMAKE_SOURCE_DIR}/scenarios/pregrasp.yaml; $<TARGET_FILE:reemvs> check $s --set hand.lambda=0.3 && $<TARGET_FILE:reemvs> check $s --set hand.lambda=-1 2> /dev/null; test $? -eq 2")
set_tests_properties(cli.check_takes_set PROPERTIES LABELS unit)

# Hardening: interrupts, reruns, foreign directories, full disks, bad input through the CLI.
add_test(NAME cli.faults COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run/check_faults.py $<TARGET_FILE:reemvs> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.faults PROPERTIES LABELS unit TIMEOUT 600)

# Every metric the regression suite asserts, recomputed from trace.csv by code of its own
# (tests/regression/check_metrics.py) on every shipped scenario (ideal), two with ArUco.
add_test(NAME regression.metrics_independent
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_metrics.py --run $<TARGET_FILE:reemvs>
                 ${CMAKE_SOURCE_DIR}/scenarios --aruco pregrasp --aruco hand_only_joint_limit)
set_tests_properties(regression.metrics_independent PROPERTIES LABELS regression TIMEOUT 900)
# The proof that a change left behaviour alone: every shipped scenario's trace
# (ArUco and ideal) byte-identical to tests/regression/trace_sha256.txt (a
# change that alters a trace renews its hash, saying which and why).  About
# 100 s on 2 cores.  Release builds only: the sanitizer build's optimisation
# may round otherwise (tools/sanitize.sh leaves it out).
add_test(NAME regression.trace_hashes
         COMMAND bash ${CMAKE_SOURCE_DIR}/tools/trace_hashes.sh $<TARGET_FILE:reemvs> --check ${CMAKE_SOURCE_DIR}/tests/regression/trace_sha256.txt)
set_tests_properties(regression.trace_hashes PROPERTIES LABELS "regression;slow" TIMEOUT 1200)
