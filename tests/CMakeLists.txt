# One Catch2 executable per test folder (tests/<area>/<module>/); every TEST_CASE becomes a ctest test.
include(Catch)
add_library(vasotone_test_main STATIC test_main.cpp)
target_link_libraries(vasotone_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(vasotone_test_main PUBLIC VASOTONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Compile time (docs/development.md, "CI time"): in optimised builds the test sources' own code (Catch2's main and
# assertions, fixtures) is compiled at -O1 instead of -O3, about half the CPU time of those objects; the libraries
# and the executable under test keep the build type's flags. ISO C++ (no FP contraction) and no -march: the
# floating-point results of header code inlined into a test are the same at -O1 and -O3. Empty: the build type's.
set(VASOTONE_TEST_OPTIMIZATION "-O1" CACHE STRING "Optimisation flag of the test sources in non-Debug builds")
set(vasotone_test_opt $<$<NOT:$<CONFIG:Debug>>:${VASOTONE_TEST_OPTIMIZATION}>)
# Catch2's own implementation (the test runner, not code under test) at -O0: 34 -> 26 s of CPU (2026-12-20).
target_compile_options(vasotone_test_main PRIVATE -O0)

function(vasotone_add_test_folder name folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(srcs)
    add_executable(${name} ${srcs})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE vasotone_test_main ${ARGN} vasotone_warnings)
    target_compile_options(${name} PRIVATE ${vasotone_test_opt})
    vasotone_precompile_headers(${name} <catch2/catch.hpp>)
    target_compile_definitions(${name} PRIVATE VASOTONE_BINARY="$<TARGET_FILE:vasotone>")
    catch_discover_tests(${name} TEST_PREFIX "${folder}: " PROPERTIES TIMEOUT 900 ${vasotone_test_properties_${name}})
  endif()
endfunction()

vasotone_add_test_folder(tests_common common vasotone::common nlohmann_json::nlohmann_json)  # json_test parses
vasotone_add_test_folder(tests_runtime runtime vasotone::commands vasotone::runtime vasotone::common
                         nlohmann_json::nlohmann_json)  # commands_test parses the JSON it checks
# tests_runtime_network reads the peer's stored results with nlohmann-json (../shared/peers/svzerodsolver, tests/support/peer_cases.h).
vasotone_add_test_folder(tests_runtime_network runtime/network vasotone::commands vasotone::network vasotone::common
                         nlohmann_json::nlohmann_json)
if(TARGET tests_runtime_network)
  add_dependencies(tests_runtime_network vasotone)  # command_test runs the real executable
endif()
# tests_cli parses the JSON it checks with nlohmann-json (json_roundtrip_test recomputes a solve: runtime).
vasotone_add_test_folder(tests_cli cli vasotone::runtime vasotone::common nlohmann_json::nlohmann_json)
if(TARGET tests_cli)
  add_dependencies(tests_cli vasotone)  # runs the real executable
endif()
# verification/reduced: its checks share one coarse table with /reduced, built and trained once by a fixture setup
# (the hidden test case [.coarse-table], ~2-3 min of CPU); the checks then run side by side under ctest -j.
set(vasotone_test_properties_tests_verification_reduced FIXTURES_REQUIRED reduced_coarse_table)
if(VASOTONE_WITH_FE)
  foreach(area offline verification)
    file(GLOB subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${area} ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*)
    foreach(sub ${subdirs})
      if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area}/${sub})
        vasotone_add_test_folder(tests_${area}_${sub} ${area}/${sub} vasotone::offline vasotone::runtime vasotone::common
                                 nlohmann_json::nlohmann_json)  # the CLI tests parse the JSON they check
        if(TARGET tests_${area}_${sub})
          add_dependencies(tests_${area}_${sub} vasotone)  # some verification cases run the executable
        endif()
      endif()
    endforeach()
  endforeach()
endif()

if(TARGET tests_verification_reduced)
  add_test(NAME "verification/reduced:coarse-table-build-and-train" COMMAND tests_verification_reduced "[.coarse-table]")
  # COST: the longest test, started first on a fresh tree (no cost data yet). TIMEOUT: 900 s was not enough on the
  # shared 2-core machine at load 10 (build ~7 min + training ~12 min wall there; ~3.5 min on an idle machine).
  set_tests_properties("verification/reduced:coarse-table-build-and-train" PROPERTIES
                       FIXTURES_SETUP reduced_coarse_table TIMEOUT 1800 COST 1000)
  add_test(NAME "verification/reduced:coarse-table-remove" COMMAND ${CMAKE_COMMAND} -E rm -rf reduced-coarse-table)
  set_tests_properties("verification/reduced:coarse-table-remove" PROPERTIES FIXTURES_CLEANUP reduced_coarse_table)
endif()

# Robustness corpus (tests/robustness/README.md): inputs generated at test time from the shipped table, every
# case of cases.txt run through the executable (exit code + message, never a signal); label "robustness".
add_executable(vasotone_make_corpus robustness/make_corpus.cpp robustness/network_corpus.cpp)
target_link_libraries(vasotone_make_corpus PRIVATE vasotone::runtime vasotone::common vasotone_warnings)
set(VASOTONE_CORPUS_DIR ${CMAKE_CURRENT_BINARY_DIR}/robustness-corpus)
# The generator only writes the inputs, so a tree may run another tree's: the sanitizer stage passes the Release
# tree's (pipelines/sanitize.sh): the same files for 9 s of CPU instead of 28 s (measured 2026-12-20, two runs each;
# instrumented, it recomputes each sealed table's checksum 10x slower). In the sanitizer stage of the cold .ci/run
# rehearsals (2026-12-20) the fixture took 45 s with the instrumented generator and 24 s with the Release one.
set(VASOTONE_CORPUS_GENERATOR "" CACHE FILEPATH "vasotone_make_corpus that writes the robustness corpus (empty: this tree's)")
set(corpus_generator $<TARGET_FILE:vasotone_make_corpus>)
if(VASOTONE_CORPUS_GENERATOR)
  set(corpus_generator ${VASOTONE_CORPUS_GENERATOR})
endif()
add_test(NAME robustness:generate-corpus
         COMMAND ${corpus_generator} ${PROJECT_SOURCE_DIR}/tables/default.h5 ${VASOTONE_CORPUS_DIR})
set_tests_properties(robustness:generate-corpus PROPERTIES FIXTURES_SETUP robustness_corpus LABELS robustness)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/robustness/cases.txt robustness_lines)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/robustness/cases.txt)
foreach(line IN LISTS robustness_lines)
  if(line MATCHES "^#" OR line STREQUAL "")
    continue()
  endif()
  string(REPLACE "|" ";" fields "${line}")
  list(GET fields 0 case_name)
  list(GET fields 1 case_exit)
  list(GET fields 2 case_needle)
  list(GET fields 3 case_args)
  string(STRIP "${case_name}" case_name)
  string(STRIP "${case_exit}" case_exit)
  string(STRIP "${case_needle}" case_needle)
  string(STRIP "${case_args}" case_args)
  set(case_labels robustness)
  if(case_args MATCHES "^(tables build|tables train|local |check |calibrate )" OR case_name MATCHES "-fe$")  # commands of the FE model
    if(NOT VASOTONE_WITH_FE)
      continue()
    endif()
    list(APPEND case_labels needs_fe)
  endif()
  add_test(NAME robustness:${case_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robustness/check_case.sh $<TARGET_FILE:vasotone> ${case_exit}
                   "${case_needle}" ${VASOTONE_CORPUS_DIR} ${PROJECT_SOURCE_DIR} "${case_args}")
  set_tests_properties(robustness:${case_name} PROPERTIES FIXTURES_REQUIRED robustness_corpus LABELS "${case_labels}"
                       TIMEOUT 400)
endforeach()

# Python tests (tests/python/*_test.py, run by /usr/bin/python3 from the source root with assertions): the
# sensitivity command end to end, the Python module (only when the module is built), and the network files of
# pipelines/networks/ with their reference solver (docs/networks.md; needs numpy/scipy and ../shared/peers).
foreach(script sensitivity_cli_test module_test networks_test)
  if(script STREQUAL "module_test" AND NOT TARGET vasotone_python)
    continue()
  endif()
  add_test(NAME "python/${script}" COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/${script}.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties("python/${script}" PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/python;VASOTONE_BINARY=$<TARGET_FILE:vasotone>;VASOTONE_TABLE=")
endforeach()

# The shipped table's lumen law against refined FE sweeps between the sweep points and off the N grid
# (docs/model.md section 5: within 1 % at every refined pressure; Eq. 27's error printed beside it).
if(VASOTONE_WITH_FE)
  add_test(NAME pressure-area:shipped-table-law-vs-refined-fe-sweeps
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/pipelines/check_pressure_area.py
                   --vasotone $<TARGET_FILE:vasotone> --table ${PROJECT_SOURCE_DIR}/tables/default.h5
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(pressure-area:shipped-table-law-vs-refined-fe-sweeps
                       PROPERTIES TIMEOUT 300)
endif()

# Each artery preset's basal A(p) (FE sweep, default mesh, 2-3 s each) against its published reference curve
# within the tolerance docs/arteries.md states and justifies (pipelines/arteries/check_arteries.py reads the
# committed data files); the abdominal-aorta preset also equals the defaults exactly.
if(VASOTONE_WITH_FE)
  foreach(artery abdominal-aorta common-carotid femoral)
    add_test(NAME arteries:${artery}-against-reference
             COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/pipelines/arteries/check_arteries.py
                     --vasotone $<TARGET_FILE:vasotone> --preset ${artery} --check-defaults
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(arteries:${artery}-against-reference PROPERTIES LABELS arteries TIMEOUT 300)
  endforeach()
endif()

# Source checks (docs/development.md, "Source checks"), seconds, no dependency beyond python3: no function over
# 100 lines outside tests/ (pipelines/check_sources.py counts as clang-tidy's readability-function-size does;
# pipelines/tidy.sh runs clang-tidy itself), no include against the source tree's floors, no comment naming a
# file that does not exist, no test name ctest cannot select (a ';' or '['), and the scanner's own test on snippets
# with known answers.
foreach(check function-size layers references test-names self-test)
  add_test(NAME source-checks:${check} COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/pipelines/check_sources.py ${check})
  set_tests_properties(source-checks:${check} PROPERTIES LABELS source-checks TIMEOUT 120)
endforeach()
# clang-tidy itself with the root .clang-tidy over every non-test source (10-20 min on 2 cores): opt-in.
if(VASOTONE_CLANG_TIDY_TEST)
  add_test(NAME source-checks:clang-tidy COMMAND bash ${PROJECT_SOURCE_DIR}/pipelines/tidy.sh --build ${PROJECT_BINARY_DIR})
  set_tests_properties(source-checks:clang-tidy PROPERTIES LABELS source-checks TIMEOUT 3600)
endif()
