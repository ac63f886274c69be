# vasotone::common — units, parameters (one struct per config section), config parsing,
# the closed-form maps of the paper (Eq. 1, 24, 25, 26, 27, 28, 29), JSON output, errors.
# table/: the table file format (schema, grid files, merge, checksums; docs/tables.md section 5).
file(GLOB VASOTONE_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/table/*.cpp)
add_library(vasotone_common ${VASOTONE_COMMON_SOURCES})
add_library(vasotone::common ALIAS vasotone_common)
vasotone_precompile_headers(vasotone_common)
target_include_directories(vasotone_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vasotone_common PUBLIC Eigen3::Eigen HDF5::HDF5 fmt::fmt PRIVATE tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json vasotone_warnings)  # nlohmann: common/json.cpp only
target_compile_definitions(vasotone_common PUBLIC VASOTONE_VERSION="${PROJECT_VERSION}")
