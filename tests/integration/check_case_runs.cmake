# A shipped case runs through `sphfsi run` (a smoke test: a few steps,
# --max-steps): `check` passes, `run` exits 0 without a warning about its
# own set-up, and writes the collection, its frames, diagnostics.csv with a
# row per step at least, and the series its case names (probes, loads,
# solids). Arguments: -DSPHFSI=... -DCASE=... -DOUT=... -DSTEPS=...
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${SPHFSI}" check "${CASE}" RESULT_VARIABLE rc OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sphfsi check: exit code ${rc}\n${out}${err}")
endif()
execute_process(COMMAND "${SPHFSI}" run "${CASE}" --output "${OUT}" --max-steps ${STEPS}
    --threads 2
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sphfsi run: exit code ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
string(REGEX MATCH "warning   c0 = [^\n]*" warn "${out}")
if(warn)
  message(FATAL_ERROR "sphfsi run warns about the shipped case's own set-up: ${warn}")
endif()
get_filename_component(name "${CASE}" NAME_WE)
file(STRINGS "${CASE}" casename REGEX "^name = \"")
list(GET casename 0 casename)
string(REGEX REPLACE "^name = \"([^\"]*)\".*" "\\1" casename "${casename}")
foreach(f "${casename}.pvd" "frames/${casename}_000000.vtp" diagnostics.csv)
  if(NOT EXISTS "${OUT}/${f}")
    message(FATAL_ERROR "sphfsi run of ${name} wrote no ${f}")
  endif()
endforeach()
file(STRINGS "${OUT}/diagnostics.csv" rows)
list(LENGTH rows n)
if(n LESS 3)  # the header, t = 0 and at least one step
  message(FATAL_ERROR "diagnostics.csv of ${name} has ${n} lines")
endif()
file(READ "${CASE}" text)
if(text MATCHES "\\[\\[probe\\]\\]" AND NOT EXISTS "${OUT}/probes.csv")
  message(FATAL_ERROR "${name} has probes but its run wrote no probes.csv")
endif()
if(text MATCHES "\\[\\[(body|solid)\\]\\]" AND NOT EXISTS "${OUT}/loads")
  message(FATAL_ERROR "${name} has bodies or solids but its run wrote no loads/")
endif()
if(text MATCHES "\\[\\[solid\\]\\]" AND NOT EXISTS "${OUT}/solids")
  message(FATAL_ERROR "${name} has solids but its run wrote no solids/")
endif()
file(REMOVE_RECURSE "${OUT}")
