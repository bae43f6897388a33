# Runs a fuzz target once on each input file of DIR (must exit 0) and of DIR/open (open findings:
# must still fail; once the bug is fixed, move the input up to DIR). No inputs: passes.
# cmake -DEXE=<fuzz target> -DDIR=<folder> [-DSEEDS_OF=<target>] -P run_inputs.cmake
# SEEDS_OF: first fill DIR afresh with that target's seed corpus (fuzz/seed_corpus.sh), and run
# with SKISKILL_FUZZ_TOLERATE_OPEN=1 (seeds check new breakage, not the open findings). Otherwise
# (regressions) without it, whatever the caller's environment: open findings must fail.
unset(ENV{SKISKILL_FUZZ_TOLERATE_OPEN})
if(SEEDS_OF)
  set(ENV{SKISKILL_FUZZ_TOLERATE_OPEN} 1)
  file(REMOVE_RECURSE ${DIR})
  execute_process(COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/seed_corpus.sh ${SEEDS_OF} ${DIR}
                  COMMAND_ERROR_IS_FATAL ANY)
endif()
file(GLOB inputs LIST_DIRECTORIES false ${DIR}/*)
file(GLOB open_inputs LIST_DIRECTORIES false ${DIR}/open/*)
list(FILTER inputs EXCLUDE REGEX "/README[^/]*$")
list(FILTER open_inputs EXCLUDE REGEX "/README[^/]*$")
set(failures "")
foreach(input ${inputs})
  execute_process(COMMAND ${EXE} ${input} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message("${out}")
    list(APPEND failures "${input} (exit ${rc})")
  endif()
endforeach()
foreach(input ${open_inputs})
  execute_process(COMMAND ${EXE} ${input} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(rc EQUAL 0)
    list(APPEND failures "${input} no longer fails: the finding looks fixed, move it up to ${DIR}")
  endif()
endforeach()
list(LENGTH inputs n)
list(LENGTH open_inputs n_open)
message("${n} inputs must pass, ${n_open} open findings must still fail")
if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "failed:\n  ${text}")
endif()
