find_package(CLI11 REQUIRED)
skiskill_add_library(NAME skiskill_app
  SRCS commands.cc progress.cc scenario_render.cc ladder.cc evaluate_command.cc track_command.cc accuracy.cc run_command.cc sweep_command.cc camera_command.cc fit_command.cc
  DEPS skiskill_render skiskill_scenarios skiskill_evaluator skiskill_tracker CLI11::CLI11)
# The fit page's server: Debian's libcpp-httplib-dev (a compiled library; its pkg-config file
# carries the defines the library was built with).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(skiskill_app PRIVATE PkgConfig::HTTPLIB)
add_executable(skiskill main.cc)
target_link_libraries(skiskill PRIVATE skiskill_app)
target_compile_options(skiskill PRIVATE ${SKISKILL_WARNINGS})
set_target_properties(skiskill PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
skiskill_add_test(NAME body_option SRCS body_option_test.cc DEPS skiskill_app)
