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

set(REEMVS_WARNINGS -Wall -Wextra -Wpedantic)
if(REEMVS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(REEMVS_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
configure_file(include/reemvs/core/version.hpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/generated/reemvs/core/version.hpp" @ONLY)

# --- The library ---------------------------------------------------------
file(GLOB_RECURSE REEMVS_LIB_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/sim/*.cpp src/perception/*.cpp src/control/*.cpp
     src/scenario/*.cpp src/run/*.cpp src/campaign/*.cpp)
add_library(reemvs_lib STATIC ${REEMVS_LIB_SOURCES})
set_target_properties(reemvs_lib PROPERTIES OUTPUT_NAME reemvs)
target_include_directories(reemvs_lib PUBLIC include "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_compile_options(reemvs_lib PRIVATE ${REEMVS_WARNINGS})
target_link_libraries(reemvs_lib PUBLIC
  mujoco::mujoco Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json
  PkgConfig::OSMESA PkgConfig::LIBAV Threads::Threads)
add_library(reemvs::reemvs ALIAS reemvs_lib)

# --- The CLI -------------------------------------------------------------
file(GLOB REEMVS_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(reemvs ${REEMVS_APP_SOURCES})
target_compile_options(reemvs PRIVATE ${REEMVS_WARNINGS})
target_link_libraries(reemvs PRIVATE reemvs_lib CLI11::CLI11)

# --- Marker texture generator (tools/make_markers.cpp) --------------------
add_executable(reemvs_make_markers tools/make_markers.cpp)
target_compile_options(reemvs_make_markers PRIVATE ${REEMVS_WARNINGS})
target_link_libraries(reemvs_make_markers PRIVATE reemvs_lib)

# --- Tests ---------------------------------------------------------------
if(REEMVS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
