# The one program, skiskill: main.cc, the subcommand table (commands.cc) and each subcommand's
# options, filling a Request for the pipeline (pipeline/). The fit page's server is here too:
# Debian's libcpp-httplib-dev (a compiled library; its pkg-config file carries the defines the
# library was built with).
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(skiskill main.cc commands.cc camera_command.cc fit_command.cc)
target_link_libraries(skiskill PRIVATE skiskill_pipeline CLI11::CLI11 PkgConfig::HTTPLIB)
target_compile_options(skiskill PRIVATE ${SKISKILL_WARNINGS})
# ENABLE_EXPORTS (-rdynamic): function names in a crash's backtrace (common/crash_report.h).
set_target_properties(skiskill PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                                          ENABLE_EXPORTS ON)
