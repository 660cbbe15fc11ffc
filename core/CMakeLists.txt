# repmon::core: what every module shares, header-only: the error family (repmon/error.hpp).
add_library(repmon_core INTERFACE)
add_library(repmon::core ALIAS repmon_core)
set_target_properties(repmon_core PROPERTIES EXPORT_NAME core)
target_include_directories(repmon_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS repmon_core EXPORT repmonTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
