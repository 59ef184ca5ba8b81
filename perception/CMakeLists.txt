# slipnav::perception — recorded clouds to the terrain map. The ROS bag libraries live here and only
# here, behind private links: the public headers include Eigen, std and slipnav only. PCL is not
# linked: it would load VTK (some 70 shared libraries, 0.15 s) into every process that reads a
# cloud; it is the reference chain of the benchmark and the other side of the format checks.

# Debian's rosbag_storage (ROS 1) without a ROS installation: its catkin config does not give
# usable targets, so the libraries and include folders are found one by one.
set(_slipnav_ros_libs rosbag_storage roscpp_serialization rostime cpp_common console_bridge class_loader
    ament_index_cpp rcutils roslz4 bz2 tf2)
set(_slipnav_ros_paths)
foreach(lib IN LISTS _slipnav_ros_libs)
  find_library(SLIPNAV_ROS_${lib} NAMES ${lib} REQUIRED)
  list(APPEND _slipnav_ros_paths ${SLIPNAV_ROS_${lib}})
endforeach()
find_path(SLIPNAV_ROSBAG_INCLUDE rosbag/bag.h REQUIRED)
find_path(SLIPNAV_SENSOR_MSGS_INCLUDE sensor_msgs/PointCloud2.h REQUIRED)
add_library(slipnav_rosbag INTERFACE)
target_include_directories(slipnav_rosbag SYSTEM INTERFACE ${SLIPNAV_ROSBAG_INCLUDE} ${SLIPNAV_SENSOR_MSGS_INCLUDE}
  /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils /usr/include/rcutils
  /usr/include/ament_index_cpp)
target_link_libraries(slipnav_rosbag INTERFACE ${_slipnav_ros_paths})

find_package(Boost REQUIRED COMPONENTS filesystem)
# ROS 2 bags: MCAP chunks compressed with lz4 (frame format) or zstd.
find_library(SLIPNAV_LZ4 NAMES lz4 REQUIRED)
find_library(SLIPNAV_ZSTD NAMES zstd REQUIRED)
# ROS 2 bags in sqlite3 storage.
find_package(SQLite3 REQUIRED)
# binary_compressed PCD output (the reader decodes LZF itself, checking every bound).
find_package(liblzf REQUIRED)
add_library(slipnav_perception SHARED
  src/point_fields.cc src/read_cloud.cc src/read_text.cc src/read_pcd.cc src/read_ply.cc src/write_cloud.cc src/bag.cc src/bag_tf.cc src/read_mcap.cc
  src/read_sqlite.cc src/cdr.cc src/ros2_bag.cc
  src/point_cloud2.cc src/config.cc src/level.cc src/big_vector.cc src/voxel_grid.cc src/regions.cc src/scan_gaps.cc src/boundary.cc src/edges.cc src/pipeline.cc)
add_library(slipnav::perception ALIAS slipnav_perception)
set_target_properties(slipnav_perception PROPERTIES EXPORT_NAME perception POSITION_INDEPENDENT_CODE ON)
target_include_directories(slipnav_perception PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slipnav_perception
  PUBLIC slipnav::maps slipnav::common
  PRIVATE slipnav::slip yaml-cpp Boost::filesystem ${SLIPNAV_LZ4} ${SLIPNAV_ZSTD} SQLite::SQLite3 liblzf::liblzf $<BUILD_INTERFACE:slipnav_rosbag> $<BUILD_INTERFACE:slipnav_warnings>)

# The ROS 1 message headers use std::allocator<void>::rebind, removed in C++20: these files are C++17.
set_source_files_properties(src/bag.cc src/bag_tf.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")

install(TARGETS slipnav_perception EXPORT slipnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# PCL for the benchmark's reference chain and the format checks of the tests.
if(NOT SLIPNAV_FUZZ AND (BUILD_TESTING OR SLIPNAV_BUILD_BENCHMARKS))
  set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)  # Debian's PCL config fails on VTK's MPI::MPI_C otherwise
  find_package(PCL 1.13 REQUIRED COMPONENTS common io features filters search segmentation)
  add_library(slipnav_pcl INTERFACE)
  target_include_directories(slipnav_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
  target_link_libraries(slipnav_pcl INTERFACE ${PCL_LIBRARIES})
  target_compile_definitions(slipnav_pcl INTERFACE ${PCL_DEFINITIONS})
endif()

if(SLIPNAV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  find_package(OpenMP REQUIRED)  # NormalEstimationOMP of the reference chain
  add_executable(perception_bench bench/perception_bench.cc)
  target_link_libraries(perception_bench PRIVATE slipnav::perception slipnav::maps_io slipnav::maps_sim benchmark::benchmark
                        slipnav_pcl OpenMP::OpenMP_CXX $<BUILD_INTERFACE:slipnav_warnings>)
  get_filename_component(_slipnav_realdata "${PROJECT_SOURCE_DIR}/../shared/realdata" ABSOLUTE)
  target_compile_definitions(perception_bench PRIVATE SLIPNAV_DEFAULT_REALDATA_DIR="${_slipnav_realdata}")
endif()
