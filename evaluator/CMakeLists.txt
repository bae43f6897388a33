# skiskill_evaluator scores and ranks motions (Eigen only: what find_package(skiskill COMPONENTS
# evaluator) gives); skiskill_evaluator_io reads eq. 12 weights files (YAML), above it.
skiskill_add_library(NAME skiskill_evaluator
  SRCS signal.cc ranking.cc uncertainty.cc evaluator.cc
  DEPS skiskill_common nlohmann_json::nlohmann_json)
skiskill_add_library(NAME skiskill_evaluator_io
  SRCS weights_file.cc
  DEPS skiskill_evaluator skiskill_common_io)
skiskill_add_test(NAME evaluator
  SRCS signal_test.cc ranking_test.cc uncertainty_test.cc evaluator_test.cc weights_file_test.cc
  DEPS skiskill_evaluator_io)
