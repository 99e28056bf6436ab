cmake_minimum_required(VERSION 3.25)
project(capstep VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Hard-real-time humanoid control with capture steps and online learning")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CAPSTEP_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(CAPSTEP_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(CAPSTEP_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(CAPSTEP_WERROR "Treat warnings as errors" OFF)
set(CAPSTEP_SANITIZE "" CACHE STRING "Sanitizers: '', 'address' (ASan+UBSan) or 'thread' (TSan)")
set(CAPSTEP_ARCH "" CACHE STRING "Optional -march value, e.g. x86-64-v3 (default: the compiler's baseline)")

include(GNUInstallDirs)
include(cmake/capstep_helpers.cmake)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(rt)
add_subdirectory(drivers)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(tools)

if(CAPSTEP_BUILD_TESTS OR CAPSTEP_BUILD_BENCHMARKS OR CAPSTEP_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installation and an exported package, so another project can find_package(capstep).
include(CMakePackageConfigHelpers)
install(EXPORT capstepTargets NAMESPACE capstep:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/capstep)
configure_package_config_file(cmake/capstepConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/capstepConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/capstep)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/capstepConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/capstepConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/capstepConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/capstep)
install(DIRECTORY models config motions DESTINATION ${CMAKE_INSTALL_DATADIR}/capstep)
