skiskill_add_library(NAME skiskill_common
  SRCS data_dir.cc dof.cc error.cc parallel.cc trajectory.cc files.cc interrupt.cc output_folder.cc yaml_reader.cc
  DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(skiskill_common PRIVATE SKISKILL_VERSION="${PROJECT_VERSION}")
skiskill_add_test(NAME common
  SRCS data_dir_test.cc parallel_test.cc trajectory_test.cc files_test.cc output_folder_test.cc yaml_reader_test.cc
  DEPS skiskill_common)
