// Ladder reader (LoadLadder). The input is written into a copy of scenarios/knobs/smoothness/, so
// the seeds' skier paths (jerk0.yaml, ../smoothness/jerk4.yaml, ...) exist.
#include "fuzz/fuzz_support.h"
#include "pipeline/ladder.h"

using namespace skiskill;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      fuzz::WriteInput("scenarios/knobs/smoothness/fuzz_ladder.yaml", fuzz::AsText(data, size));
  Ladder ladder;
  if (!fuzz::Expected([&] { ladder = LoadLadder(path); })) return 0;
  if (ladder.skiers.empty()) fuzz::Fail("LoadLadder returned a ladder without skiers");
  for (const LadderSkier& skier : ladder.skiers) {
    if (skier.name.empty()) fuzz::Fail("LoadLadder returned a skier without a name");
    if (skier.scenario_path.empty() == skier.trajectory_path.empty())
      fuzz::Fail("LoadLadder returned a skier without exactly one of scenario/trajectory");
  }
  return 0;
}
