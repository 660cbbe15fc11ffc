repmon_add_module(experiments
  SOURCES
    src/csv.cpp
    src/row_filter.cpp
    src/compressed_input.cpp
    src/table_input.cpp
    src/table_blocks.cpp
    src/npy_table.cpp
    src/hdf5_table.cpp
    src/mat_table.cpp
    src/mat_layout.cpp
    src/isolated_read.cpp
    src/file_io.cpp
    src/commands/data_command_io.cpp
    src/commands/density_command.cpp
    src/commands/distance_command.cpp
    src/commands/cusum_command.cpp
    src/commands/score_command.cpp
    src/commands/monitor_command.cpp
    src/commands/monitor_blocks.cpp
    src/commands/monitor_log.cpp
    src/commands/monitor_state.cpp
    src/execution_rows.cpp
    src/label_set.cpp
    src/commands/weights_command.cpp
    src/commands/simulate_command.cpp
    src/commands/simulate_output.cpp
    src/commands/executions_csv.cpp
    src/commands/friction_command.cpp
    src/commands/run_command.cpp
    src/commands/sweep_run.cpp
    src/commands/mpi_cases.cpp
    src/studies/study_support.cpp
    src/studies/detection_sweep.cpp
    src/studies/weights.cpp
    src/studies/wear_test.cpp
    src/studies/mixed_tasks.cpp
    src/studies/multivariate.cpp
    src/studies/benchmark.cpp
    src/studies/alarms.cpp
    src/studies/alarms_monitors.cpp
    src/studies/alarms_outcomes.cpp
    src/studies/in_control.cpp
    src/studies/in_control_windows.cpp
    src/studies/registry.cpp
    src/json_config.cpp
    src/json_locate.cpp
    src/huge_pages.cpp
    src/sim_config.cpp
    src/parallel.cpp
    src/progress.cpp
    src/output_dir.cpp
    src/interrupt.cpp
    src/sweep.cpp
    src/case_journal.cpp
    src/case_record.cpp
    src/config_fields.cpp
    src/study_config.cpp
    src/config_docs.cpp
    src/weights_fit.cpp
  PUBLIC_LIBS repmon::monitor repmon::sim Eigen3::Eigen nlohmann_json::nlohmann_json
              Threads::Threads)

target_compile_definitions(repmon_experiments PRIVATE REPMON_VERSION_STRING="${PROJECT_VERSION}")
# gzip and zstd logs are decompressed as they are read (compressed_input.cpp).
target_link_libraries(repmon_experiments PRIVATE ZLIB::ZLIB PkgConfig::zstd)
if(isal_FOUND)
  set_property(SOURCE src/compressed_input.cpp APPEND PROPERTY COMPILE_DEFINITIONS REPMON_HAVE_ISAL)
  target_link_libraries(repmon_experiments PRIVATE PkgConfig::isal)
endif()
# HDF5 tables and MATLAB files, each only where its library was found (table_input.hpp).
if(hdf5_FOUND)
  set_property(SOURCE src/hdf5_table.cpp APPEND PROPERTY COMPILE_DEFINITIONS REPMON_HAVE_HDF5)
  target_link_libraries(repmon_experiments PRIVATE PkgConfig::hdf5)
endif()
if(matio_FOUND)
  set_property(SOURCE src/mat_table.cpp APPEND PROPERTY COMPILE_DEFINITIONS REPMON_HAVE_MATIO)
  target_link_libraries(repmon_experiments PRIVATE PkgConfig::matio)
endif()

if(REPMON_WITH_MPI)
  # Only mpi_cases.cpp sees MPI. Every other source then compiles with the same command line as
  # in a build without MPI, so that the CI's MPI build finds them in ccache without preprocessing
  # them (linking MPI::MPI_CXX would put its include folders on every source of the library).
  # MPI's headers as system headers, as its imported target has them: they do not pass our warnings.
  set(mpi_options ${MPI_CXX_COMPILE_OPTIONS})
  foreach(folder IN LISTS MPI_CXX_INCLUDE_DIRS)
    list(APPEND mpi_options "-isystem${folder}")
  endforeach()
  set_source_files_properties(src/commands/mpi_cases.cpp PROPERTIES
    COMPILE_DEFINITIONS "REPMON_HAVE_MPI"
    COMPILE_OPTIONS "${mpi_options}")
  if(MPI_CXX_COMPILE_DEFINITIONS)
    set_property(SOURCE src/commands/mpi_cases.cpp APPEND PROPERTY
                 COMPILE_DEFINITIONS ${MPI_CXX_COMPILE_DEFINITIONS})
  endif()
  target_link_libraries(repmon_experiments PRIVATE ${MPI_CXX_LIBRARIES})
  if(MPI_CXX_LINK_FLAGS)
    target_link_options(repmon_experiments INTERFACE ${MPI_CXX_LINK_FLAGS})
  endif()
endif()

add_executable(repmon app/main.cpp app/figures.cpp)
target_compile_definitions(repmon PRIVATE REPMON_VERSION="${PROJECT_VERSION}")
target_link_libraries(repmon PRIVATE repmon::experiments CLI11::CLI11)
repmon_set_warnings(repmon)
install(TARGETS repmon EXPORT repmonTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The plotting scripts the program runs live beside it: <prefix>/share/repmon/scripts when
# installed, and the same place relative to the program in the build tree.
set(REPMON_PLOT_SCRIPTS plot_study.py plot_sweep.py plot_weights.py)
foreach(script ${REPMON_PLOT_SCRIPTS})
  configure_file(${PROJECT_SOURCE_DIR}/scripts/${script}
                 ${PROJECT_BINARY_DIR}/share/repmon/scripts/${script} COPYONLY)
  install(FILES ${PROJECT_SOURCE_DIR}/scripts/${script}
          DESTINATION ${CMAKE_INSTALL_DATADIR}/repmon/scripts)
endforeach()
