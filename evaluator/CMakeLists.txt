skiskill_add_library(NAME skiskill_evaluator
  SRCS signal.cc ranking.cc uncertainty.cc evaluator.cc
  DEPS skiskill_common nlohmann_json::nlohmann_json)
skiskill_add_test(NAME evaluator SRCS signal_test.cc ranking_test.cc uncertainty_test.cc evaluator_test.cc DEPS skiskill_evaluator)
