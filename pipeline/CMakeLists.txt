# The pipeline: what each subcommand does, below its command-line parsing (tools/): render a
# scenario, track a clip, evaluate trajectories, run a ladder end to end, sweep a study, solve a
# camera, fit a first pose. Every Run* takes a *Request and returns its result.
# The readers of its input files, ladders and sweeps, apart: the fuzzers link them without the
# tracker (fuzz/; .ci/fuzz.sh builds them so, which keeps the two apart).
skiskill_add_library(NAME skiskill_pipeline_files
  SRCS ladder.cc sweep_file.cc
  DEPS skiskill_scenarios skiskill_evaluator_io)
skiskill_add_library(NAME skiskill_pipeline
  SRCS accuracy.cc camera.cc evaluate.cc fit.cc progress.cc run.cc scenario_render.cc sweep.cc
       track.cc
  DEPS skiskill_pipeline_files skiskill_render skiskill_scenarios skiskill_evaluator_io
       skiskill_tracker)
skiskill_add_test(NAME pipeline/body_option SRCS body_option_test.cc DEPS skiskill_pipeline)
skiskill_add_test(NAME pipeline/tracking SRCS track_test.cc DEPS skiskill_pipeline)
skiskill_add_test(NAME pipeline/sweep SRCS sweep_test.cc DEPS skiskill_pipeline)
skiskill_add_test(NAME pipeline/ladder SRCS ladder_test.cc DEPS skiskill_pipeline)
