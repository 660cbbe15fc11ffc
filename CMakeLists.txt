cmake_minimum_required(VERSION 3.25)
project(repmon VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Data-driven condition monitoring of repetitive machines")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REPMON_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(REPMON_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REPMON_BUILD_TESTS "Build the GoogleTest suites" ON)
option(REPMON_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(REPMON_WITH_MPI "Distribute sweep cases over MPI ranks" OFF)
option(REPMON_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
option(REPMON_BUILD_PYTHON "Build the Python module (python/) where pybind11 is found" ON)
set(REPMON_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "the Python the module is built for and tested with (Debian's, which has numpy)")

include(GNUInstallDirs)
include(cmake/RepmonWarnings.cmake)
include(cmake/RepmonModule.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense sunlinsoldense)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(zstd REQUIRED IMPORTED_TARGET libzstd)
# HDF5 tables and MATLAB files are read where their libraries are (README: dependencies); the
# serial HDF5, which Debian's matio links too (not the OpenMPI one `hdf5` names).
option(REPMON_WITH_HDF5 "Read HDF5 tables (libhdf5-dev), where found" ON)
option(REPMON_WITH_MATIO "Read MATLAB .mat files (libmatio-dev), where found" ON)
if(REPMON_WITH_HDF5)
  pkg_check_modules(hdf5 IMPORTED_TARGET hdf5-serial)
endif()
if(REPMON_WITH_MATIO)
  pkg_check_modules(matio IMPORTED_TARGET matio)
endif()
# gzip logs are inflated by ISA-L where it is found (libisal-dev, about twice zlib's speed), by
# zlib otherwise; the bytes are the same.
option(REPMON_WITH_ISAL "Inflate gzip logs with ISA-L (libisal-dev), where found" ON)
if(REPMON_WITH_ISAL)
  pkg_check_modules(isal IMPORTED_TARGET libisal)
endif()
if(REPMON_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# The sanitizer build and the fuzz targets use one set of flags, so that a clang build with both
# options serves the sanitizer tests and the fuzzers (scripts/test.sh --sanitize, scripts/fuzz.sh).
# float-cast-overflow is not part of GCC's "undefined" set: a double too large for its integer
# (a sample count from a huge duration) is then reported too.
if(REPMON_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "REPMON_BUILD_FUZZERS needs clang (CXX=clang++)")
endif()
if(REPMON_SANITIZE OR REPMON_BUILD_FUZZERS)
  set(repmon_sanitizers address,undefined,float-cast-overflow)
  set(repmon_instrumentation ${repmon_sanitizers})
  if(REPMON_BUILD_FUZZERS)
    # Coverage for libFuzzer on every object; the fuzz targets link its driver themselves.
    set(repmon_instrumentation fuzzer-no-link,${repmon_sanitizers})
  endif()
  add_compile_options(-fsanitize=${repmon_instrumentation} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=${repmon_sanitizers})
endif()

# Same bits from every compiler: GCC fuses a * b + c into one FMA wherever the target has it unless
# told not to, clang only within an expression, so neither may (docs/performance.md, "Same bytes").
# Two flags that change no result and let GCC vectorise the plant's loops over a batch: no math
# function sets errno (nothing reads it), so sqrt is an instruction; and floating-point exceptions
# do not trap (nothing enables them; clang's default), so a select may compute both sides.
add_compile_options(-ffp-contract=off -fno-math-errno -fno-trapping-math)

add_subdirectory(core)
add_subdirectory(monitor)
add_subdirectory(sim)
add_subdirectory(experiments)

if(REPMON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REPMON_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
# Not under the sanitizers: the module would need their runtime preloaded into Python.
if(REPMON_BUILD_PYTHON AND NOT REPMON_SANITIZE AND NOT REPMON_BUILD_FUZZERS)
  set(Python_EXECUTABLE ${REPMON_PYTHON_EXECUTABLE})
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG)
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "repmon: no pybind11 for ${REPMON_PYTHON_EXECUTABLE}; the Python module is skipped")
  endif()
endif()

# ---- install and exported package ------------------------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT repmonTargets NAMESPACE repmon:: FILE repmonTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/repmon)
configure_package_config_file(cmake/repmonConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/repmonConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/repmon)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/repmonConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/repmonConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/repmonConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/repmon)
