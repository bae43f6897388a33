# Renders one scenario file with the CLI and checks the frames folder it must produce. Its motion is
# generated and checked against the joint limits over the whole clip; only the first frames are
# drawn (--max-frames: every frame of a ladder's scenario is drawn by the ladder's own test).
set(frames 5)
execute_process(COMMAND ${EXE} render ${SCENARIO} --out ${OUT} --no-ground-truth --quiet
                        --max-frames ${frames} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "skiskill render ${SCENARIO} exited with ${rc}")
endif()
foreach(file camera.json truth.csv velocity.csv scenario.resolved.yaml init.csv frames/000000.png)
  if(NOT EXISTS ${OUT}/${file})
    message(FATAL_ERROR "${OUT}/${file} is missing")
  endif()
endforeach()
file(GLOB pngs ${OUT}/frames/*.png)
list(LENGTH pngs png_count)
file(STRINGS ${OUT}/truth.csv truth_lines)
list(LENGTH truth_lines truth_count)
math(EXPR truth_lines_wanted "${frames} + 1")  # the header and a row per frame
if(NOT png_count EQUAL frames OR NOT truth_count EQUAL truth_lines_wanted)
  message(FATAL_ERROR "--max-frames ${frames}: ${png_count} frames and ${truth_count} lines of truth.csv")
endif()
file(REMOVE_RECURSE ${OUT})
