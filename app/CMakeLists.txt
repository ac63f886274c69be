# The single `vasotone` executable: parse, build, run, report. The commands that need the FE model are in fe/ and
# register themselves through add_fe_extensions (commands.h); without the FE target no_fe/ supplies an empty one.
file(GLOB VASOTONE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(VASOTONE_WITH_FE)
  file(GLOB VASOTONE_CLI_FE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fe/*.cpp)
else()
  set(VASOTONE_CLI_FE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/no_fe/fe_extensions.cpp)
endif()
add_executable(vasotone ${VASOTONE_CLI_SOURCES} ${VASOTONE_CLI_FE_SOURCES})
target_link_libraries(vasotone PRIVATE vasotone::commands vasotone::runtime vasotone::common CLI11::CLI11 vasotone_warnings)
vasotone_precompile_headers(vasotone <CLI/CLI.hpp>)
# CI time (docs/development.md): the executable's own sources only bind options and print (the numbers are
# computed in the libraries, at the build type's flags); CLI11's header compiles ~10 s of code into each of them at
# -O3, ~4 s at -O1. ISO C++ without -march: no floating-point contraction, the same results at -O1. Empty: the
# build type's flags.
set(VASOTONE_APP_OPTIMIZATION "-O1" CACHE STRING "Optimisation flag of the executable's own sources in non-Debug builds")
target_compile_options(vasotone PRIVATE $<$<NOT:$<CONFIG:Debug>>:${VASOTONE_APP_OPTIMIZATION}>)
if(VASOTONE_WITH_FE)
  target_link_libraries(vasotone PRIVATE vasotone::offline)
endif()
# The executable sits at the top of the build tree: build/vasotone.
set_target_properties(vasotone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
