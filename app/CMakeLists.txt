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
if(VASOTONE_WITH_FE)
  target_link_libraries(vasotone PRIVATE vasotone::offline)
endif()
# The executable sits at the top of the build tree: build/vasotone.
set_target_properties(vasotone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
