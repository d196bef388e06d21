cmake_minimum_required(VERSION 3.18)
project(dnmpc VERSION 0.1.0 LANGUAGES CXX)

# Distributed nonlinear MPC for formation control (El-Ferik, Siddiqui, Lewis; IEEE TAC).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(DNMPC_BUILD_TESTS "Build the GoogleTest suite" ON)
# tools/fuzz.sh: clang with libFuzzer and AddressSanitizer over the whole tree, fuzz executables.
option(DNMPC_LIBFUZZER "Build the libFuzzer targets (clang only)" OFF)
if(DNMPC_LIBFUZZER)
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

# SuiteSparse 5 on Debian ships no CMake package: find BTF by hand.
find_path(BTF_INCLUDE_DIR btf.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(BTF_LIBRARY btf REQUIRED)
add_library(SuiteSparse::btf UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::btf PROPERTIES
  IMPORTED_LOCATION ${BTF_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${BTF_INCLUDE_DIR})

# Warnings for our own targets only.
add_library(dnmpc_warnings INTERFACE)
target_compile_options(dnmpc_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_subdirectory(common)
add_subdirectory(agent)
add_subdirectory(tools)
add_subdirectory(examples)

if(DNMPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
