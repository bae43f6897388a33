# libFuzzer targets (fuzz/README.md). Configured only with -DSKISKILL_FUZZ=ON and clang, which the
# root CMakeLists.txt checks; every project target is then built with -fsanitize=fuzzer-no-link
# (and SKISKILL_SANITIZE's sanitizers), the targets here link with -fsanitize=fuzzer.
#
# CTest: `fuzz regressions: <target>` runs every input under fuzz/regressions/<target>/ once (each
# must pass: a fixed finding stays fixed) and every one under fuzz/regressions/<target>/open/
# (each must still crash: an open finding; once fixed, move it up a folder). `fuzz seeds: <target>`
# runs the target's seed corpus (fuzz/seed_corpus.sh: the project's files and fuzz/seeds/<target>/)
# once, which checks the round-trip properties on every real file.
add_custom_target(skiskill_fuzz)

function(skiskill_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${name}_fuzz.cc)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE ${SKISKILL_WARNINGS})
  target_compile_definitions(${target} PRIVATE SKISKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(skiskill_fuzz ${target})
  add_test(NAME "fuzz regressions: ${name}"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${target}>
                   -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_inputs.cmake)
  add_test(NAME "fuzz seeds: ${name}"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${target}> -DSEEDS_OF=${name}
                   -DDIR=${PROJECT_BINARY_DIR}/fuzz/seeds/${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_inputs.cmake)
  set_tests_properties("fuzz regressions: ${name}" "fuzz seeds: ${name}" PROPERTIES
                       TIMEOUT 300 LABELS fuzz)
endfunction()

skiskill_add_fuzzer(scenario DEPS skiskill_scenarios)
skiskill_add_fuzzer(ladder DEPS skiskill_pipeline_files)
skiskill_add_fuzzer(sweep DEPS skiskill_pipeline_files)
skiskill_add_fuzzer(body_model DEPS skiskill_body)
skiskill_add_fuzzer(trajectory_csv DEPS skiskill_common)
skiskill_add_fuzzer(trajectory_roundtrip DEPS skiskill_common)
skiskill_add_fuzzer(camera_json DEPS skiskill_body)
skiskill_add_fuzzer(cell_json DEPS skiskill_pipeline_files)
