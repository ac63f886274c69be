# The Python module `vasotone` (pybind11, Debian's python3-pybind11): build/python/vasotone*.so.
# pipelines/setup.sh points Debian's python at that folder (a .pth file), docs/python.md.
find_package(Python3 COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(STATUS "vasotone: no pybind11 / Python 3 development files: the Python module is not built")
  return()
endif()
# NO_EXTRAS: no link-time optimisation and no strip (CI time, docs/development.md: the LTO link recompiled the
# module's one source at link time, ~24 s serial). The module's own source only converts arguments and results; the
# numbers are computed in the static libraries, which are not LTO objects either way.
# model_hooks.cpp: the FE model's hooks (fe/) or none (no_fe/), python/model_hooks.h.
if(VASOTONE_WITH_FE)
  set(vasotone_python_hooks fe/model_hooks.cpp)
else()
  set(vasotone_python_hooks no_fe/model_hooks.cpp)
endif()
pybind11_add_module(vasotone_python NO_EXTRAS vasotone_module.cpp ${vasotone_python_hooks})
set_target_properties(vasotone_python PROPERTIES OUTPUT_NAME vasotone LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(vasotone_python PRIVATE vasotone::commands vasotone::network vasotone::runtime vasotone::common fmt::fmt)
if(VASOTONE_WITH_FE)
  target_link_libraries(vasotone_python PRIVATE vasotone::offline)
endif()
