skiskill_add_library(NAME skiskill_tracker
  SRCS tracker.cc smoother.cc frame_source.cc track_sequence.cc undistort.cc
  DEPS skiskill_render ${OpenCV_LIBS})
skiskill_add_test(NAME tracker SRCS tracker_test.cc smoother_test.cc frame_source_test.cc undistort_test.cc DEPS skiskill_tracker skiskill_scenarios)
