// skiskill fit's pose helpers against hand-computed geometry, and the headless command end to end.
#include "pipeline/fit.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/trajectory.h"
#include "tests/skiskill_process.h"
#include "tests/temp_folder.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A frames folder of a few frames (rendered once per test process).
const fs::path& Clip() {
  static const fs::path dir = [] {
    const fs::path root = FreshTestDir("fit_clip");
    WriteTestFile(root / "clip.yaml", "name: fit_clip\nduration_s: 0.1\nfps: 30\nseed: 5\n");
    const ProcessResult r = RunSkiskill("render clip.yaml --out clip --quiet", root);
    INFO(r.err);
    REQUIRE(r.status == 0);
    return root / "clip";
  }();
  return dir;
}

}  // namespace

TEST_CASE("fit: the rough pose stands on the snow, facing its heading", "[fit]") {
  const BodyModel& model = DefaultModelForTests();
  const DofVector q = RoughPose(model, -5, 0.3, 30 * kPi / 180);
  CHECK(q[0] == -5);
  CHECK(q[1] == 0.3);
  CHECK(q[5] == Approx(30 * kPi / 180).epsilon(1e-12));
  for (int d = 6; d < kNumDofs; ++d) CHECK(q[d] == 0);
  BodyData data;
  ForwardKinematics(model, q, &data);
  double lowest = 1e9;
  for (int part = 0; part < kNumParts; ++part) {
    for (const Eigen::Vector3f& v : model.meshes[part].positions_in_part)
      lowest = std::min(lowest, (data.world_from_part[part] * v.cast<double>()).z());
  }
  CHECK(std::abs(lowest) < 1e-6);  // on the snow, not in it or above it
}

TEST_CASE("fit: moving the pelvis moves its image by the pixels asked, and depth keeps it",
          "[fit]") {
  const BodyModel& model = DefaultModelForTests();
  FitSession session(model, OpenFrames(Clip().string(), ""), DefaultGlBackend());
  const Camera& camera = session.camera();
  const DofVector start = RoughPose(model, -5, 0, 0);
  const Eigen::Vector2d pixel = camera.Project(start.head<3>());
  const DofVector moved = session.MovePelvis(start, 12, -7, 0);
  CHECK((camera.Project(moved.head<3>()) - (pixel + Eigen::Vector2d(12, -7))).norm() < 1e-9);
  CHECK((camera.cam_from_world * moved.head<3>()).z() ==
        Approx((camera.cam_from_world * start.head<3>()).z()).epsilon(1e-12));
  const DofVector deeper = session.MovePelvis(start, 0, 0, 2.0);
  CHECK((camera.Project(deeper.head<3>()) - pixel).norm() < 1e-9);
  CHECK((deeper.head<3>() - camera.CentreInWorld()).norm() ==
        Approx((start.head<3>() - camera.CentreInWorld()).norm() + 2.0).epsilon(1e-12));
  for (int d = 3; d < kNumDofs; ++d) CHECK(moved[d] == start[d]);
  // The overlay is a PNG of the frame's size.
  const std::vector<unsigned char> png = session.OverlayPng(0, start);
  REQUIRE(png.size() > 8);
  CHECK(png[1] == 'P');
  CHECK(png[2] == 'N');
  CHECK_THROWS_AS(session.Frame(99), InputError);
}

TEST_CASE("fit: a pose from the page is 22 finite numbers within the limits", "[fit]") {
  const BodyModel& model = DefaultModelForTests();
  std::string zero = "0";
  for (int d = 1; d < kNumDofs; ++d) zero += ",0";
  CHECK(ParsePose(zero, model) == DofVector::Zero());
  auto expect = [&](const std::string& text, const std::string& fragment) {
    try {
      ParsePose(text, model);
      FAIL("expected an error for " << text);
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
  };
  expect("0,0", "22 comma-separated numbers");
  expect(zero + ",0", "22 comma-separated numbers");
  expect("nan" + zero.substr(1), "trunk.tx: \"nan\" is not a finite number");
  expect("1e999" + zero.substr(1), "is not a finite number");
  expect("0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,9,0,0,0,0", "r_lower_leg.ry is outside its limits");
}

TEST_CASE("fit: headless writes init.csv and fit.json, and bad input writes nothing", "[fit]") {
  const fs::path dir = FreshTestDir("fit_headless");
  const std::string clip = Clip().string();
  const ProcessResult r = RunSkiskill("fit '" + clip + "' --out fitted --rough -5,0.2,10", dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Trajectory init = ReadTrajectoryCsv((dir / "fitted" / "init.csv").string(), 1);
  REQUIRE(init.num_frames() == 1);
  CHECK(init.values(0, 1) == 0.2);
  CHECK(init.values(0, 5) == Approx(10 * kPi / 180).epsilon(1e-12));
  std::ifstream in(dir / "fitted" / "fit.json");
  const nlohmann::json fit = nlohmann::json::parse(in);
  CHECK(fit["frame"] == 0);
  CHECK(fit["pose"]["trunk.ty"] == 0.2);

  const struct {
    std::string arguments, message;
  } cases[] = {
      {"fit '" + clip + "' --out o", "a start is needed"},
      {"fit '" + clip + "' --out o --rough 1,2,3 --init fitted/init.csv", "not both"},
      {"fit '" + clip + "' --out o --rough 1,2,3 --frame 50", "past the clip's end"},
      {"fit '" + clip + "' --out o --rough 1,2", "--rough"},
      {"fit missing_clip --out o --rough 1,2,3", "missing_clip"},
      {"fit '" + clip + "' --out '" + clip + "' --rough 1,2,3", "--out"},
  };
  for (const auto& c : cases) {
    const ProcessResult bad = RunSkiskill(c.arguments, dir);
    INFO(c.arguments << "\n" << bad.err);
    CHECK(bad.status == 2);
    CHECK(bad.err.find(c.message) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "o"));
  }
}
