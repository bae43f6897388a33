#include "scenarios/scenario.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <climits>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/world.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

std::string WriteScenario(const fs::path& dir, const std::string& text,
                          const std::string& name = "scenario.yaml") {
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

void ExpectError(const fs::path& dir, const std::string& text, const std::string& fragment) {
  const std::string path = WriteScenario(dir, text);
  try {
    LoadScenario(path);
    FAIL("expected an InputError containing '" << fragment << "'");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    CHECK(e.file() == path);
  }
}

}  // namespace

TEST_CASE("a scenario file overrides the defaults it names", "[scenarios]") {
  const Scenario s = LoadScenario(WriteScenario(FreshTestDir("scenario_overrides"), R"(
name: lagging
fps: 25
slalom: {period_s: 2.0}
asymmetry: {phase_lag_rad: 0.4}
dofs:
  r_lower_leg.ry: {mean: 0.9}
)"));
  CHECK(s.name == "lagging");
  CHECK(s.fps == 25);
  CHECK(s.slalom.period_s == 2.0);
  CHECK(s.slalom.speed_mps == DefaultScenario().slalom.speed_mps);
  CHECK(s.asymmetry.phase_lag_rad == 0.4);
  CHECK(s.dofs[DofIndexOrDie("r_lower_leg.ry")].mean == 0.9);
  // The harmonics not named keep their defaults.
  CHECK(s.dofs[DofIndexOrDie("r_lower_leg.ry")].harmonics.size() == 1);
}

TEST_CASE("unknown keys, wrong types and out-of-range values name file, line and what is allowed",
          "[scenarios]") {
  const fs::path dir = FreshTestDir("scenario_bad_keys");
  ExpectError(dir, "slalom:\n  period: 2\n",
              "line 2, field slalom.period: unknown key (allowed here: period_s");
  ExpectError(dir, "fps: fast\n", "line 1, field fps: expected a number in [1, 1000]");
  ExpectError(dir, "fps: 0\n", "expected a number in [1, 1000], found 0");
  ExpectError(dir, "dofs:\n  knee: {mean: 1}\n", "unknown DOF 'knee'");
  ExpectError(dir, "arms: flapping\n", "expected one of quiet, moving");
  ExpectError(dir, "jerkiness:\n  tremor: {low_hz: 9, high_hz: 3}\n",
              "high_hz must be at least low_hz");
  ExpectError(dir, "degrade: {jpeg_quality: 101}\n", "field degrade.jpeg_quality");
  ExpectError(dir, "render: {camera_position_m: [1, 2]}\n", "expected a list of 3 numbers");
  ExpectError(dir, "fps: [\n", "not valid YAML");
}

TEST_CASE("the resolved scenario reads back to the same scenario", "[scenarios]") {
  Scenario s = DefaultScenario();
  s.name = "round";
  s.jerkiness.extra_harmonics = {{5, 0.1, 0.3}};
  s.jerkiness.tremor.rms_rad = 0.01;
  s.init_error.offsets[DofIndexOrDie("trunk.rz")] = 0.05;
  s.degrade.noise_sigma_grey = 3;
  const std::string text = ScenarioToYaml(s);
  const Scenario read = LoadScenario(WriteScenario(FreshTestDir("scenario_resolved"), text));
  CHECK(ScenarioToYaml(read) == text);
  CHECK(read.init_error.offsets[DofIndexOrDie("trunk.rz")] == 0.05);
}

TEST_CASE("a camera looking at itself or straight down is refused naming the key", "[scenarios]") {
  const fs::path dir = FreshTestDir("scenario_camera");
  ExpectError(dir, "render:\n  camera_position_m: [3, 0, 1]\n  camera_look_at_m: [3, 0, 1]\n",
              "line 3, field render.camera_look_at_m: the camera looks at its own position");
  ExpectError(dir, "render:\n  camera_position_m: [0, 0, 10]\n  camera_look_at_m: [0, 0, 0.9]\n",
              "line 3, field render.camera_look_at_m: the camera looks straight up or down");
  ExpectError(dir, "render: {camera_position_m: [0, 0, -5]}\n", "looks straight up or down");
  // Steep but not vertical is a camera.
  CHECK_NOTHROW(LoadScenario(WriteScenario(
      dir, "render: {camera_position_m: [0.5, 0, 10], camera_look_at_m: [0, 0, 0.9]}\n",
      "ok.yaml")));
}

TEST_CASE("tremor at or above the Nyquist frequency of the frames is refused", "[scenarios]") {
  const fs::path dir = FreshTestDir("scenario_nyquist");
  ExpectError(dir, "fps: 12\njerkiness:\n  tremor: {rms_rad: 0.01, low_hz: 3, high_hz: 8}\n",
              "line 3, field jerkiness.tremor.high_hz: tremor up to 8 Hz is above the Nyquist "
              "frequency 6 Hz");
  // frame_step lowers the frame rate the motion is sampled at.
  ExpectError(dir, "jerkiness: {tremor: {rms_m: 0.001}}\ndegrade: {frame_step: 2}\n",
              "above the Nyquist frequency 7.5 Hz");
  // No tremor, no aliasing: the default band does not matter at a low frame rate.
  CHECK(LoadScenario(WriteScenario(dir, "fps: 12\n", "ok.yaml")).fps == 12);
  CHECK(LoadScenario(WriteScenario(dir, "jerkiness: {tremor: {rms_rad: 0.01}}\n", "ok2.yaml"))
            .jerkiness.tremor.high_hz == 8);
}

TEST_CASE("every numeric key is bounded, frame_step included", "[scenarios]") {
  const fs::path dir = FreshTestDir("scenario_bounds");
  ExpectError(dir, "degrade: {frame_step: 0}\n",
              "line 1, field degrade.frame_step: expected a whole number in [1, 100], found 0");
  ExpectError(dir, "degrade: {seed: -1}\n", "field degrade.seed: expected a whole number in [0, ");
  ExpectError(dir, "render: {texture: {seed: 2000000000}}\n", "field render.texture.seed");
  ExpectError(dir, "init_error: {offsets: {trunk.rz: 2}}\n", "expected a number in [-1, 1]");
  ExpectError(dir, "duration_s: 0.01\n", "field duration_s: expected a number in [0.1, 600]");
  ExpectError(dir, "render: {width: 320, focal_px: 20000}\n",
              "line 1, field render.focal_px: expected 0 (1600 x width / 640) or a focal length "
              "in [16, 16000] px");
  // A scenario changed in code (a sweep cell) is checked the same way, without overflow.
  Scenario s = DefaultScenario();
  s.path = "sweep.yaml";
  s.degrade.frame_step = 0;
  CHECK(s.NumFrames() == INT_MAX);
  CHECK_THROWS_WITH(CheckScenario(s), Catch::Contains("sweep.yaml: field degrade.frame_step"));
  s.degrade.frame_step = 1;
  CHECK_NOTHROW(CheckScenario(s));
  s.render.camera_look_at_m = s.render.camera_position_m;
  CHECK_THROWS_AS(CheckScenario(s), InputError);
}

TEST_CASE("a scenario past the work budget is refused unless forced", "[scenarios]") {
  const fs::path dir = FreshTestDir("scenario_budget");
  const std::string huge = WriteScenario(
      dir, "duration_s: 600\nfps: 1000\nrender: {width: 8192, height: 8192}\n", "huge.yaml");
  try {
    LoadScenario(huge);
    FAIL("a 70-hour scenario was accepted");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(e.file() == huge);
    CHECK_THAT(e.what(), Catch::Contains("600001 frames of 8192x8192 px") &&
                             Catch::Contains("past the limit of 1e+11") &&
                             Catch::Contains("--force"));
  }
  const Scenario forced = LoadScenario(huge, /*force_budget=*/true);
  CHECK(forced.EstimatedWork() == 600001.0 * 8192 * 8192);
  CHECK_THROWS_AS(CheckBudget(forced, false), InputError);
  CHECK_NOTHROW(CheckBudget(forced, true));
  // Motion blur samples multiply the work.
  Scenario blurred = DefaultScenario();
  blurred.degrade.motion_blur_samples = 4;
  CHECK(blurred.EstimatedWork() == 4.0 * blurred.NumFrames() * 640 * 480);
  // The paper's skiers are far inside it.
  CHECK(DefaultScenario().EstimatedWork() < 1e-3 * kMaxScenarioWork);
}

TEST_CASE("the resolved scenario writes the shortest exact numbers and reads back identical",
          "[scenarios]") {
  const fs::path dir = FreshTestDir("scenario_shortest");
  const std::string path = WriteScenario(dir, R"(
duration_s: 2.9
fps: 29.97
slalom: {period_s: 1.7, speed_mps: 0.1, amplitude_m: 0.33, start_x_m: -4.1}
jerkiness:
  tremor: {rms_rad: 0.003, rms_m: 0.0007, low_hz: 2.2, high_hz: 6.6}
render: {camera_position_m: [14.3, 0.1, 0.7], texture: {feature_size_m: 0.023}}
init_error: {sigma_rad: 0.01, offsets: {trunk.rz: 0.05}}
)");
  const Scenario loaded = LoadScenario(path);
  const std::string text = ScenarioToYaml(loaded);
  INFO(text);
  CHECK(text.find("duration_s: 2.9\n") != std::string::npos);
  CHECK(text.find("fps: 29.97\n") != std::string::npos);
  CHECK(text.find("[14.3, 0.1, 0.7]") != std::string::npos);
  CHECK(text.find("99999") == std::string::npos);
  CHECK(text.find("00000") == std::string::npos);
  const Scenario read = LoadScenario(WriteScenario(dir, text, "scenario.resolved.yaml"));
  CHECK(read.duration_s == loaded.duration_s);
  CHECK(read.fps == loaded.fps);
  CHECK(read.slalom.start_x_m == loaded.slalom.start_x_m);
  CHECK(read.jerkiness.tremor.high_hz == loaded.jerkiness.tremor.high_hz);
  CHECK(read.render.camera_position_m == loaded.render.camera_position_m);
  CHECK(read.init_error.offsets == loaded.init_error.offsets);
  for (int d = 0; d < kNumDofs; ++d) {
    CHECK(read.dofs[d].mean == loaded.dofs[d].mean);
    REQUIRE(read.dofs[d].harmonics.size() == loaded.dofs[d].harmonics.size());
    for (size_t k = 0; k < read.dofs[d].harmonics.size(); ++k) {
      CHECK(read.dofs[d].harmonics[k].amplitude == loaded.dofs[d].harmonics[k].amplitude);
      CHECK(read.dofs[d].harmonics[k].phase_rad == loaded.dofs[d].harmonics[k].phase_rad);
    }
  }
  // Shortest round-trip text is one-to-one, so equal text is equal values, bit for bit.
  CHECK(ScenarioToYaml(read) == text);
  // Every scenario of the library survives load, resolve, write, load.
  int scenarios = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(SKISKILL_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (file.find("\nskiers:") != std::string::npos) continue;  // a ladder
    ++scenarios;
    INFO(entry.path());
    const Scenario library = LoadScenario(entry.path().string());
    const std::string resolved = ScenarioToYaml(library);
    CHECK(ScenarioToYaml(LoadScenario(WriteScenario(dir, resolved, "library.yaml"))) == resolved);
  }
  CHECK(scenarios >= 20);
}

TEST_CASE("a skier starts on the snow plane: start_x_m within common/world.h's slope",
          "[scenarios]") {
  const fs::path dir = FreshTestDir("scenario_start_on_slope");
  for (double x : {kSlopeFarX_m, kSlopeNearX_m}) {
    const std::string text = "slalom: {start_x_m: " + std::to_string(x) + "}\n";
    CHECK(LoadScenario(WriteScenario(dir, text)).slalom.start_x_m == x);
  }
  for (double x : {kSlopeFarX_m - 1, kSlopeNearX_m + 0.5}) {
    const std::string text = "slalom: {start_x_m: " + std::to_string(x) + "}\n";
    CHECK_THROWS_WITH(LoadScenario(WriteScenario(dir, text)), Catch::Contains("start_x_m"));
  }
}
