# The Python package `slipnav`: the pybind11 module _slipnav (one translation unit per library) and
# the pure-Python parts (slipnav/), laid out in the build tree as they are installed, so that
# `PYTHONPATH=build/<preset>/python python3 -c "import slipnav"` works before any install.
# Built with Debian's python3 (/usr/bin/python3), whose numpy and dask the package uses.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)

pybind11_add_module(slipnav_python MODULE NO_EXTRAS  # no LTO: links in seconds, not minutes
  src/module.cc src/slip_bindings.cc src/maps_bindings.cc src/perception_bindings.cc
  src/traversability_bindings.cc src/planner_bindings.cc)
set_target_properties(slipnav_python PROPERTIES
  OUTPUT_NAME _slipnav
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/slipnav"
  # installed at <prefix>/lib/python3.X/dist-packages/slipnav: the libraries are in <prefix>/LIBDIR
  INSTALL_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(slipnav_python PRIVATE slipnav::slip slipnav::slip_io slipnav::maps slipnav::maps_io
                                             slipnav::maps_sim slipnav::perception slipnav::traversability
                                             slipnav::planner $<BUILD_INTERFACE:slipnav_warnings>)

# The pure-Python modules next to the extension, and where the command-line tool is.
set(SLIPNAV_PYTHON_SOURCES __init__.py distributed.py)
foreach(f IN LISTS SLIPNAV_PYTHON_SOURCES)
  configure_file(slipnav/${f} "${CMAKE_CURRENT_BINARY_DIR}/slipnav/${f}" COPYONLY)
endforeach()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/slipnav/_paths.py"
     "# Written by CMake: where the command-line tool of this build tree is.\nCLI = \"${PROJECT_BINARY_DIR}/slipnav\"\n")

# Installed into the prefix's site folder (Debian: <prefix>/lib/python3.X/dist-packages, which
# Debian's python3 searches for the prefix /usr/local).
set(SLIPNAV_PYTHON_INSTALL_DIR "lib/python3.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "where `cmake --install` puts the slipnav Python package, relative to the prefix")
install(TARGETS slipnav_python LIBRARY DESTINATION "${SLIPNAV_PYTHON_INSTALL_DIR}/slipnav")
install(FILES slipnav/__init__.py slipnav/distributed.py DESTINATION "${SLIPNAV_PYTHON_INSTALL_DIR}/slipnav")
install(CODE "file(WRITE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${SLIPNAV_PYTHON_INSTALL_DIR}/slipnav/_paths.py\"
  \"# Written by cmake --install: where the command-line tool is.\\nCLI = \\\"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/slipnav\\\"\\n\")")
