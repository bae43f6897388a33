#include "pipeline/ladder.h"

#include <algorithm>
#include <filesystem>

#include "common/data_dir.h"
#include "common/error.h"
#include "common/files.h"
#include "common/trajectory.h"
#include "common/yaml_reader.h"
#include "scenarios/generator.h"

namespace fs = std::filesystem;

namespace skiskill {

std::string DefaultLadderPath() {
  return (DataDir() / "scenarios" / "paper" / "ladder.yaml").string();
}

std::string SkierBodyPath(const LadderSkier& skier, const std::string& run_body) {
  if (!skier.body_path.empty()) return skier.body_path;
  return run_body.empty() ? DefaultBodyModelPath() : run_body;
}

Ladder LoadLadder(const std::string& path) {
  const YamlMap root(LoadYamlFile(path), path, "");
  root.AllowOnly({"name", "expected_order", "skiers", "description", "check", "tracker"});
  Ladder ladder;
  ladder.path = path;
  ladder.name = root.String("name", fs::path(path).stem().string());
  for (const YamlMap& item : root.MapList("skiers")) {
    item.AllowOnly({"name", "scenario", "trajectory", "body"});
    LadderSkier skier;
    skier.name = item.String("name", "");
    if (skier.name.empty()) throw InputError(path, item.Where("name"), "every skier needs a name");
    // The name becomes a folder under --out: a name, never a path.
    const bool allowed_characters = std::all_of(skier.name.begin(), skier.name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '.' || c == '-';
    });
    if (!allowed_characters || skier.name == "." || skier.name == ".." || skier.name.size() > 64) {
      throw InputError(path, item.Where("name"),
                       "skier name '" + skier.name +
                           "' is not allowed: use 1 to 64 of A-Z a-z 0-9 _ . - (not '.' or '..'), "
                           "since it names the skier's output folder");
    }
    for (const LadderSkier& other : ladder.skiers) {
      if (other.name == skier.name)
        throw InputError(path, item.Where("name"), "duplicate skier name '" + skier.name + "'");
    }
    const std::string scenario = item.String("scenario", ""),
                      trajectory = item.String("trajectory", "");
    if (scenario.empty() == trajectory.empty()) {
      throw InputError(path, item.Where("name"),
                       "skier '" + skier.name + "' needs exactly one of scenario: or trajectory:");
    }
    const std::string& relative = scenario.empty() ? trajectory : scenario;
    const std::string resolved = ResolveRelativeTo(path, relative);
    if (const std::string problem = RegularFileProblem(resolved); !problem.empty()) {
      throw InputError(
          path, item.Where(scenario.empty() ? "trajectory" : "scenario"),
          "skier '" + skier.name + "': " +
              (problem == kNoSuchFile ? "no such file " + resolved : resolved + ": " + problem));
    }
    (scenario.empty() ? skier.trajectory_path : skier.scenario_path) = resolved;
    const std::string body = item.String("body", "");
    if (item.Has("body")) {
      skier.body_path = ResolveRelativeTo(path, body);
      const std::string problem = body.empty() ? kNoSuchFile : RegularFileProblem(skier.body_path);
      if (!problem.empty()) {
        throw InputError(
            path, item.Where("body"),
            "skier '" + skier.name + "': " +
                (problem == kNoSuchFile ? "no such body model file '" + skier.body_path + "'"
                                        : "body model file '" + skier.body_path + "': " + problem));
      }
    }
    ladder.skiers.push_back(skier);
  }
  if (ladder.skiers.empty()) throw InputError(path, "field skiers", "the ladder lists no skiers");
  if (root.Has("check")) {
    const std::vector<std::string> presets = root.StringList("check");
    ladder.check_presets.clear();
    for (size_t i = 0; i < presets.size(); ++i) {
      const std::string& preset = presets[i];
      if (std::find(kPresetNames.begin(), kPresetNames.end(), preset) == kPresetNames.end()) {
        throw InputError(path, root.ItemWhere("check", i), "unknown preset '" + preset + "'");
      }
      ladder.check_presets.push_back(preset);
    }
    if (ladder.check_presets.empty()) {
      // A run would then agree with any expected order, however wrong: nothing would be checked.
      throw InputError(path, root.Where("check"),
                       "check lists no preset: name the rankings that must come out in "
                       "expected_order (or leave check out for the default ones)");
    }
  }
  if (root.Has("tracker")) {
    const YamlMap tracker = root.Map("tracker");
    tracker.AllowOnly({"refine_hand_fit", "brightness", "shading"});
    if (tracker.Has("refine_hand_fit"))
      ladder.refine_hand_fit = tracker.Boolean("refine_hand_fit", false);
    if (tracker.Has("brightness")) ladder.brightness = tracker.Boolean("brightness", false);
    if (tracker.Has("shading")) ladder.shading = tracker.Integer("shading", 0, 0, 2);
  }
  if (root.Has("expected_order")) {
    const std::vector<std::string> order = root.StringList("expected_order");
    for (size_t i = 0; i < order.size(); ++i) {
      const std::string& name = order[i];
      const bool known = std::any_of(ladder.skiers.begin(), ladder.skiers.end(),
                                     [&](const LadderSkier& s) { return s.name == name; });
      if (!known)
        throw InputError(path, root.ItemWhere("expected_order", i),
                         "names an unknown skier '" + name + "'");
      if (std::find(ladder.expected_order.begin(), ladder.expected_order.end(), name) !=
          ladder.expected_order.end()) {
        throw InputError(path, root.ItemWhere("expected_order", i), "names '" + name + "' twice");
      }
      ladder.expected_order.push_back(name);
    }
    if (ladder.expected_order.size() != ladder.skiers.size()) {
      throw InputError(path, root.Where("expected_order"),
                       "must name every skier of the ladder once");
    }
  }
  return ladder;
}

SkierMotion TrueMotion(const LadderSkier& skier, const BodyModel& model) {
  if (!skier.trajectory_path.empty())
    return MotionFromTrajectoryCsv(skier.trajectory_path, skier.name);
  const Scenario scenario = LoadScenario(skier.scenario_path);
  const GeneratedMotion motion = Generate(scenario, model);
  SkierMotion result;
  result.name = skier.name;
  result.source = skier.scenario_path;
  result.t_s = motion.position.t_s;
  result.velocity = motion.velocity.values;
  result.position = motion.position.values;
  return result;
}

}  // namespace skiskill
