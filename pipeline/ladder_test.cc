// A ladder's own settings (docs/contracts.md, "ladder"): its tracker: block, read, checked and
// applied, under a sweep's tracker factors.
#include "pipeline/ladder.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/data_dir.h"
#include "common/error.h"
#include "common/files.h"
#include "pipeline/run.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

const fs::path kScenarios = DataDir() / "scenarios/knobs/smoothness";

fs::path WriteLadder(const fs::path& path, const std::string& tracker_block) {
  WriteTestFile(
      path, "name: tracked\nexpected_order: [smooth, jerky]\n" + tracker_block +
                "skiers:\n  - {name: smooth, scenario: " + (kScenarios / "jerk0.yaml").string() +
                "}\n  - {name: jerky, scenario: " + (kScenarios / "jerk4.yaml").string() + "}\n");
  return path;
}

// Frame 0's message in a skier's diagnostics.csv (its `message` column, unquoted: no commas in it).
std::string FrameZeroMessage(const fs::path& skier_dir) {
  const std::string text = ReadFileOrThrow(skier_dir / "diagnostics.csv");
  auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::istringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) out.push_back(cell);
    return out;
  };
  const size_t row = text.find('\n') + 1;
  const std::vector<std::string> header = cells(text.substr(0, row - 1));
  const std::vector<std::string> frame_zero = cells(text.substr(row, text.find('\n', row) - row));
  const size_t column = std::find(header.begin(), header.end(), "message") - header.begin();
  return column < frame_zero.size() ? frame_zero[column] : "";
}

}  // namespace

TEST_CASE("pipeline/ladder_tracker_block_is_read_and_a_bad_one_is_refused_by_name", "[ladder]") {
  const fs::path dir = FreshTestDir("ladder_tracker_block");
  const Ladder plain = LoadLadder(WriteLadder(dir / "plain.yaml", "").string());
  CHECK_FALSE(plain.refine_hand_fit.has_value());
  CHECK_FALSE(plain.brightness.has_value());
  const Ladder refined =
      LoadLadder(WriteLadder(dir / "refined.yaml", "tracker: {refine_hand_fit: true}\n").string());
  REQUIRE(refined.refine_hand_fit.has_value());
  CHECK(*refined.refine_hand_fit);
  CHECK_FALSE(refined.brightness.has_value());
  const Ladder both = LoadLadder(
      WriteLadder(dir / "both.yaml", "tracker: {refine_hand_fit: false, brightness: true}\n")
          .string());
  CHECK_FALSE(*both.refine_hand_fit);
  CHECK(*both.brightness);
  CHECK_FALSE(both.shading.has_value());
  const Ladder shaded =
      LoadLadder(WriteLadder(dir / "shaded.yaml", "tracker: {shading: 2}\n").string());
  REQUIRE(shaded.shading.has_value());
  CHECK(*shaded.shading == 2);
  for (const auto& [block, named] : std::vector<std::pair<std::string, std::string>>{
           {"tracker: {smooth: true}\n", "smooth"},
           {"tracker: {brightness: 3}\n", "brightness"},
           {"tracker: {shading: 3}\n", "shading"},
           {"tracker: {shading: yes}\n", "shading"},
           {"tracker: [1, 2]\n", "tracker"},
           // An empty check would agree with any expected order.
           {"check: []\n", "check lists no preset"}}) {
    const fs::path path = WriteLadder(dir / "bad.yaml", block);
    CHECK_THROWS_WITH(LoadLadder(path.string()),
                      Catch::Contains(path.string()) && Catch::Contains(named));
  }
}

TEST_CASE("pipeline/ladder_tracker_block_reaches_the_tracker_and_a_sweep_factor_overrides_it",
          "[ladder]") {
  const fs::path dir = FreshTestDir("ladder_tracker_run");
  RunRequest request;
  request.figures = false;
  request.jobs = 2;
  request.ladder_path =
      WriteLadder(dir / "ladder.yaml", "tracker: {refine_hand_fit: true}\n").string();
  request.out_dir = (dir / "refined").string();
  const RunReport refined = RunPipeline(request, nullptr);
  CHECK(refined.hand_fit_refined);
  CHECK_FALSE(refined.brightness);
  const nlohmann::json report = nlohmann::json::parse(ReadFileOrThrow(dir / "refined/report.json"));
  CHECK(report["tracker"]["refine_hand_fit"] == true);
  CHECK(report["tracker"]["brightness"] == false);
  // Frame 0's message says what the refinement moved; without it there is no such line.
  CHECK_THAT(FrameZeroMessage(dir / "refined/skiers/smooth"),
             Catch::Contains("refined against the silhouette"));

  request.out_dir = (dir / "overridden").string();
  request.adjust_tracker = [](TrackerOptions* tracker) {
    tracker->refine_initial_pose = false;
    tracker->compensate_brightness = true;
  };
  const RunReport overridden = RunPipeline(request, nullptr);
  CHECK_FALSE(overridden.hand_fit_refined);
  CHECK(overridden.brightness);
  CHECK_THAT(FrameZeroMessage(dir / "overridden/skiers/smooth"),
             !Catch::Contains("refine") && Catch::Contains("hand-fitted pose"));
}
