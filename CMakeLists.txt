cmake_minimum_required(VERSION 3.25)
project(wavebroker VERSION 0.2.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compile

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(WAVEBROKER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WAVEBROKER_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(WAVEBROKER_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(WAVEBROKER_PROTOCOL_ONLY "Build only the protocol library" OFF)

# Warnings on, for every target of ours.
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(nlohmann_json 3.10 REQUIRED)

# Every include is spelled from the repository root: #include "protocol/frame.hpp".
set(WAVEBROKER_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(common)
add_subdirectory(protocol)
if(WAVEBROKER_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(WAVEBROKER_PROTOCOL_ONLY)
  return()
endif()

add_subdirectory(client)

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)            # Asio is header-only
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(CLI11 REQUIRED)

add_subdirectory(wave_theory)
add_subdirectory(wave_sources)
add_subdirectory(server)
add_subdirectory(sph_client)

if(WAVEBROKER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(WAVEBROKER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
