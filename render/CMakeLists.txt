skiskill_add_library(NAME skiskill_render
  SRCS gl_context.cc renderer.cc texture.cc overlay.cc sequence.cc
  DEPS skiskill_body opencv_core opencv_imgproc opencv_video ${OSMESA_LIBRARY} ${EGL_LIBRARY})
target_include_directories(skiskill_render PRIVATE ${OSMESA_INCLUDE_DIR})
skiskill_add_test(NAME render SRCS renderer_test.cc sequence_test.cc DEPS skiskill_render opencv_imgcodecs)
