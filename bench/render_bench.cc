// ms/frame of the renderer at 640x480: colour only, and colour + part ids + depth + flow; with the
// share of each step (drawing, reading back colour, reading back the ground truth).
#include <benchmark/benchmark.h>

#include "bench/bench_common.h"

namespace skiskill {
namespace {

void Render(benchmark::State& state, bool ground_truth, GlBackend backend) {
  const Scenario scenario = BenchScenario();
  const GeneratedMotion motion = Generate(scenario, BenchModel());
  Renderer renderer(BenchModel(), ScenarioRenderOptions(scenario, backend));
  const Camera camera = ScenarioCamera(scenario);
  std::vector<BodyData> poses(motion.position.num_frames());
  for (int i = 0; i < motion.position.num_frames(); ++i) {
    ForwardKinematics(BenchModel(), motion.position.values.row(i).transpose(), &poses[i]);
  }
  RenderedFrame frame;
  double draw = 0, read_grey = 0, read_truth = 0;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % (poses.size() - 1);
    renderer.Render(camera, poses[k], &poses[k + 1], ground_truth, &frame);
    draw += renderer.last_timings().draw_ms;
    read_grey += renderer.last_timings().read_grey_ms;
    read_truth += renderer.last_timings().read_truth_ms;
    benchmark::DoNotOptimize(frame.grey.data);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["draw_ms"] = draw / n;
  state.counters["read_grey_ms"] = read_grey / n;
  state.counters["read_truth_ms"] = read_truth / n;
  state.counters["triangles"] = BenchModel().total_triangles();
}

void BM_RenderColour_Egl(benchmark::State& state) { Render(state, false, GlBackend::kEgl); }
void BM_RenderColourAndTruth_Egl(benchmark::State& state) { Render(state, true, GlBackend::kEgl); }
void BM_RenderColour_OsMesa(benchmark::State& state) { Render(state, false, GlBackend::kOsMesa); }
void BM_RenderColourAndTruth_OsMesa(benchmark::State& state) {
  Render(state, true, GlBackend::kOsMesa);
}

BENCHMARK(BM_RenderColour_Egl)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderColourAndTruth_Egl)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderColour_OsMesa)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderColourAndTruth_OsMesa)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace skiskill

BENCHMARK_MAIN();
