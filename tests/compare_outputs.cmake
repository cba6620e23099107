# ctest helper: run executables A and B (no arguments) and fail unless both succeed and print the
# same standard output (gp3p_portable_identical: the digests of the vector and the portable build).
execute_process(COMMAND ${A} OUTPUT_VARIABLE out_a RESULT_VARIABLE rc_a)
execute_process(COMMAND ${B} OUTPUT_VARIABLE out_b RESULT_VARIABLE rc_b)
if(NOT rc_a EQUAL 0 OR NOT rc_b EQUAL 0)
  message(FATAL_ERROR "exit status ${rc_a} (${A}) / ${rc_b} (${B})")
endif()
if(NOT out_a STREQUAL out_b)
  message(FATAL_ERROR "outputs differ:\n  ${A}: ${out_a}  ${B}: ${out_b}")
endif()
message(STATUS "identical: ${out_a}")
