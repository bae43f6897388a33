// Scoring one 100-frame skier (every score of the report), and a whole ladder's evaluation.
#include <benchmark/benchmark.h>

#include "bench/bench_common.h"
#include "evaluator/evaluator.h"

namespace skiskill {
namespace {

SkierMotion BenchMotion() {
  Scenario scenario = BenchScenario();
  scenario.duration_s = 99 / scenario.fps;
  const GeneratedMotion motion = Generate(scenario, BenchModel());
  SkierMotion m;
  m.name = "expert_a";
  m.t_s = motion.position.t_s;
  m.velocity = motion.velocity.values;
  m.position = motion.position.values;
  return m;
}

void BM_ScoreOneSkier100Frames(benchmark::State& state) {
  const SkierMotion motion = BenchMotion();
  for (auto _ : state) benchmark::DoNotOptimize(ScoreSkier(motion, EvaluationOptions()));
}

void BM_EvaluatePaperLadder(benchmark::State& state) {
  const Ladder ladder = LoadLadder(DefaultLadderPath());
  std::vector<SkierMotion> motions;
  for (const LadderSkier& skier : ladder.skiers) motions.push_back(TrueMotion(skier, BenchModel()));
  for (auto _ : state)
    benchmark::DoNotOptimize(Evaluate(motions, EvaluationOptions(), ladder.expected_order));
}

BENCHMARK(BM_ScoreOneSkier100Frames)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluatePaperLadder)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace skiskill

BENCHMARK_MAIN();
