cmake_minimum_required(VERSION 3.25)
project(ovicut VERSION 0.1.0 LANGUAGES CXX C)

# Release unless told otherwise: the cell runs optimised code, and the
# benchmarks and timing goals are stated for it.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OVICUT_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(OVICUT_BUILD_TESTS "Build the tests" ON)
option(OVICUT_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(OVICUT_FUZZ "Build only the libFuzzer targets (tests/fuzz; clang, preset fuzz)" OFF)
if(OVICUT_FUZZ)
  set(OVICUT_BUILD_TESTS OFF)
  set(OVICUT_BUILD_BENCHMARKS OFF)
endif()

include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)
include(cmake/Layers.cmake)

enable_testing()

# The fuzz build compiles the parsers' sources in tests/fuzz and nothing else.
if(OVICUT_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

# One static library per layer; the link graph is the layering
# (docs/architecture.md). Order matters: a layer only sees the ones above it.
add_subdirectory(algo)
add_subdirectory(config)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(sim)
add_subdirectory(app)

if(OVICUT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
