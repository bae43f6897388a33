// A ladder (docs/contracts.md): skiers, each a scenario or a trajectory CSV, and the order expected
// of them, best first.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "body/body_model.h"
#include "evaluator/evaluator.h"

namespace skiskill {

struct LadderSkier {
  std::string name;
  std::string scenario_path;  // absolute or relative to the working folder; or
  std::string trajectory_path;
  // The skier's own body model file (key `body`, relative to the ladder file), or empty: the run's
  // (--body, else DefaultBodyModelPath()). A ladder may hold skiers of different sizes.
  std::string body_path;
};

struct Ladder {
  std::string name;
  std::string path;
  std::vector<std::string> expected_order;
  std::vector<LadderSkier> skiers;
  // The presets whose ranking must equal expected_order (key `check`; default smoothness and
  // combined, the paper's observer-matching scores).
  std::vector<std::string> check_presets = {"smoothness", "combined"};
  // How its skiers' frames are tracked (key `tracker`), where the ladder says so: as a user of a
  // real clip would (`fit` refines the hand fit; shading wants --brightness). Unset: the run's.
  std::optional<bool>
      refine_hand_fit;             // tracker.refine_hand_fit: TrackerOptions::refine_initial_pose
  std::optional<bool> brightness;  // tracker.brightness: TrackerOptions::compensate_brightness
  // tracker.shading: 0 off, or the shared light's order (TrackerOptions::compensate_shading and
  // shading.order).
  std::optional<int> shading;
};

// Reads and checks a ladder: every skier has a unique name and exactly one of scenario/trajectory,
// whose file exists; expected_order names each skier once. Paths are made relative to the ladder
// file. Throws InputError naming the file, the line and what was wrong.
Ladder LoadLadder(const std::string& path);

// The built-in default ladder: scenarios/paper/ladder.yaml of the data folder (common/data_dir.h).
std::string DefaultLadderPath();

// The body model file a skier is rendered, tracked and generated with: its own `body:`, else
// `run_body` (--body) when not empty, else DefaultBodyModelPath().
std::string SkierBodyPath(const LadderSkier& skier, const std::string& run_body);

// A skier's true motion: the scenario's generated velocities (and positions), or the trajectory
// file's positions differentiated.
SkierMotion TrueMotion(const LadderSkier& skier, const BodyModel& model);

}  // namespace skiskill
