cmake_minimum_required(VERSION 3.18)
project(walktune VERSION 0.1.0 LANGUAGES CXX)

# Build options carry the project prefix and are printed below so a build log says how it was made.
option(WALKTUNE_BUILD_PYTHON "Build the walktune._native pybind11 module" ON)
option(WALKTUNE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(WALKTUNE_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(WALKTUNE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
set(WALKTUNE_PYTHON "" CACHE FILEPATH
    "Python interpreter to build the module for; empty = the Python that Blender embeds")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(WALKTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

message(STATUS "walktune: WALKTUNE_BUILD_PYTHON=${WALKTUNE_BUILD_PYTHON}")
message(STATUS "walktune: WALKTUNE_BUILD_TESTS=${WALKTUNE_BUILD_TESTS}")
message(STATUS "walktune: WALKTUNE_BUILD_FUZZ=${WALKTUNE_BUILD_FUZZ}")
message(STATUS "walktune: WALKTUNE_SANITIZE=${WALKTUNE_SANITIZE}")
message(STATUS "walktune: CMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}")

add_subdirectory(native)

if(WALKTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/native)
endif()

option(WALKTUNE_BUILD_BENCH "Build the C++ benchmarks in bench/" ON)
message(STATUS "walktune: WALKTUNE_BUILD_BENCH=${WALKTUNE_BUILD_BENCH}")
if(WALKTUNE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
