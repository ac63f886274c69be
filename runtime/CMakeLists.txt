# vasotone::runtime — 0D network, inflow, time integration, periodic steady state (no FE code).
file(GLOB VASOTONE_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vasotone_runtime ${VASOTONE_RUNTIME_SOURCES})
add_library(vasotone::runtime ALIAS vasotone_runtime)
vasotone_precompile_headers(vasotone_runtime)
find_package(Threads REQUIRED)
target_link_libraries(vasotone_runtime PUBLIC vasotone::common
  PRIVATE vasotone::network nlohmann_json::nlohmann_json SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared HDF5::HDF5 tomlplusplus::tomlplusplus Threads::Threads fmt::fmt vasotone_warnings)

add_subdirectory(network)  # vasotone::network: the network as DAE elements, the peer's JSON format

# vasotone::commands — the library side of the vasotone commands (commands/: options, run_*, JSON and text
# formatters; app/ binds and prints). Text by libfmt.
file(GLOB VASOTONE_COMMANDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_library(vasotone_commands ${VASOTONE_COMMANDS_SOURCES})
add_library(vasotone::commands ALIAS vasotone_commands)
vasotone_precompile_headers(vasotone_commands)
target_link_libraries(vasotone_commands PUBLIC vasotone::runtime vasotone::network vasotone::common PRIVATE fmt::fmt vasotone_warnings)
