# A program of a user's against the installed reemvs (the install test builds
# it): find_package(reemvs) and the imported target reemvs::reemvs.
cmake_minimum_required(VERSION 3.25)
project(reemvs_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(reemvs 0.1 REQUIRED)
add_executable(my_controller my_controller.cpp)
target_link_libraries(my_controller PRIVATE reemvs::reemvs)
