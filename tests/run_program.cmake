# Runs one program and checks its exit code and output: ctest -P script for the example
# programs' end-to-end cases.
#   -DPROGRAM=path -DARGS="a;b;c" -DEXPECT_CODE=0 -DEXPECT_OUTPUT=regex [-DWORK_DIR=dir]
#   [-DCOMPARE="produced;expected"]  (then the two files must be identical)
if(WORK_DIR)
  file(MAKE_DIRECTORY ${WORK_DIR})
else()
  set(WORK_DIR ${CMAKE_CURRENT_BINARY_DIR})
endif()
execute_process(COMMAND ${PROGRAM} ${ARGS}
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE code
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
message("${out}${err}")
if(NOT code STREQUAL EXPECT_CODE)
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_CODE}")
endif()
if(EXPECT_OUTPUT AND NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}'")
endif()
if(COMPARE)
  list(GET COMPARE 0 produced)
  list(GET COMPARE 1 expected)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${produced} ${expected} RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "${produced} differs from ${expected}")
  endif()
endif()
