// Scores two synthetic skiers with the installed evaluator: the same slalom motion, one with a
// fast tremor on every DOF. Exit 0 when the smoothness preset ranks the smooth one first.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "evaluator/evaluator.h"

int main() {
  constexpr double kFps = 30;
  constexpr int kFrames = 240;  // 8 s, eight 1 s periods
  std::vector<double> t_s(kFrames);
  Eigen::MatrixXd smooth(kFrames, skiskill::kNumDofs);
  Eigen::MatrixXd jerky(kFrames, skiskill::kNumDofs);
  for (int i = 0; i < kFrames; ++i) {
    t_s[i] = i / kFps;
    for (int d = 0; d < skiskill::kNumDofs; ++d) {
      const double slalom = 0.3 * std::sin(2 * std::numbers::pi * t_s[i] + 0.1 * d);
      smooth(i, d) = slalom;
      jerky(i, d) = slalom + 0.03 * std::sin(2 * std::numbers::pi * 7 * t_s[i]);
    }
  }
  const std::vector<skiskill::SkierMotion> motions = {
      skiskill::MotionFromTrajectory(t_s, smooth, "smooth", "consumer"),
      skiskill::MotionFromTrajectory(t_s, jerky, "jerky", "consumer")};
  const skiskill::EvaluationReport report =
      skiskill::Evaluate(motions, skiskill::EvaluationOptions{});
  const std::vector<std::string>* ranking = skiskill::FindRanking(report, "smoothness");
  if (ranking == nullptr || ranking->size() != 2) {
    std::fprintf(stderr, "consumer: no smoothness ranking of 2 skiers\n");
    return 1;
  }
  std::printf("smoothness ranking: %s > %s\n", (*ranking)[0].c_str(), (*ranking)[1].c_str());
  return (*ranking)[0] == "smooth" ? 0 : 1;
}
