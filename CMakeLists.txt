# thermo — simulation-and-validation harness for thermal 3D window analysis.
cmake_minimum_required(VERSION 3.22)
project(thermo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(THERMO_BUILD_TESTS "Build the GoogleTest suites" ON)
option(THERMO_BUILD_BENCH "Build the Google Benchmark binaries" ON)
set(THERMO_SANITIZE "" CACHE STRING
    "Comma-separated sanitizers for project targets, e.g. address,undefined")
option(THERMO_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; instruments project code \
with fuzzer-no-link,address,undefined)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ThermoTargets)

# Every dependency is a Debian 12 package; nothing is vendored or downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# nanoflann is header-only (libnanoflann-dev ships no CMake config in Debian 12).
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
add_library(thermo_nanoflann INTERFACE)
target_include_directories(thermo_nanoflann SYSTEM INTERFACE ${NANOFLANN_INCLUDE_DIR})

add_subdirectory(base)
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(hw)
add_subdirectory(scenarios)

if(THERMO_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "THERMO_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14 "
                      "-DCMAKE_C_COMPILER=clang-14; the compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()
if(THERMO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
elseif(THERMO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(THERMO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
