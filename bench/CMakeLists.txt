# Benchmarks: not tests. Their figures go to docs/benchmarks.md with machine and date.
# Not part of the default build (CI time, docs/development.md): `cmake --build build --target benchmarks` builds
# all of them, `--target NAME` one; the pipelines that run one build it first (pipelines/bench_tables.sh,
# pipelines/check_default_table.sh).
add_custom_target(benchmarks)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  add_dependencies(benchmarks ${name})
  target_link_libraries(${name} PRIVATE vasotone::runtime vasotone::common vasotone_warnings)
  if(VASOTONE_WITH_FE)
    target_link_libraries(${name} PRIVATE vasotone::offline)
  endif()
endforeach()
