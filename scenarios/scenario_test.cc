#include "scenarios/scenario.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "common/error.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

std::string WriteScenario(const std::string& text) {
  static int counter = 0;
  const fs::path path =
      fs::temp_directory_path() / ("skiskill_scenario_" + std::to_string(counter++) + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

void ExpectError(const std::string& text, const std::string& fragment) {
  const std::string path = WriteScenario(text);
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
  const Scenario s = LoadScenario(WriteScenario(R"(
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
  ExpectError("slalom:\n  period: 2\n",
              "line 2, field slalom.period: unknown key (allowed here: period_s");
  ExpectError("fps: fast\n", "line 1, field fps: expected a number in [1, 1000]");
  ExpectError("fps: 0\n", "expected a number in [1, 1000], found 0");
  ExpectError("dofs:\n  knee: {mean: 1}\n", "unknown DOF 'knee'");
  ExpectError("arms: flapping\n", "expected one of quiet, moving");
  ExpectError("jerkiness:\n  tremor: {low_hz: 9, high_hz: 3}\n", "high_hz must be at least low_hz");
  ExpectError("degrade: {jpeg_quality: 101}\n", "field degrade.jpeg_quality");
  ExpectError("render: {camera_position_m: [1, 2]}\n", "expected a list of 3 numbers");
  ExpectError("fps: [\n", "not valid YAML");
}

TEST_CASE("the resolved scenario reads back to the same scenario", "[scenarios]") {
  Scenario s = DefaultScenario();
  s.name = "round";
  s.jerkiness.extra_harmonics = {{5, 0.1, 0.3}};
  s.jerkiness.tremor.rms_rad = 0.01;
  s.init_error.offsets[DofIndexOrDie("trunk.rz")] = 0.05;
  s.degrade.noise_sigma_grey = 3;
  const std::string text = ScenarioToYaml(s);
  const Scenario read = LoadScenario(WriteScenario(text));
  CHECK(ScenarioToYaml(read) == text);
  CHECK(read.init_error.offsets[DofIndexOrDie("trunk.rz")] == 0.05);
}
