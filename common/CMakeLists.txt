# Two targets, so that the evaluator's closure is Eigen alone:
#   skiskill_common     DOF names, errors, files, ParallelFor, trajectories (Eigen only)
#   skiskill_common_io  the data folder, signals and crash reports, output folders and YAML
#                       reading (also yaml-cpp, nlohmann_json and libdl), for the layers that read
#                       configuration or write run folders
skiskill_add_library(NAME skiskill_common
  SRCS dof.cc error.cc files.cc parallel.cc trajectory.cc
  DEPS Eigen3::Eigen)
skiskill_add_library(NAME skiskill_common_io
  SRCS crash_report.cc data_dir.cc interrupt.cc output_folder.cc yaml_reader.cc
  DEPS skiskill_common yaml-cpp nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(skiskill_common_io PRIVATE SKISKILL_VERSION="${PROJECT_VERSION}")
skiskill_add_test(NAME common
  SRCS crash_report_test.cc data_dir_test.cc files_test.cc interrupt_test.cc output_folder_test.cc
       parallel_test.cc trajectory_test.cc yaml_reader_test.cc
  DEPS skiskill_common_io)
