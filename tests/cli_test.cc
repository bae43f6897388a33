// The CLI end to end: exit statuses, messages that name the file, whole-or-nothing output, and the
// evaluator on the scenario library's ground truth.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/dof.h"
#include "common/error.h"
#include "common/files.h"
#include "common/trajectory.h"
#include "pipeline/evaluate.h"
#include "pipeline/ladder.h"
#include "tests/skiskill_process.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// This process's own scratch folder: ctest runs test cases as parallel processes, so every one
// writes under a name no other can have.
// The test process's own folder (tests/temp_folder.h), removed when the process exits.
fs::path ScratchRoot() { return TestTemp() / "cli"; }

// Runs the skiskill binary with `arguments` (a shell fragment) in the test's working folder.
ProcessResult Skiskill(const std::string& arguments, const std::string& environment = "") {
  return RunSkiskill(arguments, fs::current_path(), environment);
}

fs::path Scratch(const std::string& name) {
  const fs::path path = ScratchRoot() / name;
  fs::remove_all(path);
  fs::create_directories(path.parent_path());
  return path;
}

std::string TrajectoryText(int rows, double knee = 0.3) {
  std::string text = "t";
  for (std::string_view name : kDofNames) text += "," + std::string(name);
  text += "\n";
  for (int i = 0; i < rows; ++i) {
    std::ostringstream row;
    row << i / 30.0;
    for (int d = 0; d < kNumDofs; ++d) {
      double v = 0;
      if (kDofNames[d] == "trunk.tz") v = 0.85;
      if (kDofNames[d].ends_with("lower_leg.ry")) v = knee;
      row << "," << v;
    }
    text += row.str() + "\n";
  }
  return text;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path path = Scratch(name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST_CASE("render --trajectory writes docs/contracts.md's frames folder", "[cli]") {
  const std::string trajectory = Write("walk.csv", TrajectoryText(3));
  const fs::path out = Scratch("walk_out");
  const ProcessResult r = Skiskill("render --trajectory " + trajectory + " --out " + out.string() +
                                   " --overlay-every 2 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* file : {"camera.json", "truth.csv", "frames/000002.png", "parts/000002.png",
                           "depth/000002.tiff", "flow/000001.flo", "overlay/000000.png"}) {
    CHECK(fs::exists(out / file));
  }
}

TEST_CASE("bad trajectories exit 2, name the file and leave no output folder", "[cli]") {
  std::string missing = TrajectoryText(3);
  missing.replace(missing.find(",trunk.tx"), 9, "");
  for (std::size_t pos = missing.find('\n') + 1; pos < missing.size();
       pos = missing.find('\n', pos) + 1) {
    missing.erase(pos + missing.substr(pos).find(','), 2);  // drop the first value after t
  }
  const struct {
    const char* name;
    std::string text;
    const char* fragment;
  } cases[] = {
      {"missing.csv", missing, "missing column 'trunk.tx'"},
      {"nan.csv", TrajectoryText(3).replace(TrajectoryText(3).rfind("0.85"), 4, "nan"), "finite"},
      {"one_row.csv", TrajectoryText(1), "at least 2 rows"},
      {"hyper.csv", TrajectoryText(3, -0.4), "joint limits"},
  };
  for (const auto& c : cases) {
    const std::string path = Write(c.name, c.text);
    const fs::path out = Scratch(std::string(c.name) + "_out");
    const ProcessResult r =
        Skiskill("render --trajectory " + path + " --out " + out.string() + " --quiet");
    INFO(c.name << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(path) != std::string::npos);
    CHECK(r.err.find(c.fragment) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("no GL context is exit 1 with no output folder", "[cli]") {
  const std::string trajectory = Write("nogl.csv", TrajectoryText(2));
  const fs::path out = Scratch("nogl_out");
  const ProcessResult r = Skiskill(
      "render --trajectory " + trajectory + " --out " + out.string() + " --backend egl --quiet",
      "LIBGL_DRIVERS_PATH=/nonexistent");
  CHECK(r.status == 1);
  CHECK(r.err.find("egl") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("render --max-frames draws the clip's first frames, byte for byte the whole render's",
          "[cli]") {
  const std::string scenario = Write(
      "preview.yaml", "name: preview\nduration_s: 0.3\nfps: 20\ndegrade: {jpeg_quality: 75}\n");
  const fs::path whole = Scratch("preview_whole");
  const fs::path first = Scratch("preview_first");
  REQUIRE(Skiskill("render " + scenario + " --out " + whole.string() + " --quiet").status == 0);
  const ProcessResult r =
      Skiskill("render " + scenario + " --out " + first.string() + " --max-frames 2 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_FALSE(fs::exists(first / "frames/000002.png"));
  for (const char* file :
       {"frames/000000.png", "frames/000001.png", "parts/000001.png", "init.csv", "camera.json"}) {
    INFO(file);
    CHECK(ReadFileOrThrow(first / file) == ReadFileOrThrow(whole / file));
  }
  for (const char* csv : {"truth.csv", "velocity.csv"}) {
    const Trajectory cut = ReadTrajectoryCsv((first / csv).string(), 1);
    const Trajectory all = ReadTrajectoryCsv((whole / csv).string());
    INFO(csv);
    REQUIRE(cut.num_frames() == 2);
    REQUIRE(all.num_frames() > 2);
    CHECK(cut.values == all.values.topRows(2));
  }
  // A trajectory is cut the same way; its frame rate still comes from the whole file.
  const fs::path one = Scratch("preview_one");
  const ProcessResult traj =
      Skiskill("render --trajectory " + Write("walk3.csv", TrajectoryText(3)) + " --out " +
               one.string() + " --max-frames 1 --quiet");
  INFO(traj.err);
  REQUIRE(traj.status == 0);
  CHECK(fs::exists(one / "frames/000000.png"));
  CHECK_FALSE(fs::exists(one / "frames/000001.png"));
  const ProcessResult negative = Skiskill(
      "render " + scenario + " --out " + Scratch("preview_negative").string() + " --max-frames -1");
  CHECK(negative.status == 2);
  CHECK_FALSE(fs::exists(Scratch("preview_negative")));
}

TEST_CASE("motion blur over a shutter open for an instant draws the sharp frame: truth.csv's pose",
          "[cli]") {
  // Each blurred frame is drawn from the scenario's poses between frames; truth.csv from its
  // frames. They must be one motion (they were not: the blurred skier was drawn without the
  // ground lift, 10 cm below truth.csv's, and 3000 pixels of a frame differed).
  const std::string sharp_yaml = Write("sharp.yaml", "name: sharp\nduration_s: 0.3\nfps: 20\n");
  const std::string blurred_yaml =
      Write("instant.yaml",
            "name: instant\nduration_s: 0.3\nfps: 20\n"
            "degrade: {motion_blur_samples: 8, shutter_fraction: 0.01}\n");
  const fs::path sharp = Scratch("sharp_out"), blurred = Scratch("instant_out");
  for (const auto& [yaml, out] : {std::pair{sharp_yaml, sharp}, std::pair{blurred_yaml, blurred}}) {
    const ProcessResult r =
        Skiskill("render " + yaml + " --out " + out.string() + " --no-ground-truth --quiet");
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  CHECK(ReadFileOrThrow(sharp / "truth.csv") == ReadFileOrThrow(blurred / "truth.csv"));
  for (const char* frame : {"frames/000000.png", "frames/000006.png"}) {
    const cv::Mat a = cv::imread((sharp / frame).string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat b = cv::imread((blurred / frame).string(), cv::IMREAD_GRAYSCALE);
    REQUIRE(!a.empty());
    REQUIRE(a.size() == b.size());
    cv::Mat difference;
    cv::absdiff(a, b, difference);
    INFO(frame);
    // 1.6 ms of motion at most a pixel's edge, and 8 averaged renders' rounding.
    CHECK(cv::countNonZero(difference > 10) < 100);
    CHECK(cv::mean(difference)[0] < 0.1);
  }
}

TEST_CASE("render SCENARIO writes velocity, the resolved scenario and the first pose", "[cli]") {
  const std::string scenario = Write("short.yaml", "name: short\nduration_s: 0.2\nfps: 15\n");
  const fs::path out = Scratch("short_out");
  const ProcessResult r = Skiskill("render " + scenario + " --out " + out.string() + " --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(fs::exists(out / "frames/000003.png"));
  CHECK_FALSE(fs::exists(out / "frames/000004.png"));
  CHECK(fs::exists(out / "velocity.csv"));
  CHECK(fs::exists(out / "init.csv"));
  CHECK(ReadFileOrThrow(out / "scenario.resolved.yaml").find("period_s") != std::string::npos);
  const ProcessResult bad =
      Skiskill("render " + Write("bad.yaml", "fps: 0\n") + " --out " + Scratch("bad_out").string());
  CHECK(bad.status == 2);
  CHECK(bad.err.find("field fps") != std::string::npos);
}

TEST_CASE("the paper ladder's ground truth ranks as expected by smoothness and combined", "[cli]") {
  EvaluateRequest request;
  request.ladder_path = DefaultLadderPath();
  const EvaluationReport report = RunEvaluate(request);
  const std::vector<std::string> expected = {"expert_a", "expert_b", "intermediate", "beginner"};
  CHECK(*FindRanking(report, "smoothness") == expected);
  CHECK(*FindRanking(report, "combined") == expected);
  // And, as in the paper (eq. 13), similarity alone gets the groups right and the order within
  // them wrong.
  CHECK(*FindRanking(report, "similarity") ==
        std::vector<std::string>{"expert_b", "expert_a", "beginner", "intermediate"});
}

TEST_CASE("evaluate takes skiers in command-line order and prints docs/contracts.md's JSON",
          "[cli]") {
  const Ladder ladder = LoadLadder(DefaultLadderPath());
  std::string arguments = "evaluate";
  for (const LadderSkier& skier : ladder.skiers) {
    const fs::path out = Scratch(skier.name + "_truth");
    REQUIRE(Skiskill("render " + skier.scenario_path + " --out " + out.string() +
                     " --no-ground-truth --quiet")
                .status == 0);
    arguments += " --velocity " + (out / "velocity.csv").string() + " --name " + skier.name;
  }
  arguments += " --expected-order expert_a expert_b intermediate beginner";
  const ProcessResult r = Skiskill(arguments);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json json = nlohmann::json::parse(r.out);
  CHECK(json["skiers"].size() == 4);
  CHECK(json["skiers"][0]["name"] == "expert_a");
  CHECK(json["ranking"]["combined"][0] == "expert_a");
  CHECK(json["agreement"]["combined"]["kendall_tau"] == 1.0);
  const ProcessResult csv = Skiskill(arguments + " --csv");
  CHECK(csv.out.substr(0, 4) == "name");
  CHECK(Skiskill("evaluate --velocity /nonexistent.csv").status == 2);
  CHECK(Skiskill("evaluate --bogus").status == 2);
  // Smoother and noise-draw settings that no smoother can use are refused by name, not used.
  for (const std::string bad :
       {"--accel-sigma 0", "--accel-sigma-m -1", "--accel-sigma nan", "--accel-sigma 1e300",
        "--noise-se-scale 0", "--noise-se-scale 1e300", "--noise-correlation 1",
        "--noise-correlation nan", "--min-velocity-gain 0", "--pool-periods -1"}) {
    const ProcessResult refused = Skiskill(arguments + " " + bad);
    INFO(bad << ": " << refused.err);
    CHECK(refused.status == 2);
    CHECK(refused.out.empty());
    CHECK((refused.err.find("smoother options") != std::string::npos ||
           refused.err.find("noise draw options") != std::string::npos ||
           refused.err.find("evaluation options: min_velocity_gain") != std::string::npos ||
           refused.err.find("evaluation options: pool_min_periods") != std::string::npos));
  }
}

TEST_CASE("a ladder with a missing file, duplicate names or an unknown expected skier is refused",
          "[cli]") {
  const std::string scenario = Write("l_a.yaml", "name: a\n");
  auto expect = [&](const std::string& text, const std::string& fragment) {
    const std::string path = Write("ladder.yaml", text);
    try {
      LoadLadder(path);
      FAIL("expected an error with " << fragment);
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
  };
  expect("skiers:\n  - {name: a, scenario: nowhere.yaml}\n", "no such file");
  expect("skiers:\n  - {name: a, scenario: l_a.yaml}\n  - {name: a, scenario: l_a.yaml}\n",
         "duplicate skier name 'a'");
  expect("expected_order: [a, b]\nskiers:\n  - {name: a, scenario: l_a.yaml}\n",
         "unknown skier 'b'");
}

TEST_CASE("run exits 0 for a ladder that only ranks and 3 when a ranking disagrees", "[cli]") {
  const std::string smooth = Write("rank_smooth.yaml", "name: smooth\nduration_s: 2.0\n");
  const std::string jerky =
      Write("rank_jerky.yaml",
            "name: jerky\nduration_s: 2.0\njerkiness:\n  hesitation: {depth: 0.8}\n"
            "  extra_harmonics: [{order: 5, amplitude: 0.2}]\n");
  const std::string only_ranks = Write("rank_only.yaml",
                                       "skiers:\n  - {name: smooth, scenario: rank_smooth.yaml}\n"
                                       "  - {name: jerky, scenario: rank_jerky.yaml}\n");
  CHECK(Skiskill("run " + only_ranks + " --out " + Scratch("rank_only_out").string() +
                 " --no-figures --quiet")
            .status == 0);
  const std::string wrong = Write("rank_wrong.yaml",
                                  "expected_order: [jerky, smooth]\nskiers:\n"
                                  "  - {name: smooth, scenario: rank_smooth.yaml}\n"
                                  "  - {name: jerky, scenario: rank_jerky.yaml}\n");
  const fs::path out = Scratch("rank_wrong_out");
  CHECK(Skiskill("run " + wrong + " --out " + out.string() + " --no-figures --quiet").status == 3);
  CHECK(fs::exists(out / "report.json"));  // the pipeline ran: its report is kept
}

TEST_CASE("run keeps going past a lost skier: the others are ranked, the report says why, exit 1",
          "[cli]") {
  Write("lost_smooth.yaml", "name: smooth\nduration_s: 2.0\nfps: 15\n");
  Write("lost_jerky.yaml",
        "name: jerky\nduration_s: 2.0\nfps: 15\njerkiness:\n  hesitation: {depth: 0.8}\n"
        "  extra_harmonics: [{order: 5, amplitude: 0.2}]\n");
  // Swings 5 m to each side: out of the picture within the first second.
  Write("lost_gone.yaml", "name: gone\nduration_s: 2.0\nfps: 15\nslalom: {amplitude_m: 5}\n");
  const std::string ladder = Write("lost_ladder.yaml",
                                   "expected_order: [smooth, jerky, gone]\nskiers:\n"
                                   "  - {name: smooth, scenario: lost_smooth.yaml}\n"
                                   "  - {name: jerky, scenario: lost_jerky.yaml}\n"
                                   "  - {name: gone, scenario: lost_gone.yaml}\n");
  const fs::path out = Scratch("lost_out");
  const ProcessResult r =
      Skiskill("run " + ladder + " --out " + out.string() + " --no-figures --quiet --jobs 2");
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(r.err.find("lost for gone") != std::string::npos);
  const nlohmann::json report = nlohmann::json::parse(ReadFileOrThrow(out / "report.json"));
  CHECK(report["complete"] == false);
  CHECK(report["lost"] == nlohmann::json::array({"gone"}));
  CHECK(report["ranking"]["combined"] == nlohmann::json::array({"smooth", "jerky"}));
  CHECK(report["agrees_with_expected_order"] == true);  // on the skiers that were tracked
  bool found = false;
  for (const auto& skier : report["tracking"]) {
    // Every skier says what frame 0's silhouette could not check (the frontal view: the knees).
    const nlohmann::json& undetermined = skier["undetermined_by_silhouette"];
    CHECK(std::find(undetermined.begin(), undetermined.end(), "r_lower_leg.ry") !=
          undetermined.end());
    if (skier["name"] != "gone") continue;
    found = true;
    CHECK(skier["status"] == "lost");
    CHECK(skier["frames"].get<int>() < skier["frames_total"].get<int>());
    CHECK(skier["message"].get<std::string>().find("lost") != std::string::npos);
    CHECK(skier["min_velocity_correlation"].is_null());
  }
  CHECK(found);
  CHECK(report["truth"]["ranking"]["combined"].size() == 3);  // the truth of every skier
}

TEST_CASE("evaluate refuses absurd positions naming the file and column, never ranks them best",
          "[cli]") {
  std::string text = TrajectoryText(60);
  // Row 20's r_upper_leg.rx: 1e200 (squared, it overflows to inf).
  size_t row = 0;
  for (int i = 0; i < 21; ++i) row = text.find('\n', row) + 1;
  size_t column = row;
  const int index = 1 + static_cast<int>(DofIndexOrDie("r_upper_leg.rx"));
  for (int c = 0; c < index; ++c) column = text.find(',', column) + 1;
  text.replace(column, text.find(',', column) - column, "1e200");
  const std::string path = Write("huge.csv", text);
  const ProcessResult r = Skiskill("evaluate --trajectory " + path);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(r.err.find(path) != std::string::npos);
  CHECK(r.err.find("column r_upper_leg.rx") != std::string::npos);
}

TEST_CASE("a bad SKISKILL_GL_BACKEND is exit 2 naming the variable, never an abort", "[cli]") {
  const ProcessResult result = Skiskill("--version", "SKISKILL_GL_BACKEND=foo");
  CHECK(result.status == 2);
  CHECK_THAT(result.err, Catch::Contains("SKISKILL_GL_BACKEND") && Catch::Contains("'foo'"));
}

TEST_CASE("a scenario past the work budget is refused before any work, and --force runs it",
          "[cli]") {
  // 600 s at 1000 fps of 8192 x 8192 px: about 70 hours.
  const std::string scenario = Write(
      "huge.yaml", "name: huge\nduration_s: 600\nfps: 1000\nrender: {width: 8192, height: 8192}\n");
  const fs::path out = Scratch("huge_out");
  const ProcessResult r = Skiskill("render " + scenario + " --out " + out.string() + " --quiet");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(scenario) && Catch::Contains("--force"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("a sweep cell that makes a scenario invalid fails naming the key, and the sweep exits 1",
          "[cli]") {
  // The camera moved onto the point it looks at.
  const std::string sweep =
      Write("camera_sweep.yaml", "ladder: " + std::string(SKISKILL_SOURCE_DIR) +
                                     "/scenarios/knobs/pairs/smoothness.yaml\n"
                                     "cells:\n  - {camera_x_m: 0}\n");
  const fs::path out = Scratch("camera_sweep_out");
  const ProcessResult r =
      Skiskill("sweep " + sweep + " --out " + out.string() + " --no-figures --quiet");
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("c000") && Catch::Contains("camera"));
  const nlohmann::json summary = nlohmann::json::parse(ReadFileOrThrow(out / "summary.json"));
  CHECK(summary["cells_failed"] == 1);
}

TEST_CASE("run names the neighbours whose order may be wrong, and a wrong one is among them",
          "[cli]") {
  // The paper ladder small (320 x 240) in a plain suit (texture contrast 5 grey): today the
  // combined ranking from pixels puts the intermediate before expert B (the plain suit at 640 x 480
  // alone ranks right since the synthetic skiers stand on the snow). Whatever the tracker gets
  // wrong, a wrong neighbour order must not be stated as near-certain, unless the run says that the
  // order rests on weak tracks, whose probabilities are not calibrated.
  std::string skiers;
  for (const char* name : {"expert_a", "expert_b", "intermediate", "beginner"}) {
    const std::string text = ReadFileOrThrow(fs::path(SKISKILL_SOURCE_DIR) / "scenarios/paper" /
                                             (std::string(name) + ".yaml"));
    Write(
        std::string("plain/") + name + ".yaml",
        text + "\nrender: {width: 320, height: 240, focal_px: 800, texture: {contrast_grey: 5}}\n");
    skiers += "  - {name: " + std::string(name) + ", scenario: " + name + ".yaml}\n";
  }
  const std::string ladder =
      Write("plain/ladder.yaml",
            "expected_order: [expert_a, expert_b, intermediate, beginner]\nskiers:\n" + skiers);
  const fs::path out = Scratch("plain_out");
  const ProcessResult r = Skiskill("run " + ladder + " --out " + out.string() + " --no-figures");
  INFO(r.err);
  const nlohmann::json report = nlohmann::json::parse(ReadFileOrThrow(out / "report.json"));
  const std::vector<std::string> expected = report["expected_order"];
  int wrong = 0;
  for (const auto& order : report["order_probability"]["combined"]) {
    const auto better = std::find(expected.begin(), expected.end(), order["better"]);
    const auto worse = std::find(expected.begin(), expected.end(), order["worse"]);
    if (better < worse) continue;  // right in the truth
    ++wrong;
    INFO(order.dump());
    const std::string named = "combined: " + order["better"].get<std::string>() + " before " +
                              order["worse"].get<std::string>();
    if (order["probability"].get<double>() < 0.9) {
      CHECK(r.err.find(named) != std::string::npos);  // listed among those that may be wrong
    } else {
      // Stated as likely: only on weak tracks, and the run says that any such order may be wrong.
      CHECK(order["rests_on_weak_track"].get<bool>());
      CHECK(r.err.find("every order rests on weak tracks, where its probability is not "
                       "calibrated: any of them may be wrong") != std::string::npos);
    }
  }
  // The condition ranks wrong today; if the tracker learns to rank it right, pick a harder one.
  CHECK(wrong >= 1);
  CHECK(r.status == 3);  // the ranking disagreed with the expected order
}

TEST_CASE("track says when the suit is too plain to track and makes frame 0 weak", "[cli]") {
  // Expert A for half a second in a plain suit (texture contrast 5 grey): on it the knees drift
  // with every frame "ok" (docs/tracker.md, "A suit too plain to track").
  std::string text =
      ReadFileOrThrow(fs::path(SKISKILL_SOURCE_DIR) / "scenarios/paper" / "expert_a.yaml");
  const std::string duration = "duration_s: 2.9";
  REQUIRE(text.find(duration) != std::string::npos);
  text.replace(text.find(duration), duration.size(), "duration_s: 0.5");
  const std::string scenario =
      Write("plain_suit/expert_a.yaml", text + "\nrender: {texture: {contrast_grey: 5}}\n");
  const fs::path frames = Scratch("plain_suit_frames"), track = Scratch("plain_suit_track");
  const ProcessResult rendered =
      Skiskill("render " + scenario + " --out " + frames.string() + " --quiet");
  INFO(rendered.err);
  REQUIRE(rendered.status == 0);
  const ProcessResult r = Skiskill("track " + frames.string() + " --init " +
                                   (frames / "init.csv").string() + " --out " + track.string());
  INFO(r.err);
  CHECK(r.status == 0);  // weak, not lost: the track is written, and says what it is worth
  CHECK_THAT(r.err, Catch::Contains("the suit is too plain (its texture 4."));
  const std::string diagnostics = ReadFileOrThrow(track / "diagnostics.csv");
  CHECK_THAT(diagnostics, Catch::Contains("\n0,0,weak,"));
}
