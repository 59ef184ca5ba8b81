# Fuzz targets of every reader (docs/bad-inputs.md). Two ways to build them:
#  - SLIPNAV_FUZZ=ON (the `fuzz` preset, clang): libFuzzer binaries, instrumented together with the
#    libraries they read through, under ASan + UBSan; a short run of each from its seed corpus is a
#    test, and scripts/fuzz.sh runs each for 10^6 executions.
#  - any other build (GCC): each target is linked with replay_main.cc and replays its seed corpus
#    (fuzz/corpus/NAME, in the repository) as a regression test.
set(SLIPNAV_FUZZ_RUNS 3000 CACHE STRING "Executions of each fuzz target in its short test run")

function(slipnav_fuzz_target name source)
  cmake_parse_arguments(ARG "" "RUNS" "LIBS;DEFINES" ${ARGN})
  if(NOT ARG_RUNS)
    set(ARG_RUNS ${SLIPNAV_FUZZ_RUNS})
  endif()
  set(target fuzz_${name})
  if(SLIPNAV_FUZZ)
    add_executable(${target} targets/${source})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} targets/${source} replay_main.cc)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} $<BUILD_INTERFACE:slipnav_warnings>)
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(SLIPNAV_FUZZ)
    # New inputs go to a corpus in the build folder; the seeds in the repository are read only.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME fuzz.${name}.short
             COMMAND ${target} -runs=${ARG_RUNS} -seed=1 -timeout=10 -rss_limit_mb=2048 -max_len=65536
                     -print_final_stats=1 ${work} ${seeds})
    set_tests_properties(fuzz.${name}.short PROPERTIES TIMEOUT 600 LABELS fuzz)
  else()
    add_test(NAME fuzz.${name}.seeds COMMAND ${target} ${seeds})
    set_tests_properties(fuzz.${name}.seeds PROPERTIES LABELS fuzz)
  endif()
endfunction()

foreach(format pcd ply text bag mcap sqlite3)
  slipnav_fuzz_target(${format} cloud_fuzz.cc LIBS slipnav::perception DEFINES SLIPNAV_FUZZ_FORMAT="${format}")
endforeach()
slipnav_fuzz_target(perception_yaml perception_yaml_fuzz.cc LIBS slipnav::perception)
# The CDR decoders of ROS 2 messages, on the message bytes themselves (internal: perception/src).
slipnav_fuzz_target(cdr cdr_fuzz.cc LIBS slipnav::perception)
target_include_directories(fuzz_cdr PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
# The whole pipeline on every input: far slower than a reader, so fewer runs in its short test.
slipnav_fuzz_target(segment segment_fuzz.cc LIBS slipnav::perception RUNS 600)
slipnav_fuzz_target(terrain_json terrain_json_fuzz.cc LIBS slipnav::maps_io)
slipnav_fuzz_target(friction_labels friction_labels_fuzz.cc LIBS slipnav::maps_io)
slipnav_fuzz_target(octomap_bt octomap_bt_fuzz.cc LIBS slipnav::maps_io)
slipnav_fuzz_target(robot_yaml robot_yaml_fuzz.cc LIBS slipnav::slip_io)
slipnav_fuzz_target(score_json score_json_fuzz.cc LIBS slipnav::slip_io nlohmann_json::nlohmann_json)
slipnav_fuzz_target(contact_json contact_json_fuzz.cc LIBS slipnav::slip_io)
