find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module; tests mirror src/.
function(reemvs_test name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${REEMVS_WARNINGS})
  target_link_libraries(${name} PRIVATE reemvs_lib GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB CORE_TESTS CONFIGURE_DEPENDS core/*_test.cpp)
reemvs_test(core_tests ${CORE_TESTS})
file(GLOB SIM_TESTS CONFIGURE_DEPENDS sim/*_test.cpp)
reemvs_test(sim_tests ${SIM_TESTS})
