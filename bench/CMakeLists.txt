# Benchmarks (Google Benchmark), built with -DSKISKILL_BUILD_BENCH=ON; bench/print_figures.sh runs
# them and prints the figures the README and the notes quote.
foreach(name render_bench tracker_bench evaluator_bench)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE skiskill_pipeline benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${SKISKILL_WARNINGS})
  target_compile_definitions(${name} PRIVATE SKISKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(tracker_bench PRIVATE ${OpenCV_LIBS})

# A study tool (not a benchmark): how much of the body the foreground finds, against part ids.
add_executable(foreground_study foreground_study.cc)
target_link_libraries(foreground_study PRIVATE skiskill_pipeline ${OpenCV_LIBS})
target_compile_options(foreground_study PRIVATE ${SKISKILL_WARNINGS})
