find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(slip_tests
  slip/conventions_test.cc
  slip/single_plane_test.cc
  slip/two_surface_test.cc
  slip/two_wheel_test.cc
  slip/status_test.cc
  slip/score_json_test.cc
  slip/random_sweep_test.cc
  slip/robot_yaml_test.cc
  slip/mechanics_test.cc
  slip/contact_margin_test.cc
  slip/tip_over_test.cc
  slip/wheel_loads_test.cc)
target_link_libraries(slip_tests PRIVATE slipnav::slip slipnav::slip_io nlohmann_json::nlohmann_json
                                         GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
target_compile_definitions(slip_tests PRIVATE SLIPNAV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                              SLIPNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(slip_tests DISCOVERY_TIMEOUT 60)

# The mechanics model's optimum against an independent second-order-cone solver (CVXOPT, Debian's
# python3-cvxopt, run by Debian's own python3).
add_executable(mechanics_export slip/mechanics_export.cc)
target_link_libraries(mechanics_export PRIVATE slipnav::slip slipnav::slip_io $<BUILD_INTERFACE:slipnav_warnings>)
find_program(SLIPNAV_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME slip.mechanics_vs_cvxopt
         COMMAND sh -c "$<TARGET_FILE:mechanics_export> 120 7 > mechanics_cases.json && ${SLIPNAV_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/slip/mechanics_reference.py mechanics_cases.json")
set_tests_properties(slip.mechanics_vs_cvxopt PROPERTIES TIMEOUT 300)
# The general contact-set margin against CVXOPT, on random contact sets (1 to 6 contacts).
add_executable(contact_margin_export slip/contact_margin_export.cc)
target_link_libraries(contact_margin_export PRIVATE slipnav::slip $<BUILD_INTERFACE:slipnav_warnings>)
add_test(NAME slip.contact_margin_vs_cvxopt
         COMMAND sh -c "$<TARGET_FILE:contact_margin_export> 150 3 > contact_margin_cases.json && ${SLIPNAV_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/slip/contact_margin_reference.py contact_margin_cases.json")
set_tests_properties(slip.contact_margin_vs_cvxopt PROPERTIES TIMEOUT 600)

add_executable(common_tests common/parallel_test.cc)
target_link_libraries(common_tests PRIVATE slipnav::common GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
gtest_discover_tests(common_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(maps_tests maps/terrain_map_test.cc maps/occupancy_bt_test.cc)
target_link_libraries(maps_tests PRIVATE slipnav::maps slipnav::maps_io slipnav::maps_sim nlohmann_json::nlohmann_json
                                         octomap GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
gtest_discover_tests(maps_tests DISCOVERY_TIMEOUT 60)

# No OMPL here: traversability links slip, maps and FCL only.
add_executable(traversability_tests traversability/surface_attitude_test.cc traversability/pose_evaluator_test.cc
                                    traversability/collision_test.cc traversability/costmap_test.cc)
target_link_libraries(traversability_tests PRIVATE slipnav::traversability slipnav::maps_sim yaml-cpp GTest::gtest_main
                                                   $<BUILD_INTERFACE:slipnav_warnings>)
gtest_discover_tests(traversability_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_executable(planner_tests planner/ompl_adapters_test.cc planner/planner_test.cc planner/plan_collision_test.cc)
target_link_libraries(planner_tests PRIVATE slipnav::planner slipnav::maps_sim slipnav::perception GTest::gtest_main
                                            $<BUILD_INTERFACE:slipnav_warnings>)
target_compile_definitions(planner_tests PRIVATE SLIPNAV_SCENE_DIR="${PROJECT_SOURCE_DIR}/maps/data/scenes")
gtest_discover_tests(planner_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The MuJoCo validation harness on a reduced run (the single-surface oracle).
if(SLIPNAV_BUILD_VALIDATION)
  add_executable(validation_tests validation/oracle_test.cc)
  target_link_libraries(validation_tests PRIVATE slipnav_validation GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
  gtest_discover_tests(validation_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

# Command-line tests (bash): default job, score, one test per kind of bad input.
if(SLIPNAV_BUILD_APPS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SLIPNAV_TEST_CAIRO REQUIRED IMPORTED_TARGET cairo)
  add_executable(render_tests apps/render_test.cc)
  target_link_libraries(render_tests PRIVATE slipnav_render slipnav::maps_sim PkgConfig::SLIPNAV_TEST_CAIRO GTest::gtest_main
                                             $<BUILD_INTERFACE:slipnav_warnings>)
  gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)
  add_test(NAME cli.slipnav
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_test.sh $<TARGET_FILE:slipnav>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/data/robots)
  add_test(NAME cli.perception
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/perception_cli_test.sh $<TARGET_FILE:slipnav>
                   ${PROJECT_SOURCE_DIR}/maps/data/scenes)
  set_tests_properties(cli.perception PROPERTIES TIMEOUT 300)
  # OMPL benchmark logs read back by OMPL's own reader (ompl-demos).
  find_program(OMPL_BENCHMARK_STATISTICS ompl_benchmark_statistics REQUIRED)
  add_test(NAME cli.benchmark_log
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/benchmark_log_test.sh $<TARGET_FILE:slipnav>
                   ${OMPL_BENCHMARK_STATISTICS})
  set_tests_properties(cli.benchmark_log PROPERTIES TIMEOUT 300)
endif()

# find_package(slipnav) from an install prefix, with a tiny consumer.
add_test(NAME cmake_export.find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cmake_export -DGENERATOR=${CMAKE_GENERATOR}
                 "-DCONSUMER_FLAGS=$<$<BOOL:${SLIPNAV_SANITIZE}>:-fsanitize=address,undefined>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.cmake)
set_tests_properties(cmake_export.find_package PROPERTIES TIMEOUT 300)
# Each module's public headers include only what its place in the dependency graph allows.
function(slipnav_header_check name dirs allowed)
  add_test(NAME cmake_export.${name}_headers
           COMMAND ${CMAKE_COMMAND} "-DINCLUDE_DIRS=${dirs}" "-DALLOWED=${allowed}" ${ARGN}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/check_includes.cmake)
endfunction()
set(src ${PROJECT_SOURCE_DIR})
slipnav_header_check(slip "${src}/common/include|${src}/slip/include|${src}/slip/io/include" "^slipnav/(common|slip)/.*$")
slipnav_header_check(maps "${src}/maps/include|${src}/maps/io/include" "^slipnav/(common/.*|maps/(io/)?[^/]+)$")
slipnav_header_check(maps_sim "${src}/maps/sim/include" "^slipnav/(common|slip|maps)/.*$")
slipnav_header_check(perception "${src}/perception/include" "^slipnav/(common/.*|maps/[^/]+|perception/[^/]+)$")
slipnav_header_check(traversability "${src}/traversability/include" "^slipnav/(common/.*|slip/.*|maps/[^/]+|traversability/.*)$")
slipnav_header_check(planner "${src}/planner/include" "^slipnav/(common/.*|slip/.*|maps/[^/]+|traversability/.*|planner/.*)$" -DALLOW_OMPL=ON)

add_executable(perception_tests perception/accuracy_test.cc perception/readers_test.cc perception/segmenter_test.cc)
target_link_libraries(perception_tests PRIVATE slipnav::perception slipnav::maps_io slipnav::maps_sim GTest::gtest_main
                                               $<BUILD_INTERFACE:slipnav_warnings>)
target_compile_definitions(perception_tests PRIVATE SLIPNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(perception_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The pipeline's own voxel grid, boundaries and edge snapping, from its private headers.
add_executable(voxel_grid_tests perception/voxel_grid_test.cc perception/boundaries_test.cc perception/scan_gaps_test.cc
  perception/level_test.cc)
target_include_directories(voxel_grid_tests PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
target_link_libraries(voxel_grid_tests PRIVATE slipnav::perception GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
gtest_discover_tests(voxel_grid_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The formats against PCL's own readers and writers.
add_executable(pcl_format_tests perception/pcl_format_test.cc)
target_link_libraries(pcl_format_tests PRIVATE slipnav::perception slipnav_pcl GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
gtest_discover_tests(pcl_format_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# Writes its bag with rosbag and the ROS message types (C++17, as the ROS 1 headers need).
add_executable(bag_tf_tests perception/bag_tf_test.cc)
target_link_libraries(bag_tf_tests PRIVATE slipnav::perception slipnav::maps_sim slipnav_rosbag GTest::gtest_main
                                           $<BUILD_INTERFACE:slipnav_warnings>)
set_source_files_properties(perception/bag_tf_test.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")
gtest_discover_tests(bag_tf_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Real recorded clouds from ../shared/realdata: registered only where that folder exists, so that a
# user's clone without it still passes.
get_filename_component(SLIPNAV_REALDATA_DIR "${PROJECT_SOURCE_DIR}/../shared/realdata" ABSOLUTE)
if(EXISTS "${SLIPNAV_REALDATA_DIR}/drc_tilted_steps")
  add_executable(realdata_tests perception/realdata_test.cc)
  target_link_libraries(realdata_tests PRIVATE slipnav::perception slipnav::maps_io slipnav::slip GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
  target_compile_definitions(realdata_tests PRIVATE SLIPNAV_REALDATA_DIR="${SLIPNAV_REALDATA_DIR}")
  gtest_discover_tests(realdata_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  if(SLIPNAV_BUILD_APPS)
    add_test(NAME cli.plan_on_a_real_scan
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/real_scan_plan_test.sh $<TARGET_FILE:slipnav>
                     ${SLIPNAV_REALDATA_DIR}/ouster128_campus_road/000002.pcd)
    set_tests_properties(cli.plan_on_a_real_scan PROPERTIES TIMEOUT 300)
    add_test(NAME cli.segment_table_of_a_real_scan
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/real_scan_table_test.sh $<TARGET_FILE:slipnav>
                     ${SLIPNAV_REALDATA_DIR}/ouster128_campus_road/000002.pcd)
    set_tests_properties(cli.segment_table_of_a_real_scan PROPERTIES TIMEOUT 300)
  endif()
endif()

# The ROS node against a real rosmaster on a free port (run_node_test.sh starts and stops both).
if(SLIPNAV_HAVE_ROS AND SLIPNAV_ROSMASTER AND SLIPNAV_BUILD_APPS)
  add_executable(ros_node_test ros/node_test.cc)
  set_source_files_properties(ros/node_test.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")
  target_link_libraries(ros_node_test PRIVATE slipnav_roscpp slipnav_rosbag slipnav::perception slipnav::traversability
                                              GTest::gtest $<BUILD_INTERFACE:slipnav_warnings>)
  target_compile_definitions(ros_node_test PRIVATE SLIPNAV_SCENE_DIR="${PROJECT_SOURCE_DIR}/maps/data/scenes"
                                                   SLIPNAV_CLI="$<TARGET_FILE:slipnav>")
  add_test(NAME ros.costmap_and_make_plan
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/run_node_test.sh $<TARGET_FILE:slipnav_ros>
                   $<TARGET_FILE:ros_node_test> "NodeTest.CostmapMatchesDirectEvaluationsAndMakePlanAvoidsTheSteepRamp")
  add_test(NAME ros.bad_messages
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/run_node_test.sh $<TARGET_FILE:slipnav_ros>
                   $<TARGET_FILE:ros_node_test> "NodeTest.BadMessagesAreDroppedAndTheNextGoodCloudIsProcessed"
                   _max_points:=200000)
  add_test(NAME ros.bag_gives_the_cli_costmap
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/run_node_test.sh $<TARGET_FILE:slipnav_ros>
                   $<TARGET_FILE:ros_node_test> "NodeTest.BagPlayedIntoTheNodeGivesTheCostmapOfTheCommandLine")
  add_test(NAME ros.rolling_window
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/run_node_test.sh $<TARGET_FILE:slipnav_ros>
                   $<TARGET_FILE:ros_node_test> "NodeTest.RollingWindowAroundTheRobot" _window_m:=4.0)
  add_test(NAME ros.map_file
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/run_node_test.sh $<TARGET_FILE:slipnav_ros>
                   $<TARGET_FILE:ros_node_test> "NodeTest.CostmapFromTheCloudFileAtStart"
                   _map_file:=${PROJECT_SOURCE_DIR}/maps/data/scenes/two-ramp.truth.json)
  set_tests_properties(ros.map_file PROPERTIES TIMEOUT 400)
  find_program(SLIPNAV_ROSLAUNCH roslaunch)
  if(SLIPNAV_ROSLAUNCH)
    add_test(NAME ros.launch_file
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/launch_test.sh ${PROJECT_BINARY_DIR}/ros_package
                     $<TARGET_FILE:ros_node_test> ${PROJECT_SOURCE_DIR}/maps/data/scenes/two-ramp.pcd)
    set_tests_properties(ros.launch_file PROPERTIES TIMEOUT 400)
  endif()
  add_test(NAME ros.bad_parameters COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/bad_param_test.sh $<TARGET_FILE:slipnav_ros>)
  set_tests_properties(ros.costmap_and_make_plan ros.bad_messages ros.bag_gives_the_cli_costmap ros.rolling_window
                       ros.bad_parameters
                       PROPERTIES TIMEOUT 400)
endif()

# The Python package (pytest, Debian's python3): against closed forms, the C++ results and the
# CLI's files; Dask on a LocalCluster and on a real dask-scheduler with two dask-worker processes.
if(SLIPNAV_BUILD_PYTHON AND SLIPNAV_BUILD_APPS)
  set(_slipnav_pytest_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/python"
                          "SLIPNAV_CLI=$<TARGET_FILE:slipnav>" "OMP_NUM_THREADS=1")
  foreach(t slip maps_perception traversability_planner distributed single_scans rough_ground cloud_frames ros2_bags)
    add_test(NAME python.${t}
             COMMAND ${SLIPNAV_DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${t}.py)
    set_tests_properties(python.${t} PROPERTIES ENVIRONMENT "${_slipnav_pytest_env}" TIMEOUT 600)
  endforeach()
  # Coverage of the real single scans, only where ../shared/realdata is (a user's clone passes without).
  if(EXISTS "${SLIPNAV_REALDATA_DIR}")
    add_test(NAME python.realdata_coverage
             COMMAND ${SLIPNAV_DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_realdata_coverage.py)
    set_tests_properties(python.realdata_coverage PROPERTIES
                         ENVIRONMENT "${_slipnav_pytest_env};SLIPNAV_REALDATA=${SLIPNAV_REALDATA_DIR}" TIMEOUT 600)
    # The ROS 2 bags ROS 2's own tools wrote.
    add_test(NAME python.ros2_realdata
             COMMAND ${SLIPNAV_DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_ros2_realdata.py)
    set_tests_properties(python.ros2_realdata PROPERTIES
                         ENVIRONMENT "${_slipnav_pytest_env};SLIPNAV_REALDATA=${SLIPNAV_REALDATA_DIR}" TIMEOUT 600)
  endif()
  # The example of docs/python.md, as a reader runs it.
  add_test(NAME python.example COMMAND ${SLIPNAV_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/docs/python_example.py)
  set_tests_properties(python.example PROPERTIES ENVIRONMENT "${_slipnav_pytest_env}" TIMEOUT 300
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # `cmake --install` into a fresh prefix, then `import slipnav` from there (no build tree on the path).
  add_test(NAME python.installed
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/installed_test.sh ${PROJECT_BINARY_DIR}
                   ${SLIPNAV_DEBIAN_PYTHON})
  set_tests_properties(python.installed PROPERTIES TIMEOUT 300)
endif()
