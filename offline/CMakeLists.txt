# vasotone::offline — the local model, one library per sub-folder (one folder, one job):
#   mesh/ (geometry + mesh), materials/ (constitutive laws), fe/ (assembly, Newton, linear solvers),
#   chemistry/ (NO/ROS reaction-diffusion, tone coupling), sweep/ (pressure sweep, Eq. 27 fit, VTU),
#   local/ (the full local model: steady chemistry + tone + sweep + fit, the full-FE LocalModel),
#   tables/ (HDF5 table builder), calibration/ (fit of wall parameters to pressure-area data),
#   commands/ (the library side of the FE commands: local, check, tables build / train).
#   vasotone::offline links them all.
function(vasotone_offline_module name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    add_library(vasotone_offline_${name} INTERFACE)
    target_link_libraries(vasotone_offline_${name} INTERFACE vasotone::common ${ARGN})
  else()
    add_library(vasotone_offline_${name} ${srcs})
    target_link_libraries(vasotone_offline_${name} PUBLIC vasotone::common ${ARGN})
    target_link_libraries(vasotone_offline_${name} PRIVATE vasotone_warnings)
    vasotone_precompile_headers(vasotone_offline_${name})
  endif()
  add_library(vasotone::offline_${name} ALIAS vasotone_offline_${name})
endfunction()

vasotone_offline_module(mesh Eigen3::Eigen)
vasotone_offline_module(materials Eigen3::Eigen)
vasotone_offline_module(fe vasotone::offline_mesh vasotone::offline_materials SuiteSparse::UMFPACK SuiteSparse::CHOLMOD)
vasotone_offline_module(chemistry vasotone::offline_mesh vasotone::offline_fe SuiteSparse::UMFPACK SuiteSparse::CHOLMOD)
find_package(Threads REQUIRED)
vasotone_offline_module(sweep vasotone::offline_fe vasotone::offline_chemistry NLopt::nlopt Threads::Threads)
vasotone_offline_module(local vasotone::offline_sweep vasotone::offline_chemistry vasotone::runtime)
vasotone_offline_module(tables vasotone::offline_local HDF5::HDF5 vasotone_mpi)
vasotone_offline_module(calibration vasotone::offline_sweep NLopt::nlopt Threads::Threads tomlplusplus::tomlplusplus fmt::fmt)
# The library side of the commands that need the FE model (options, run_*, JSON / text / Markdown formatters;
# app/fe/ binds and prints). Text by libfmt.
vasotone_offline_module(commands vasotone::commands vasotone::offline_local vasotone::offline_tables
  vasotone::offline_calibration fmt::fmt)

add_library(vasotone_offline INTERFACE)
target_link_libraries(vasotone_offline INTERFACE vasotone::offline_mesh vasotone::offline_materials vasotone::offline_fe
  vasotone::offline_chemistry vasotone::offline_sweep vasotone::offline_local vasotone::offline_tables
  vasotone::offline_calibration vasotone::offline_commands)
add_library(vasotone::offline ALIAS vasotone_offline)
