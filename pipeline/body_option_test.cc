// --body on run and sweep, and a ladder skier's own body: (docs/contracts.md, "Command line").
#include <catch2/catch.hpp>
#include <filesystem>

#include "common/data_dir.h"
#include "common/error.h"
#include "common/files.h"
#include "common/trajectory.h"
#include "pipeline/ladder.h"
#include "pipeline/run.h"
#include "pipeline/sweep.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// `text` with every `from` replaced by `to`; `from` must occur.
std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  REQUIRE(text.find(from) != std::string::npos);
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// The default body model rewritten into `dir`: its mesh paths made absolute, and `from` replaced
// by `to` (a joint offset, a limit). Generated from skier.yaml, so it follows the default body.
fs::path VariantBody(const fs::path& dir, const std::string& name, const std::string& from,
                     const std::string& to) {
  const fs::path model_dir = fs::path(DefaultBodyModelPath()).parent_path();
  std::string text = ReplaceAll(ReadFileOrThrow(DefaultBodyModelPath()), from, to);
  text = ReplaceAll(text, "mesh: meshes/", "mesh: " + (model_dir / "meshes").string() + "/");
  const fs::path path = dir / (name + ".yaml");
  WriteTestFile(path, text);
  return path;
}

// A trunk that may barely twist: every slalom scenario leaves its limits.
fs::path NarrowBody(const fs::path& dir) {
  return VariantBody(dir, "narrow", "trunk.rz: [-1.2, 1.2]", "trunk.rz: [-0.001, 0.001]");
}

const fs::path kScenarios = DataDir() / "scenarios/knobs/smoothness";

fs::path WriteLadder(const fs::path& path, const std::string& second_skier_body) {
  WriteTestFile(path, "name: bodies\nskiers:\n  - {name: a, scenario: " +
                          (kScenarios / "jerk0.yaml").string() + "}\n  - {name: b, scenario: " +
                          (kScenarios / "jerk4.yaml").string() + second_skier_body + "}\n");
  return path;
}

}  // namespace

TEST_CASE("a ladder skier's body: is relative to the ladder, and a missing one is refused",
          "[body_option]") {
  const fs::path dir = FreshTestDir("body_option_ladder");
  NarrowBody(dir / "bodies");
  const Ladder ladder = LoadLadder(WriteLadder(dir / "ladder.yaml", ", body: bodies/narrow.yaml"));
  CHECK(ladder.skiers[0].body_path.empty());
  CHECK(fs::equivalent(ladder.skiers[1].body_path, dir / "bodies/narrow.yaml"));
  // The skier's own body wins; --body is the body of the others; the default is the last resort.
  CHECK(SkierBodyPath(ladder.skiers[1], "other.yaml") == ladder.skiers[1].body_path);
  CHECK(SkierBodyPath(ladder.skiers[0], "other.yaml") == "other.yaml");
  CHECK(SkierBodyPath(ladder.skiers[0], "") == DefaultBodyModelPath());
  for (const char* bad : {", body: bodies/missing.yaml", ", body: ''"}) {
    const fs::path path = WriteLadder(dir / "bad.yaml", bad);
    CHECK_THROWS_WITH(LoadLadder(path.string()),
                      Catch::Contains(path.string()) && Catch::Contains("body model file"));
  }
}

TEST_CASE("run --body and a ladder's body: reach the generator, before any work", "[body_option]") {
  const fs::path dir = FreshTestDir("body_option_run");
  const fs::path narrow = NarrowBody(dir);
  RunRequest request;
  request.figures = false;
  request.jobs = 1;
  request.out_dir = (dir / "out").string();
  // --body: the first skier already leaves the narrow body's limits.
  request.ladder_path = WriteLadder(dir / "ladder.yaml", "").string();
  request.body_path = narrow.string();
  CHECK_THROWS_WITH(RunPipeline(request, nullptr),
                    Catch::Contains("jerk0.yaml") && Catch::Contains("trunk.rz"));
  // A skier's own body: only skier b is refused; --body for the others stays the default.
  request.body_path.clear();
  request.ladder_path = WriteLadder(dir / "ladder_b.yaml", ", body: " + narrow.string()).string();
  CHECK_THROWS_WITH(RunPipeline(request, nullptr),
                    Catch::Contains("jerk4.yaml") && Catch::Contains("trunk.rz"));
  CHECK_FALSE(fs::exists(dir / "out"));  // no partial output
  request.body_path = (dir / "missing.yaml").string();
  CHECK_THROWS_AS(RunPipeline(request, nullptr), InputError);
}

TEST_CASE("a sweep's cell keys follow the body's content, not its path", "[body_option]") {
  const fs::path dir = FreshTestDir("body_option_sweep");
  const fs::path sweep = dir / "sweep.yaml";
  WriteTestFile(sweep, "name: s\nladder: " + WriteLadder(dir / "ladder.yaml", "").string() +
                           "\ngrid:\n  noise_sigma_grey: [0, 2]\n");
  const fs::path copy = dir / "copy.yaml";
  fs::copy_file(DefaultBodyModelPath(), copy);
  const fs::path longer = VariantBody(dir, "long_legs", "joint_in_parent: [0, 0, -0.42]",
                                      "joint_in_parent: [0, 0, -0.46]");
  auto keys = [&](const std::string& body) {
    std::vector<std::string> found;
    for (const SweepCell& cell : LoadSweep(sweep.string(), body).cells) found.push_back(cell.key);
    return found;
  };
  CHECK(keys(copy.string()) == keys(""));
  CHECK(keys(longer.string()) != keys(""));
  const Sweep with_body = LoadSweep(sweep.string(), longer.string());
  CHECK(std::find(with_body.inputs.begin(), with_body.inputs.end(), longer.string()) !=
        with_body.inputs.end());
}

TEST_CASE("a ladder runs skiers of two sizes, each rendered and tracked with its own body",
          "[body_option]") {
  const fs::path dir = FreshTestDir("body_option_two_sizes");
  const fs::path longer = VariantBody(dir, "long_legs", "joint_in_parent: [0, 0, -0.42]",
                                      "joint_in_parent: [0, 0, -0.46]");
  // The same scenario twice: the bodies are the only difference between the two skiers.
  WriteTestFile(dir / "ladder.yaml",
                "name: two-sizes\nskiers:\n  - {name: average, scenario: " +
                    (kScenarios / "jerk0.yaml").string() + "}\n  - {name: long, scenario: " +
                    (kScenarios / "jerk0.yaml").string() + ", body: " + longer.string() + "}\n");
  RunRequest request;
  request.ladder_path = (dir / "ladder.yaml").string();
  request.out_dir = (dir / "out").string();
  request.figures = false;
  request.keep_frames = true;
  request.jobs = 2;
  const RunReport report = RunPipeline(request, nullptr);
  REQUIRE(report.skiers.size() == 2);
  for (const SkierRun& run : report.skiers) {
    CHECK(run.status == "ok");
    CHECK(run.accuracy.min_evaluated_correlation > 0.9);
  }
  const fs::path skiers = dir / "out/skiers";
  // One motion, two bodies: the same truth but for the lift that puts each on the snow (thighs 4 cm
  // longer, bent: the pelvis up to 4 cm higher), and different pixels.
  const Trajectory average = ReadTrajectoryCsv((skiers / "average/truth.csv").string());
  const Trajectory long_legs = ReadTrajectoryCsv((skiers / "long/truth.csv").string());
  REQUIRE(average.values.rows() == long_legs.values.rows());
  const int tz = DofIndexOrDie("trunk.tz");
  const Eigen::VectorXd lift_difference = long_legs.values.col(tz) - average.values.col(tz);
  CHECK(lift_difference.mean() > 0.025);
  CHECK(lift_difference.mean() < 0.04 + 1e-9);
  CHECK(lift_difference.maxCoeff() - lift_difference.minCoeff() < 1e-6);  // one constant
  for (int d = 0; d < kNumDofs; ++d) {
    if (d == tz) continue;
    INFO(kDofNames[d]);
    CHECK((long_legs.values.col(d) - average.values.col(d)).cwiseAbs().maxCoeff() == 0);
  }
  CHECK(ReadFileOrThrow(skiers / "average/frames_folder/frames/000000.png") !=
        ReadFileOrThrow(skiers / "long/frames_folder/frames/000000.png"));
}
