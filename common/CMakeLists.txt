# slipnav::common — what every module shares, header only: the error convention, file reading and
# the threads of ParallelFor.
find_package(Threads REQUIRED)
add_library(slipnav_common INTERFACE)
add_library(slipnav::common ALIAS slipnav_common)
set_target_properties(slipnav_common PROPERTIES EXPORT_NAME common)
target_compile_features(slipnav_common INTERFACE cxx_std_17)
target_link_libraries(slipnav_common INTERFACE Threads::Threads)
target_include_directories(slipnav_common INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS slipnav_common EXPORT slipnavTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
