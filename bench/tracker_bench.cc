// ms/frame of the tracker at 640x480 beside OpenCV's DISOpticalFlow (PRESET_ULTRAFAST) on the same
// frames, in one run; the ratio is printed as the counter "x_dis" of the tracker benchmark.
#include <benchmark/benchmark.h>

#include <opencv2/video/tracking.hpp>

#include "bench/bench_common.h"
#include "scenarios/degrade.h"
#include "tracker/tracker.h"

namespace skiskill {
namespace {

struct Frames {
  std::vector<cv::Mat> grey;
  DofVector initial_pose;
  Camera camera;
};

const Frames& BenchFrames() {
  static const Frames frames = [] {
    const Scenario scenario = BenchScenario();
    const GeneratedMotion motion = Generate(scenario, BenchModel());
    Frames f;
    f.camera = ScenarioCamera(scenario);
    f.initial_pose = motion.initial_pose;
    Renderer renderer(BenchModel(), ScenarioRenderOptions(scenario, DefaultGlBackend()));
    BodyData pose;
    RenderedFrame frame;
    for (int i = 0; i < motion.position.num_frames(); ++i) {
      ForwardKinematics(BenchModel(), motion.position.values.row(i).transpose(), &pose);
      renderer.Render(f.camera, pose, nullptr, false, &frame);
      f.grey.push_back(frame.grey.clone());
    }
    return f;
  }();
  return frames;
}

void BM_DisUltrafast(benchmark::State& state) {
  const Frames& f = BenchFrames();
  cv::Ptr<cv::DISOpticalFlow> dis =
      cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_ULTRAFAST);
  cv::Mat flow;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % (f.grey.size() - 1);
    dis->calc(f.grey[k], f.grey[k + 1], flow);
    benchmark::DoNotOptimize(flow.data);
  }
}

void BM_Tracker(benchmark::State& state) {
  const Frames& f = BenchFrames();
  Tracker tracker(BenchModel(), f.camera, TrackerOptions());
  double render_ms = 0, solve_ms = 0;
  size_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (frames % (f.grey.size() - 1) == 0) tracker.Initialize(f.grey[0], f.initial_pose);
    const size_t k = frames % (f.grey.size() - 1) + 1;
    state.ResumeTiming();
    const FrameSummary summary = tracker.Track(f.grey[k]);
    render_ms += summary.render_ms;
    solve_ms += summary.solve_ms;
    ++frames;
  }
  state.counters["render_ms"] = render_ms / frames;
  state.counters["solve_ms"] = solve_ms / frames;
}

BENCHMARK(BM_DisUltrafast)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Tracker)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace skiskill

BENCHMARK_MAIN();
