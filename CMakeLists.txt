cmake_minimum_required(VERSION 3.18)
project(vasotone VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
# compile_commands.json in the build tree: pipelines/tidy.sh runs clang-tidy over it (docs/development.md).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VASOTONE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(VASOTONE_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(VASOTONE_CLANG_TIDY_TEST "Add the slow ctest test source-checks:clang-tidy (pipelines/tidy.sh, 10-20 min)" OFF)
option(VASOTONE_WITH_FE "Link the offline finite-element model into the vasotone executable (local commands, full-FE fallback)" ON)
option(VASOTONE_WITH_MPI "Distributed table builds with MPI (if found)" ON)
option(VASOTONE_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer, assertions on (the CI's build-asan tree)" OFF)
if(VASOTONE_SANITIZE)
  # Every target, Debug or not: a sanitizer finding aborts the test (no recovery), asserts stay on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
endif()
option(VASOTONE_BUILD_PYTHON "Build the Python module vasotone (pybind11, if found; docs/python.md)" ON)
# The Python module links the static libraries into a shared object: they need position-independent code.
if(VASOTONE_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(NLopt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(SuiteSparseLibs REQUIRED)
find_package(fmt REQUIRED)  # Debian libfmt-dev (9.1): the text output of the commands (vasotone::commands)
# MPI for distributed table builds, optional: vasotone_mpi carries MPI::MPI_CXX and VASOTONE_HAVE_MPI when found.
add_library(vasotone_mpi INTERFACE)
if(VASOTONE_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_link_libraries(vasotone_mpi INTERFACE MPI::MPI_CXX)
    target_compile_definitions(vasotone_mpi INTERFACE VASOTONE_HAVE_MPI=1)
  endif()
endif()

# Warnings only for our own targets (no global flag edits).
add_library(vasotone_warnings INTERFACE)
target_compile_options(vasotone_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Precompiled headers (CI time, docs/development.md "CI time"): Eigen and the standard headers that nearly every
# source parses (Eigen/Dense + Eigen/Sparse alone ~4-5 s of CPU per source), precompiled once per target; CLI11 for
# the executable, Catch2 for the test executables. A precompiled header costs ~10 s to generate, so only targets
# with three or more sources get one. The generated code is the same (same declarations, same flags); OFF for
# builds that want each source to stand on its own includes (clang-tidy, include hygiene).
option(VASOTONE_PRECOMPILED_HEADERS "Precompile Eigen, the standard library and CLI11/Catch2 headers per target" ON)
set(VASOTONE_PCH_HEADERS <Eigen/Dense> <Eigen/Sparse> <algorithm> <array> <cmath> <cstddef> <functional> <map>
    <memory> <optional> <sstream> <stdexcept> <string> <utility> <vector>)
function(vasotone_precompile_headers target)
  if(NOT VASOTONE_PRECOMPILED_HEADERS)
    return()
  endif()
  get_target_property(sources ${target} SOURCES)
  list(FILTER sources INCLUDE REGEX "\\.cpp$")
  list(LENGTH sources count)
  if(count GREATER_EQUAL 3)
    target_precompile_headers(${target} PRIVATE ${VASOTONE_PCH_HEADERS} ${ARGN})
  endif()
endfunction()

# Debian nlohmann-json3-dev: common/json.cpp writes the --json output with it (only that source includes it);
# the tests parse the JSON they check with it.
find_package(nlohmann_json 3 REQUIRED)

# Unity builds (CI time, docs/development.md "CI time"): each target's sources compiled in batches of 8, so that the
# Eigen templates they share are instantiated and optimised once per batch instead of once per source: -20 % of
# the CPU of a cold build of common + runtime (sanitizer flags, measured side by side 2026-12-20). An edit
# recompiles its whole batch, so it is OFF by default; pipelines/setup.sh and pipelines/sanitize.sh (cold builds,
# CI) turn it on. Names at namespace scope must then be unique across a target's sources, anonymous namespaces
# included (a clash is a compile error, not a silent change). The generated code computes the same numbers
# (SSE2 arithmetic, no -march so no fused multiply-add, no -ffast-math: inlining across sources reorders no
# operation); the eight studies' slow.csv were compared byte for byte when it was turned on.
option(VASOTONE_UNITY_BUILD "Compile each target's sources in batches of 8 (faster cold builds)" OFF)
if(VASOTONE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

add_subdirectory(common)
add_subdirectory(runtime)
if(VASOTONE_WITH_FE)
  add_subdirectory(offline)
endif()
add_subdirectory(app)  # the vasotone executable (build/vasotone)
if(VASOTONE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(VASOTONE_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 REQUIRED)
  add_subdirectory(tests)
endif()
if(VASOTONE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
