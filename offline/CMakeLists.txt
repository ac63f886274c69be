# vasotone::offline — geometry + mesh, materials, FE (assembly, Newton, linear solvers),
# chemistry, sweep + fit, table builder. Sources live in sub-folders, one job each.
file(GLOB_RECURSE VASOTONE_OFFLINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vasotone_offline ${VASOTONE_OFFLINE_SOURCES})
add_library(vasotone::offline ALIAS vasotone_offline)
target_link_libraries(vasotone_offline PUBLIC vasotone::common Eigen3::Eigen
  PRIVATE SuiteSparse::CHOLMOD SuiteSparse::UMFPACK NLopt::nlopt vasotone_warnings)
