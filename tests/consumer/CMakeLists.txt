# A user's code against the installed reemvs (the install test builds it):
# a program linking the library (reemvs::reemvs), and the same control law as
# a plugin of the reemvs executable (reemvs::plugin: headers only); a
# detector of the user's as a plugin.
cmake_minimum_required(VERSION 3.25)
project(reemvs_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(reemvs 0.1 REQUIRED)
add_executable(my_controller my_controller.cpp)
target_link_libraries(my_controller PRIVATE reemvs::reemvs)
add_library(plain_pbvs MODULE plain_pbvs_plugin.cpp)
target_link_libraries(plain_pbvs PRIVATE reemvs::plugin)
add_library(subpix_detector MODULE subpix_detector_plugin.cpp)
target_link_libraries(subpix_detector PRIVATE reemvs::plugin)
add_library(wrong_abi MODULE wrong_abi_plugin.cpp)
target_link_libraries(wrong_abi PRIVATE reemvs::plugin)
