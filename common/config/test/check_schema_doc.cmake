# Fails when DOC differs from GENERATOR's output (the reference table generated from the schema);
# the generated text is left in OUT for a diff.
cmake_minimum_required(VERSION 3.20)
execute_process(COMMAND ${GENERATOR} OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${GENERATOR} failed (exit ${rc})")
endif()
if(NOT EXISTS ${DOC})
  message(FATAL_ERROR "${DOC} is missing; write it with: bolter-config-schema > ${DOC}")
endif()
file(READ ${DOC} committed)
if(NOT committed STREQUAL generated)
  file(WRITE ${OUT} "${generated}")
  message(FATAL_ERROR "${DOC} differs from the schema's reference table (diff it with ${OUT}); "
                      "regenerate it with: bolter-config-schema > ${DOC}")
endif()
