find_package(benchmark REQUIRED)
add_executable(slip_bench slip_bench.cc)
target_link_libraries(slip_bench PRIVATE slipnav::slip slipnav::slip_io benchmark::benchmark
                                         $<BUILD_INTERFACE:slipnav_warnings>)

add_executable(planner_bench planner_bench.cc)
target_link_libraries(planner_bench PRIVATE slipnav::traversability slipnav::maps_sim benchmark::benchmark $<BUILD_INTERFACE:slipnav_warnings>)
