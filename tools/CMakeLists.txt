find_package(CLI11 REQUIRED)
skiskill_add_library(NAME skiskill_app
  SRCS commands.cc progress.cc scenario_render.cc ladder.cc evaluate_command.cc track_command.cc accuracy.cc run_command.cc sweep_command.cc
  DEPS skiskill_render skiskill_scenarios skiskill_evaluator skiskill_tracker CLI11::CLI11)
add_executable(skiskill main.cc)
target_link_libraries(skiskill PRIVATE skiskill_app)
target_compile_options(skiskill PRIVATE ${SKISKILL_WARNINGS})
set_target_properties(skiskill PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
skiskill_add_test(NAME body_option SRCS body_option_test.cc DEPS skiskill_app)
