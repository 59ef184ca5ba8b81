cmake_minimum_required(VERSION 3.25)
project(slipnav VERSION 0.1.0
  DESCRIPTION "Slip-aware path planning for wheeled robots over recorded point clouds"
  LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(CTest)  # defines BUILD_TESTING (ON by default)

option(SLIPNAV_BUILD_APPS "Build the slipnav command-line tool" ON)
option(SLIPNAV_BUILD_BENCHMARKS "Build the Google Benchmark drivers" OFF)
option(SLIPNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLIPNAV_FUZZ "Build the readers' libFuzzer targets (clang; the fuzz preset) and nothing else" OFF)

if(NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(SLIPNAV_CCACHE ccache)
  if(SLIPNAV_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${SLIPNAV_CCACHE}")
  endif()
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SlipnavCompileOptions)  # private interface target slipnav_warnings

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)  # private to the io targets
find_package(yaml-cpp REQUIRED)            # private to slip_io

# Modules, in dependency order: slip ← maps ← {perception, traversability} ← planner ← apps.
# slip/ and maps/ depend on Eigen alone; their io parts add the file formats.
add_subdirectory(common)
add_subdirectory(slip)
add_subdirectory(maps)
add_subdirectory(perception)
if(SLIPNAV_FUZZ)  # the fuzz build: the readers' libraries and their fuzz targets only
  if(BUILD_TESTING)
    add_subdirectory(fuzz)
  endif()
  return()
endif()
add_subdirectory(traversability)
add_subdirectory(planner)

if(SLIPNAV_BUILD_APPS)
  add_subdirectory(apps/slipnav)
endif()
option(SLIPNAV_BUILD_ROS "Build the ROS 1 node where ROS 1 is found" ON)
set(SLIPNAV_HAVE_ROS FALSE)
if(SLIPNAV_BUILD_ROS)
  add_subdirectory(ros)
endif()
option(SLIPNAV_BUILD_PYTHON "Build the Python package (pybind11; Debian's python3)" ON)
if(SLIPNAV_BUILD_PYTHON)
  add_subdirectory(python)
endif()
option(SLIPNAV_BUILD_VALIDATION "Build the MuJoCo validation of the slip core" ON)
if(SLIPNAV_BUILD_VALIDATION)
  add_subdirectory(bench/validation)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
  add_subdirectory(fuzz)  # each fuzz target replays its seed corpus
endif()
if(SLIPNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- package export: find_package(slipnav) -------------------------------------------------
set(SLIPNAV_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/slipnav")
install(EXPORT slipnavTargets NAMESPACE slipnav:: DESTINATION "${SLIPNAV_CMAKE_DIR}")
configure_package_config_file(cmake/slipnavConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/slipnavConfig.cmake"
  INSTALL_DESTINATION "${SLIPNAV_CMAKE_DIR}")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/slipnavConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/slipnavConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/slipnavConfigVersion.cmake"
        DESTINATION "${SLIPNAV_CMAKE_DIR}")
install(DIRECTORY data/robots DESTINATION "${CMAKE_INSTALL_DATADIR}/slipnav")
install(DIRECTORY maps/data/scenes DESTINATION "${CMAKE_INSTALL_DATADIR}/slipnav")
