cmake_minimum_required(VERSION 3.25)
project(reemvs VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REEMVS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REEMVS_BUILD_TESTS "Build the GoogleTest suites" ON)

# --- Dependencies: Debian 12 packages only (installed by tools/deps.sh) -----
find_package(mujoco 2.2 REQUIRED)          # libmujoco-dev (+ libqhull-dev for its config)
find_package(Eigen3 3.4 REQUIRED NO_MODULE) # libeigen3-dev
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco videoio)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# H.264 video through libavcodec directly, for control of x264's preset (src/run/h264_writer.hpp).
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)

include(GNUInstallDirs)
set(REEMVS_WARNINGS -Wall -Wextra -Wpedantic)
# __FILE__ (in OpenCV's CV_Assert, for one) relative to the source tree: the
# built library and binary hold no path into the tree they were built from.
add_compile_options("-fmacro-prefix-map=${CMAKE_CURRENT_SOURCE_DIR}/=")
if(REEMVS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(REEMVS_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
configure_file(include/reemvs/core/version.hpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/generated/reemvs/core/version.hpp" @ONLY)
# The source tree's path, for tests and build-tree tools only (never installed).
configure_file(include/reemvs/core/source_dir.hpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/generated_build/reemvs/core/source_dir.hpp" @ONLY)
# The build tree's data directory (core/data_dir.hpp): a link to the source tree.
file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/reemvs-data" SYMBOLIC)

# --- The library ---------------------------------------------------------
file(GLOB_RECURSE REEMVS_LIB_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/sim/*.cpp src/perception/*.cpp src/control/*.cpp
     src/scenario/*.cpp src/run/*.cpp src/campaign/*.cpp)
add_library(reemvs_lib STATIC ${REEMVS_LIB_SOURCES})
set_target_properties(reemvs_lib PROPERTIES OUTPUT_NAME reemvs EXPORT_NAME reemvs POSITION_INDEPENDENT_CODE ON)
target_include_directories(reemvs_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(reemvs_lib PRIVATE ${REEMVS_WARNINGS})
target_link_libraries(reemvs_lib PUBLIC
  mujoco::mujoco Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json
  PkgConfig::OSMESA PkgConfig::LIBAV Threads::Threads)
add_library(reemvs::reemvs ALIAS reemvs_lib)

# --- The application layer (src/app, include/reemvs/app; not installed):
# what a process does and a library must not: run directories with their
# exit codes, signal handling, sweeps of forked workers, the python plots,
# loading plugins.  The CLI and the tests link it.
file(GLOB REEMVS_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
list(REMOVE_ITEM REEMVS_APP_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/src/app/main.cpp")
add_library(reemvs_app STATIC ${REEMVS_APP_SOURCES})
target_compile_options(reemvs_app PRIVATE ${REEMVS_WARNINGS})
# The whole library with it, its symbols exported by the executable: a
# plugin (--controller / --detector PLUGIN.so) calls into it without
# linking a copy of its own.
target_link_libraries(reemvs_app PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,reemvs_lib>" ${CMAKE_DL_LIBS})

# --- The CLI -------------------------------------------------------------
add_executable(reemvs src/app/main.cpp)
target_compile_options(reemvs PRIVATE ${REEMVS_WARNINGS})
set_target_properties(reemvs PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(reemvs PRIVATE reemvs_app CLI11::CLI11)

# --- What a controller plugin builds against (reemvs::plugin): the headers
# and their dependencies' headers, no library (the executable has it).
add_library(reemvs_plugin INTERFACE)
set_target_properties(reemvs_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(reemvs_plugin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(reemvs_plugin INTERFACE
  $<BUILD_INTERFACE:mujoco::mujoco> $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
  $<INSTALL_INTERFACE:mujoco::mujoco> $<INSTALL_INTERFACE:Eigen3::Eigen> $<INSTALL_INTERFACE:nlohmann_json::nlohmann_json>)
target_include_directories(reemvs_plugin SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
add_library(reemvs::plugin ALIAS reemvs_plugin)

# --- Marker texture generator (tools/make_markers.cpp) --------------------
add_executable(reemvs_make_markers tools/make_markers.cpp)
target_compile_options(reemvs_make_markers PRIVATE ${REEMVS_WARNINGS})
target_link_libraries(reemvs_make_markers PRIVATE reemvs_lib)
target_include_directories(reemvs_make_markers PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated_build")

# --- The Python package (python/): import reemvs -------------------------
set_target_properties(reemvs_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_subdirectory(python)

# --- Install: cmake --install build --prefix P --------------------------------
#   P/bin/reemvs; P/share/reemvs/{models,scenarios,tools/plot_*.py} (found by
#   the binary relative to itself, core/data_dir.hpp); P/include/reemvs;
#   P/lib/libreemvs.a and P/lib/cmake/reemvs (find_package(reemvs): reemvs::reemvs).
install(TARGETS reemvs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS reemvs_lib reemvs_plugin EXPORT reemvsTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The installed API: what a program or a plugin needs (a scenario, a run,
# a controller, a detector, observations, poses, the model and its
# kinematics) and what those headers include; the kernels (noise, lens,
# Bayer, occlusion, rendering), the world, the recorder, campaigns (but the
# feasibility oracle, whose verdict a run's result carries) and the
# application layer stay private.  cli.install_and_consumer compiles every
# installed header alone against the prefix.
set(REEMVS_PUBLIC_HEADERS
  include/reemvs/campaign/feasibility.hpp
  include/reemvs/control/acquisition.hpp
  include/reemvs/control/controller.hpp
  include/reemvs/control/controller_plugin.hpp
  include/reemvs/control/gain.hpp
  include/reemvs/control/gaze_task.hpp
  include/reemvs/control/hand_task.hpp
  include/reemvs/control/joint_limit_avoidance.hpp
  include/reemvs/control/limit_guard.hpp
  include/reemvs/control/linalg.hpp
  include/reemvs/control/pbvs.hpp
  include/reemvs/control/projectors.hpp
  include/reemvs/control/servo_controller.hpp
  include/reemvs/control/task_params.hpp
  include/reemvs/control/velocity_scaling.hpp
  include/reemvs/control/view_plan.hpp
  include/reemvs/core/camera_intrinsics.hpp
  include/reemvs/core/enum_names.hpp
  include/reemvs/core/errors.hpp
  include/reemvs/core/joints.hpp
  include/reemvs/core/measured_joints.hpp
  include/reemvs/core/model_ptr.hpp
  include/reemvs/core/observations.hpp
  include/reemvs/core/pose.hpp
  include/reemvs/core/rng.hpp
  include/reemvs/core/schema.hpp
  include/reemvs/perception/aruco_perception.hpp
  include/reemvs/perception/detector.hpp
  include/reemvs/perception/detector_plugin.hpp
  include/reemvs/perception/ideal_perception.hpp
  include/reemvs/perception/image_chain.hpp
  include/reemvs/perception/image_params.hpp
  include/reemvs/perception/marker_layout.hpp
  include/reemvs/perception/markers.hpp
  include/reemvs/perception/observation.hpp
  include/reemvs/run/runner.hpp
  include/reemvs/run/trace.hpp
  include/reemvs/scenario/scenario.hpp
  include/reemvs/sim/camera.hpp
  include/reemvs/sim/encoder.hpp
  include/reemvs/sim/kinematic_model.hpp
  include/reemvs/sim/motor_loop.hpp
  include/reemvs/sim/mujoco.hpp
  include/reemvs/sim/render_flags.hpp
  include/reemvs/sim/robot.hpp)
foreach(h IN LISTS REEMVS_PUBLIC_HEADERS)
  string(REGEX REPLACE "^include/(.*)/[^/]+$" "\\1" dir "${h}")
  install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir})
endforeach()
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/generated/reemvs/core/version.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/reemvs/core)
install(DIRECTORY models scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/reemvs)
install(PROGRAMS tools/plot_run.py tools/plot_campaign.py tools/plot_compare.py DESTINATION ${CMAKE_INSTALL_DATADIR}/reemvs/tools)
install(EXPORT reemvsTargets NAMESPACE reemvs:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reemvs)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/reemvsConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/reemvsConfig.cmake"
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reemvs)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/reemvsConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/reemvsConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/reemvsConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reemvs)

# --- A Debian package: cpack -G DEB (in build/) -> reemvs_<version>_amd64.deb --
# Depends: the shared libraries' packages as dpkg-shlibdeps finds them, plus
# Python and matplotlib for the plots.  To build against the library, the
# dependencies' -dev packages are needed too (Suggests).
set(CPACK_PACKAGE_NAME reemvs)
set(CPACK_PACKAGE_VENDOR "reemvs developers")
set(CPACK_PACKAGE_CONTACT "reemvs developers <reemvs@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Visual servoing testbed for a simulated REEM humanoid upper body (MuJoCo, ArUco)")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy, python3-yaml")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libmujoco-dev, libqhull-dev, libeigen3-dev, libopencv-dev, libopencv-contrib-dev, libyaml-cpp-dev, nlohmann-json3-dev, libosmesa6-dev, libavformat-dev, libavcodec-dev, libavutil-dev, parallel, slurm-client")
include(CPack)

# --- Tests ---------------------------------------------------------------
if(REEMVS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
