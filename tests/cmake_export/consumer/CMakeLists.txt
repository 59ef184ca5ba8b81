# A downstream project: finds the installed slipnav and links its targets.
cmake_minimum_required(VERSION 3.25)
project(slipnav_consumer LANGUAGES CXX)
find_package(slipnav 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE slipnav::slip slipnav::slip_io slipnav::maps slipnav::maps_io slipnav::maps_sim)
# The integration example: perception, traversability and the planner from the installed package.
add_executable(planner_consumer planner_example.cc)
target_link_libraries(planner_consumer PRIVATE slipnav::perception slipnav::maps_sim slipnav::planner)
