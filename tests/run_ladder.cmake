# Runs one ladder with `skiskill run` and checks: exit status 0 (every checked ranking from tracked
# data equals expected_order) and the tracked rankings equal the rankings from the ground truth.
execute_process(COMMAND ${EXE} run ${LADDER} --out ${OUT} --no-figures --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "skiskill run ${LADDER} exited with ${rc} (3: a ranking disagreed with expected_order)")
endif()
file(READ ${OUT}/report.json report)
string(JSON matches GET ${report} matches_truth_ranking)
if(NOT matches)
  message(FATAL_ERROR "the ranking from tracked data differs from the ranking from the ground truth")
endif()
file(REMOVE_RECURSE ${OUT})
