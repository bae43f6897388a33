#include "tools/evaluate_command.h"

#include <filesystem>

#include "common/error.h"
#include "tools/ladder.h"

namespace fs = std::filesystem;

namespace skiskill {

EvaluationReport RunEvaluate(const EvaluateRequest& request) {
  std::vector<SkierMotion> motions;
  std::vector<std::string> expected = request.expected_order;
  if (!request.ladder_path.empty()) {
    const Ladder ladder = LoadLadder(request.ladder_path);
    const BodyModel model = LoadBodyModel(DefaultBodyModelPath());
    for (const LadderSkier& skier : ladder.skiers) motions.push_back(TrueMotion(skier, model));
    if (expected.empty()) expected = ladder.expected_order;
  }
  for (const EvaluateInput& input : request.inputs) {
    const std::string name = input.name.empty() ? fs::path(input.path).stem().string() : input.name;
    motions.push_back(input.is_trajectory ? MotionFromTrajectoryCsv(input.path, name)
                                          : MotionFromVelocityCsv(input.path, name));
  }
  if (motions.empty())
    throw InputError("", "arguments",
                     "nothing to evaluate: give --velocity, --trajectory or --ladder");
  std::optional<Weights> weights;
  if (!request.weights_path.empty()) weights = ReadWeightsFile(request.weights_path);
  return Evaluate(motions, request.options, expected, weights);
}

}  // namespace skiskill
