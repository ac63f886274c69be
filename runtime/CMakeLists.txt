# vasotone::runtime — 0D network, inflow, time integration, periodic steady state (no FE code).
file(GLOB VASOTONE_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vasotone_runtime ${VASOTONE_RUNTIME_SOURCES})
add_library(vasotone::runtime ALIAS vasotone_runtime)
find_package(Threads REQUIRED)
target_link_libraries(vasotone_runtime PUBLIC vasotone::common
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared HDF5::HDF5 tomlplusplus::tomlplusplus Threads::Threads vasotone_warnings)
