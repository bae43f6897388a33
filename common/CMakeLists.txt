skiskill_add_library(NAME skiskill_common
  SRCS dof.cc error.cc trajectory.cc files.cc yaml_reader.cc
  DEPS Eigen3::Eigen yaml-cpp)
skiskill_add_test(NAME common SRCS trajectory_test.cc files_test.cc yaml_reader_test.cc
  DEPS skiskill_common)
