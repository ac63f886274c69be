# vasotone::runtime — the runtime without FE code, one folder per role (docs/development.md, "The source tree"),
# lowest floor first: global/ (the study's network, inflow, integrators, periodic beat), reduced/ (reduced-order
# chemistry and mechanics data), local/ (local models: table, composite, transient), coupling/ (slow step, fixed
# point, scenario runner), output/ (results files, output expressions), analysis/ (sensitivity, Sobol',
# consistency). A folder includes only from its own and lower floors (ctest source-checks:layers).
set(VASOTONE_RUNTIME_ROLES global reduced local coupling output analysis)
set(VASOTONE_RUNTIME_SOURCES)
foreach(role ${VASOTONE_RUNTIME_ROLES})
  file(GLOB role_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${role}/*.cpp)
  list(APPEND VASOTONE_RUNTIME_SOURCES ${role_sources})
endforeach()
add_library(vasotone_runtime ${VASOTONE_RUNTIME_SOURCES})
add_library(vasotone::runtime ALIAS vasotone_runtime)
vasotone_precompile_headers(vasotone_runtime)
find_package(Threads REQUIRED)
target_link_libraries(vasotone_runtime PUBLIC vasotone::common
  PRIVATE vasotone::network nlohmann_json::nlohmann_json SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared HDF5::HDF5 tomlplusplus::tomlplusplus Threads::Threads fmt::fmt ${CMAKE_DL_LIBS}
          vasotone_warnings)  # CMAKE_DL_LIBS: dladdr (runtime/local/local_model.cpp default_table_path)

add_subdirectory(network)  # vasotone::network: the network as DAE elements, the peer's JSON format

# vasotone::commands — the library side of the vasotone commands (commands/: options, run_*, JSON and text
# formatters; app/ binds and prints). Text by libfmt.
file(GLOB VASOTONE_COMMANDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_library(vasotone_commands ${VASOTONE_COMMANDS_SOURCES})
add_library(vasotone::commands ALIAS vasotone_commands)
vasotone_precompile_headers(vasotone_commands)
target_link_libraries(vasotone_commands PUBLIC vasotone::runtime vasotone::network vasotone::common PRIVATE fmt::fmt vasotone_warnings)
