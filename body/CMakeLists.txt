skiskill_add_library(NAME skiskill_body
  SRCS body_model.cc camera.cc camera_calibration.cc mesh.cc
  DEPS skiskill_common_io Eigen3::Eigen assimp::assimp yaml-cpp nlohmann_json::nlohmann_json)
skiskill_add_test(NAME body SRCS body_model_test.cc camera_test.cc camera_calibration_test.cc DEPS skiskill_body)
