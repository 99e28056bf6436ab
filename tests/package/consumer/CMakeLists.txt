# A downstream project: find_package(capstep) against an installed tree, link, run.
cmake_minimum_required(VERSION 3.25)
project(consumer CXX)
find_package(capstep REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE capstep::control)
