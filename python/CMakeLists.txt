# The Python module d3dmc (pybind11 over the C++ API of api/, numpy arrays out), built where
# Debian's pybind11-dev and Python's headers are, and installed beside Debian's Python modules,
# where it finds the installed libd3dmc.so by its run path. Not in sanitizer builds: Python
# cannot load an instrumented module.
if(D3DMC_SANITIZE)
  return()
endif()
# Debian's Python, for which the set-up installs python3-numpy and python3-dev, before any
# other Python on the PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for and tested with")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT (pybind11_FOUND AND Python3_Development.Module_FOUND))
  message(STATUS "pybind11-dev or the Python headers not found: the Python module is not built")
  return()
endif()
pybind11_add_module(d3dmc_python NO_EXTRAS d3dmc_module.cpp)
set_target_properties(d3dmc_python PROPERTIES OUTPUT_NAME d3dmc
  INSTALL_RPATH "$ORIGIN/../..")  # lib/python3/dist-packages -> lib
target_link_libraries(d3dmc_python PRIVATE d3dmc)
install(TARGETS d3dmc_python LIBRARY DESTINATION lib/python3/dist-packages)
