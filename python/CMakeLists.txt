# The Python module: repmon/ (pure Python, re-exporting) and repmon/_repmon (pybind11), built
# into <build>/python so that PYTHONPATH=<build>/python imports it, and installed into
# REPMON_PYTHON_INSTALL_DIR under the install prefix.
pybind11_add_module(_repmon MODULE NO_EXTRAS
  src/module.cpp
  src/monitor_bindings.cpp
  src/simulation_bindings.cpp)
target_link_libraries(_repmon PRIVATE repmon::experiments)
target_compile_definitions(_repmon PRIVATE REPMON_VERSION_STRING="${PROJECT_VERSION}")
repmon_set_warnings(_repmon)
set_target_properties(_repmon PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/repmon)

set(REPMON_PYTHON_FILES repmon/__init__.py repmon/_frames.py repmon/__init__.pyi repmon/py.typed)
foreach(file ${REPMON_PYTHON_FILES})
  configure_file(${file} ${CMAKE_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

set(REPMON_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "where `cmake --install` puts the repmon package, under the prefix")
install(TARGETS _repmon LIBRARY DESTINATION ${REPMON_PYTHON_INSTALL_DIR}/repmon)
install(FILES ${REPMON_PYTHON_FILES} DESTINATION ${REPMON_PYTHON_INSTALL_DIR}/repmon)

if(REPMON_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;REPMON_EXE=$<TARGET_FILE:repmon>;REPMON_SOURCE_DIR=${PROJECT_SOURCE_DIR};REPMON_BUILD_DIR=${CMAKE_BINARY_DIR}")
  # pip install and the wheel, each in a fresh virtual environment (builds the extension again
  # in build-pip/, from ccache when it is warm).
  add_test(NAME python_package
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/python_package_check.sh $<TARGET_FILE:repmon>)
  set_tests_properties(python_package PROPERTIES TIMEOUT 1800 RUN_SERIAL TRUE)
endif()
