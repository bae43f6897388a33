skiskill_add_library(NAME skiskill_body
  SRCS body_model.cc camera.cc camera_calibration.cc image_io.cc mesh.cc
  DEPS skiskill_common_io Eigen3::Eigen assimp::assimp yaml-cpp nlohmann_json::nlohmann_json
       opencv_core ${CMAKE_DL_LIBS})
# OpenCV's codecs and video reader are loaded on first use (image_io.h), by these names: nothing
# of skiskill links them.
target_compile_definitions(skiskill_body PRIVATE
  SKISKILL_IMGCODECS_SONAME="$<TARGET_SONAME_FILE_NAME:opencv_imgcodecs>"
  SKISKILL_VIDEOIO_SONAME="$<TARGET_SONAME_FILE_NAME:opencv_videoio>")
skiskill_add_test(NAME body
  SRCS body_model_test.cc camera_test.cc camera_calibration_test.cc image_io_test.cc
  DEPS skiskill_body opencv_imgcodecs opencv_videoio)
