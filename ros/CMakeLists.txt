# slipnav_ros — the ROS 1 node (Debian's roscpp, message packages and tf2, plain CMake: no catkin).
# Optional: built whenever ROS 1 is found; scripts/install-deps.sh installs it.
set(_slipnav_roscpp_libs roscpp rosconsole roscpp_serialization rostime cpp_common xmlrpcpp tf2_ros tf2)
set(_slipnav_roscpp_found TRUE)
set(_slipnav_roscpp_paths)
foreach(lib IN LISTS _slipnav_roscpp_libs)
  find_library(SLIPNAV_ROSCPP_${lib} NAMES ${lib})
  if(NOT SLIPNAV_ROSCPP_${lib})
    set(_slipnav_roscpp_found FALSE)
  endif()
  list(APPEND _slipnav_roscpp_paths ${SLIPNAV_ROSCPP_${lib}})
endforeach()
find_path(SLIPNAV_ROSCPP_INCLUDE ros/ros.h)
find_path(SLIPNAV_TF2_ROS_INCLUDE tf2_ros/buffer.h)
find_path(SLIPNAV_NAV_MSGS_INCLUDE nav_msgs/GetPlan.h)
find_path(SLIPNAV_VIS_MSGS_INCLUDE visualization_msgs/MarkerArray.h)
find_program(SLIPNAV_ROSMASTER rosmaster)
set(SLIPNAV_ROSMASTER "${SLIPNAV_ROSMASTER}" PARENT_SCOPE)
if(NOT _slipnav_roscpp_found OR NOT SLIPNAV_ROSCPP_INCLUDE OR NOT SLIPNAV_TF2_ROS_INCLUDE OR NOT SLIPNAV_NAV_MSGS_INCLUDE
   OR NOT SLIPNAV_VIS_MSGS_INCLUDE)
  message(STATUS "slipnav: ROS 1 (roscpp, tf2_ros, nav_msgs, visualization_msgs) not found: slipnav_ros is not built")
  set(SLIPNAV_HAVE_ROS FALSE PARENT_SCOPE)
  return()
endif()
set(SLIPNAV_HAVE_ROS TRUE PARENT_SCOPE)
find_package(Boost REQUIRED COMPONENTS thread system)

add_library(slipnav_roscpp INTERFACE)
target_include_directories(slipnav_roscpp SYSTEM INTERFACE ${SLIPNAV_ROSCPP_INCLUDE} ${SLIPNAV_TF2_ROS_INCLUDE})
target_link_libraries(slipnav_roscpp INTERFACE ${_slipnav_roscpp_paths} Boost::thread Boost::system)

add_library(slipnav_ros_node STATIC src/conversions.cc src/node.cc)
target_include_directories(slipnav_ros_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(slipnav_ros_node PUBLIC slipnav_roscpp slipnav::perception slipnav::maps_io slipnav::planner
                                              slipnav::slip_io PRIVATE $<BUILD_INTERFACE:slipnav_warnings>)
# The ROS 1 message headers use std::allocator<void>::rebind, removed in C++20: the files that
# include them are C++17 (slipnav's public headers are C++17 too).
set_source_files_properties(src/conversions.cc src/node.cc src/main.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")
add_executable(slipnav_ros src/main.cc)
target_link_libraries(slipnav_ros PRIVATE slipnav_ros_node $<BUILD_INTERFACE:slipnav_warnings>)
set_target_properties(slipnav_ros PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
install(TARGETS slipnav_ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# A ROS package folder (package.xml, the launch file, the RViz config and the node) in the build
# tree, so that `ROS_PACKAGE_PATH=build/<preset>/ros_package roslaunch slipnav slipnav.launch` works
# without catkin. The launch file and the RViz config are installed under share/slipnav/ros_package.
set(SLIPNAV_ROS_PACKAGE_DIR ${PROJECT_BINARY_DIR}/ros_package/slipnav)
set(SLIPNAV_ROS_PACKAGE_DIR ${SLIPNAV_ROS_PACKAGE_DIR} PARENT_SCOPE)
foreach(f package.xml launch/slipnav.launch rviz/slipnav.rviz)
  configure_file(${f} ${SLIPNAV_ROS_PACKAGE_DIR}/${f} COPYONLY)
endforeach()
add_custom_command(TARGET slipnav_ros POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:slipnav_ros> ${SLIPNAV_ROS_PACKAGE_DIR}/slipnav_ros)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/slipnav/ros_package/slipnav)
install(DIRECTORY launch rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/slipnav/ros_package/slipnav)
