add_library(repmon_monitor
  src/grid.cpp
  src/bandwidth.cpp
  src/density.cpp
  src/distance.cpp
  src/indicators.cpp
  src/cusum.cpp
  src/weighting.cpp
  src/discriminant.cpp
  src/sech_tanh_fit.cpp
  src/detection.cpp
  src/shared_grid.cpp)
add_library(repmon::monitor ALIAS repmon_monitor)
set_target_properties(repmon_monitor PROPERTIES EXPORT_NAME monitor OUTPUT_NAME repmon_monitor)
target_include_directories(repmon_monitor PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(repmon_monitor PUBLIC Eigen3::Eigen PRIVATE Ceres::ceres)
repmon_set_warnings(repmon_monitor)
install(TARGETS repmon_monitor EXPORT repmonTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
