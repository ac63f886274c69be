# The single `vasotone` executable: parse, build, run, report.
file(GLOB VASOTONE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT VASOTONE_WITH_FE)  # the `local`, `check` and `calibrate` subcommands are the FE model's own
  list(FILTER VASOTONE_CLI_SOURCES EXCLUDE REGEX "/(local_[^/]*|check_command|calibrate_[^/]*)\\.cpp$")
endif()
add_executable(vasotone ${VASOTONE_CLI_SOURCES})
target_link_libraries(vasotone PRIVATE vasotone::runtime vasotone::common CLI11::CLI11 vasotone_warnings)
if(VASOTONE_WITH_FE)
  target_link_libraries(vasotone PRIVATE vasotone::offline)
  target_compile_definitions(vasotone PRIVATE VASOTONE_WITH_FE=1)
endif()
# The executable sits at the top of the build tree: build/vasotone.
set_target_properties(vasotone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
