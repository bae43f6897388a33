# Benchmarks (Google Benchmark), built with -DSKISKILL_BUILD_BENCH=ON; bench/print_figures.sh runs
# them and prints the figures the README and the notes quote.
foreach(name render_bench tracker_bench evaluator_bench)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE skiskill_pipeline benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${SKISKILL_WARNINGS})
  target_compile_definitions(${name} PRIVATE SKISKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(tracker_bench PRIVATE ${OpenCV_LIBS})
