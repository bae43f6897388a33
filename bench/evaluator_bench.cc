// Scoring one 100-frame skier (every score of the report), a whole ladder's evaluation, and what
// the de-biased scores and intervals add: a track's noise draws and smoother gain, and scoring
// with them.
#include <benchmark/benchmark.h>

#include "bench/bench_common.h"
#include "evaluator/evaluator.h"
#include "pipeline/track.h"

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

// BenchMotion as a track: its positions as the raw solves, a standard error of 0.002 per DOF.
SkierMotion WithTrackingNoise(SkierMotion motion) {
  Trajectory raw;
  raw.t_s = motion.t_s;
  raw.values = motion.position;
  const Eigen::MatrixXd standard_errors =
      Eigen::MatrixXd::Constant(raw.values.rows(), raw.values.cols(), 0.002);
  AttachTrackingNoise(raw, standard_errors, SmootherOptions(), NoiseDrawOptions(), &motion);
  return motion;
}

// The 200 noise draws and the smoother's gain at 32 frequencies of one 100-frame track.
void BM_TrackingNoiseOneSkier100Frames(benchmark::State& state) {
  const SkierMotion motion = BenchMotion();
  for (auto _ : state) benchmark::DoNotOptimize(WithTrackingNoise(motion));
}

// Scoring it with them: the de-biased scores, intervals and their bootstrap.
void BM_ScoreOneSkierWithNoiseDraws100Frames(benchmark::State& state) {
  const SkierMotion motion = WithTrackingNoise(BenchMotion());
  for (auto _ : state) benchmark::DoNotOptimize(ScoreSkier(motion, EvaluationOptions()));
}

BENCHMARK(BM_ScoreOneSkier100Frames)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluatePaperLadder)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackingNoiseOneSkier100Frames)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ScoreOneSkierWithNoiseDraws100Frames)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace skiskill

BENCHMARK_MAIN();
