# Installs the built project into a fresh prefix, then configures, builds and runs a consumer that
# uses find_package(slipnav). Arguments: -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= -DGENERATOR=
# -DCONSUMER_FLAGS= (compile and link flags of the consumer: the sanitizer flags in a sanitizer build)
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
if(NOT EXISTS "${prefix}/lib/cmake/slipnav/slipnavConfigVersion.cmake")
  message(FATAL_ERROR "no version file installed")
endif()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/cmake_export/consumer" -B "${WORK_DIR}/build" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/consumer")
run("${WORK_DIR}/build/planner_consumer")
# The version file refuses an incompatible request.
file(WRITE "${WORK_DIR}/v/CMakeLists.txt"
     "cmake_minimum_required(VERSION 3.25)\nproject(v NONE)\nfind_package(slipnav 9.0 QUIET)\n"
     "if(slipnav_FOUND)\n  message(FATAL_ERROR \"slipnav 9.0 should not be found\")\nendif()\n")
run(${CMAKE_COMMAND} -S "${WORK_DIR}/v" -B "${WORK_DIR}/v/build" "-DCMAKE_PREFIX_PATH=${prefix}")
