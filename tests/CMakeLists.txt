find_package(GTest REQUIRED)
include(GoogleTest)

# The paths the tests need are defined in a generated source, not passed as compile definitions:
# a definition is on every source's command line, and each new clone would miss ccache for all;
# this way only the one small generated file differs between clones.
configure_file(test_paths.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp.configured @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/paths/test_paths.cpp
     INPUT ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp.configured)
add_library(repmon_test_paths STATIC ${CMAKE_CURRENT_BINARY_DIR}/paths/test_paths.cpp)
target_include_directories(repmon_test_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(repmon_test_paths repmon)

# The test sources hold little of the work (the libraries they call keep the build's
# optimisation), and compiling them costs most of a cold CI run: they are compiled at -O1. Not at
# -O0, not even under the sanitizers, where clang compiles -O0 in half the time: the linker takes
# an inline template the library calls out of line (Eigen's matrix kernels) from the first object
# that defines it, a test object, so an -O0 test made the library's LU 17x slower under ASan
# (docs/performance.md). The last -O flag wins.
function(repmon_set_test_optimisation target)
  target_compile_options(${target} PRIVATE -O1)
endfunction()

function(repmon_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} repmon_test_paths GTest::gtest
                                        GTest::gtest_main)
  repmon_set_warnings(${name})
  repmon_set_test_optimisation(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

repmon_add_test_suite(monitor_tests
  SOURCES
    monitor/grid_test.cpp
    monitor/bandwidth_test.cpp
    monitor/density_test.cpp
    monitor/distance_test.cpp
    monitor/cusum_test.cpp
    monitor/score_test.cpp
    monitor/threshold_design_test.cpp
    monitor/commissioning_diagnostics_test.cpp
    monitor/weighting_test.cpp
    monitor/discriminant_test.cpp
    monitor/sech_tanh_fit_test.cpp
    monitor/detection_test.cpp
    monitor/rank_correlation_test.cpp
    monitor/speed_binned_test.cpp
    monitor/pipeline_test.cpp
    monitor/pipeline2d_test.cpp
    monitor/pooled_design_test.cpp
    monitor/sample_distance_test.cpp
    monitor/features_test.cpp
    monitor/friction_fit_test.cpp
    monitor/density2d_test.cpp
  LIBS repmon::monitor)

repmon_add_test_suite(sim_tests
  SOURCES sim/physics_test.cpp sim/simulator_test.cpp sim/vibration_test.cpp sim/random_test.cpp
          sim/fixed_step_test.cpp sim/reference_samples_test.cpp sim/portable_math_test.cpp
          sim/plant_kernel_simd_test.cpp
  LIBS repmon::sim SUNDIALS::arkode SUNDIALS::nvecserial)

repmon_add_test_suite(experiments_tests
  SOURCES experiments/shipped_tasks_test.cpp experiments/sweep_test.cpp
          experiments/config_test.cpp experiments/config_limits_test.cpp experiments/json_locate_test.cpp experiments/records_test.cpp experiments/weights_fit_test.cpp
          experiments/file_io_test.cpp experiments/parallel_test.cpp
          experiments/compressed_input_test.cpp experiments/table_input_test.cpp
          experiments/executions_csv_test.cpp
  LIBS repmon::experiments ZLIB::ZLIB PkgConfig::zstd)
# The columnar-table tests write their files with the formats' own libraries, where found.

repmon_add_test_suite(cli_tests
  SOURCES cli/cli_test.cpp cli/data_commands_test.cpp cli/simulate_command_test.cpp
          cli/run_command_test.cpp cli/sweep_command_test.cpp cli/bad_input_test.cpp
          cli/weights_command_test.cpp cli/density2d_command_test.cpp cli/score_command_test.cpp
          cli/input_formats_test.cpp cli/process.cpp
  LIBS repmon::experiments ZLIB::ZLIB PkgConfig::zstd)
add_dependencies(cli_tests repmon)

# The columnar-table tests write their files with the formats' own libraries, where found.
foreach(format hdf5 matio)
  if(${format}_FOUND)
    string(TOUPPER ${format} upper)
    target_link_libraries(experiments_tests PRIVATE PkgConfig::${format})
    target_link_libraries(cli_tests PRIVATE PkgConfig::${format})
    set_property(SOURCE experiments/table_input_test.cpp cli/input_formats_test.cpp APPEND
                 PROPERTY COMPILE_DEFINITIONS REPMON_HAVE_${upper})
  endif()
endforeach()

if(REPMON_WITH_MPI)
  repmon_add_test_suite(mpi_tests
    SOURCES cli/mpi_sweep_test.cpp cli/process.cpp
    LIBS repmon::experiments)
  add_dependencies(mpi_tests repmon)
endif()

# An outside project finds the installed package and links repmon::monitor. It is compiled by
# the same compiler (under the sanitizers, g++ and clang have incompatible runtimes).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DREPMON_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DSANITIZE=${REPMON_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)

if(REPMON_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The shipped quick configs give the recorded bytes. (Not under the sanitizers: their build
# flags are not the ones the checksums were recorded with.)
if(NOT REPMON_SANITIZE)
  add_test(NAME golden_quick_outputs
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/check_quick_outputs.sh $<TARGET_FILE:repmon>
            ${CMAKE_CURRENT_BINARY_DIR}/golden_quick)
  set_tests_properties(golden_quick_outputs PROPERTIES TIMEOUT 600)
  # The generated reports' scripts on the quick variants.
  add_test(NAME multivariate_report_quick
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/study_report.sh $<TARGET_FILE:repmon>
            ${CMAKE_CURRENT_BINARY_DIR}/multivariate_report multivariate
            "## Over the temperature spread" "## Over the fault size"
            "## Does the (τ, φ̇) density match" "## Isolation" "## Cost")
  add_test(NAME benchmark_report_quick
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/study_report.sh $<TARGET_FILE:repmon>
            ${CMAKE_CURRENT_BINARY_DIR}/benchmark_report benchmark
            "## Over the temperature spread" "## Over the fault size" "ranks")
  add_test(NAME alarms_report_quick
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/study_report.sh $<TARGET_FILE:repmon>
            ${CMAKE_CURRENT_BINARY_DIR}/alarms_report alarms
            "## In-control run length" "## Detection delay at ARL₀ = 200" "## Isolation at"
            "## What it shows")
  add_test(NAME alarms_designs_report_quick
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/alarms_designs_report.sh $<TARGET_FILE:repmon>
            ${CMAKE_CURRENT_BINARY_DIR}/alarms_designs_report
            "## In-control run length of the consecutive monitors"
            "## Detection delay of the consecutive monitors at ARL₀ = 1000"
            "## The reference monitors" "## What it shows")
  add_test(NAME in_control_report_quick
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/study_report.sh $<TARGET_FILE:repmon>
            ${CMAKE_CURRENT_BINARY_DIR}/in_control_report in-control
            "## Commissioning of 40 executions" "## Commissioning of 60 executions"
            "## What it shows")
endif()
