add_library(repmon_experiments
  src/csv.cpp
  src/commands/density_command.cpp
  src/commands/distance_command.cpp
  src/commands/cusum_command.cpp
  src/commands/monitor_command.cpp)
add_library(repmon::experiments ALIAS repmon_experiments)
set_target_properties(repmon_experiments PROPERTIES EXPORT_NAME experiments
                                                    OUTPUT_NAME repmon_experiments)
target_include_directories(repmon_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(repmon_experiments PUBLIC repmon::monitor repmon::sim Eigen3::Eigen
                      nlohmann_json::nlohmann_json Threads::Threads)
repmon_set_warnings(repmon_experiments)

add_executable(repmon app/main.cpp)
target_compile_definitions(repmon PRIVATE REPMON_VERSION="${PROJECT_VERSION}")
target_link_libraries(repmon PRIVATE repmon::experiments CLI11::CLI11)
repmon_set_warnings(repmon)

install(TARGETS repmon_experiments repmon EXPORT repmonTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
