# libFuzzer targets (clang only: scripts/fuzz.sh builds them with REPMON_BUILD_FUZZERS=ON).
foreach(target csv_fuzz config_fuzz task_fuzz journal_fuzz compressed_fuzz npy_fuzz hdf5_fuzz
               mat_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE repmon::experiments)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  repmon_set_warnings(${target})
endforeach()
