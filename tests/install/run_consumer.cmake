# Installs the build tree into a scratch prefix, then configures, builds and runs a tiny outside
# project that does find_package(repmon) and links repmon::monitor.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "step failed (${result}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

run_step(${CMAKE_COMMAND} --install "${REPMON_BUILD_DIR}" --prefix "${prefix}")
set(consumer_flags "")
if(SANITIZE)  # the installed libraries need the sanitizer runtimes at link time
  set(consumer_flags "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined,float-cast-overflow")
endif()
run_step(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
         -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
         -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${consumer_flags})
run_step(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
execute_process(COMMAND "${WORK_DIR}/build/consumer" RESULT_VARIABLE result OUTPUT_VARIABLE out)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "consumer failed (${result}): ${out}")
endif()
message(STATUS "consumer says: ${out}")
