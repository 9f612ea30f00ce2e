# Runs `sphfsi check` and `sphfsi run` on a malformed case file: both must
# exit with code 2, print EXPECT on stderr, and `run` must not create its
# output directory. Arguments: -DSPHFSI=... -DCASE=... -DEXPECT=... -DOUT=...
file(REMOVE_RECURSE "${OUT}")
foreach(cmd check run)
  if(cmd STREQUAL "run")
    set(extra --output "${OUT}")
  else()
    set(extra)
  endif()
  execute_process(COMMAND "${SPHFSI}" ${cmd} "${CASE}" ${extra}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "sphfsi ${cmd}: exit code ${rc}, expected 2\nstdout: ${out}\nstderr: ${err}")
  endif()
  string(FIND "${err}" "${EXPECT}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "sphfsi ${cmd}: stderr lacks '${EXPECT}'\nstderr: ${err}")
  endif()
endforeach()
if(EXISTS "${OUT}")
  message(FATAL_ERROR "sphfsi run wrote ${OUT} for a bad case")
endif()
