# slipnav::slip_io — file formats of the slip core: the JSON score interface (docs/slip-model.md §13) and robot YAML.
add_library(slipnav_slip_io src/score_json.cc src/score_help.cc src/robot_yaml.cc src/contact_json.cc)
add_library(slipnav::slip_io ALIAS slipnav_slip_io)
set_target_properties(slipnav_slip_io PROPERTIES EXPORT_NAME slip_io POSITION_INDEPENDENT_CODE ON)
target_include_directories(slipnav_slip_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Public headers include only slip/ and std: nlohmann-json and yaml-cpp stay private.
target_link_libraries(slipnav_slip_io PUBLIC slipnav::slip
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp $<BUILD_INTERFACE:slipnav_warnings>)
install(TARGETS slipnav_slip_io EXPORT slipnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
