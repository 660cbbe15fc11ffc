find_package(benchmark REQUIRED)
add_executable(bench_monitor monitor_bench.cpp)
target_link_libraries(bench_monitor PRIVATE repmon::monitor benchmark::benchmark)
repmon_set_warnings(bench_monitor)

add_executable(bench_sim sim_bench.cpp)
target_link_libraries(bench_sim PRIVATE repmon::experiments SUNDIALS::arkode SUNDIALS::nvecserial
                                        benchmark::benchmark benchmark::benchmark_main)
target_link_libraries(bench_sim PRIVATE repmon_test_paths)
repmon_set_warnings(bench_sim)

add_executable(bench_threshold_design threshold_design_bench.cpp)
target_link_libraries(bench_threshold_design PRIVATE repmon::monitor benchmark::benchmark)
repmon_set_warnings(bench_threshold_design)

add_executable(bench_read_log read_log_bench.cpp)
target_link_libraries(bench_read_log PRIVATE repmon::experiments benchmark::benchmark)
repmon_set_warnings(bench_read_log)
