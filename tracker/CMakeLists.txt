skiskill_add_library(NAME skiskill_tracker
  SRCS tracker.cc solve_steps.cc foreground.cc smoother.cc frame_source.cc track_sequence.cc undistort.cc
  DEPS skiskill_render opencv_core opencv_imgproc)
skiskill_add_test(NAME tracker SRCS tracker_test.cc solve_steps_test.cc foreground_test.cc smoother_test.cc frame_source_test.cc undistort_test.cc DEPS skiskill_tracker skiskill_scenarios opencv_imgcodecs opencv_videoio)
