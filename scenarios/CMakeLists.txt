skiskill_add_library(NAME skiskill_scenarios
  SRCS scenario.cc generator.cc degrade.cc
  DEPS skiskill_body opencv_core opencv_imgproc)
skiskill_add_test(NAME scenarios SRCS scenario_test.cc generator_test.cc DEPS skiskill_scenarios)
