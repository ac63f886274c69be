# One Catch2 executable per source folder; every TEST_CASE becomes a ctest test.
include(Catch)
add_library(vasotone_test_main STATIC test_main.cpp)
target_link_libraries(vasotone_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(vasotone_test_main PUBLIC VASOTONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VASOTONE_BINARY="$<TARGET_FILE:vasotone>")

function(vasotone_add_test_folder name folder)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(srcs)
    add_executable(${name} ${srcs})
    target_link_libraries(${name} PRIVATE vasotone_test_main ${ARGN} vasotone_warnings)
    add_dependencies(${name} vasotone)
    catch_discover_tests(${name} TEST_PREFIX "${folder}: " PROPERTIES TIMEOUT 900)
  endif()
endfunction()

vasotone_add_test_folder(tests_common common vasotone::common)
vasotone_add_test_folder(tests_runtime runtime vasotone::runtime vasotone::common)
if(VASOTONE_WITH_FE)
  vasotone_add_test_folder(tests_offline offline vasotone::offline vasotone::common)
  vasotone_add_test_folder(tests_verification verification vasotone::offline vasotone::runtime vasotone::common)
endif()
