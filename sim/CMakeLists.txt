add_library(repmon_sim
  src/friction.cpp
  src/model.cpp
  src/arm_dynamics.cpp
  src/plant.cpp
  src/random.cpp
  src/task.cpp
  src/controller.cpp
  src/disturbances.cpp
  src/cvode_integrator.cpp
  src/simulator.cpp)
add_library(repmon::sim ALIAS repmon_sim)
set_target_properties(repmon_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME repmon_sim)
target_include_directories(repmon_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(repmon_sim PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
repmon_set_warnings(repmon_sim)
install(TARGETS repmon_sim EXPORT repmonTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
