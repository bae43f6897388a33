// skiskill fit's pose helpers against hand-computed geometry, and the headless command end to end.
#include "pipeline/fit.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "common/error.h"
#include "common/trajectory.h"
#include "tests/skiskill_process.h"
#include "tests/temp_folder.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// A frames folder rendered from a scenario of `duration_s` (its truth beside it); `extra` is more
// of the scenario's YAML.
fs::path RenderClip(const std::string& name, double duration_s, int seed,
                    const std::string& extra = "") {
  const fs::path root = FreshTestDir(name);
  WriteTestFile(root / "clip.yaml", "name: " + name +
                                        "\nduration_s: " + std::to_string(duration_s) +
                                        "\nfps: 30\nseed: " + std::to_string(seed) + "\n" + extra);
  const ProcessResult r = RunSkiskill("render clip.yaml --out clip --quiet", root);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return root / "clip";
}

// A few frames (rendered once per test process): too few for a background.
const fs::path& Clip() {
  static const fs::path dir = RenderClip("fit_clip", 0.1, 5);
  return dir;
}

// A clip long enough for a background (30 frames).
const fs::path& LongClip() {
  static const fs::path dir = RenderClip("fit_long_clip", 1.0, 6);
  return dir;
}

// The height of the model's lowest vertex at pose q, m.
double LowestPointZ(const BodyModel& model, const DofVector& q) {
  BodyData data;
  ForwardKinematics(model, q, &data);
  double lowest = 1e9;
  for (int part = 0; part < kNumParts; ++part) {
    for (const Eigen::Vector3f& v : model.meshes[part].positions_in_part)
      lowest = std::min(lowest, (data.world_from_part[part] * v.cast<double>()).z());
  }
  return lowest;
}

}  // namespace

TEST_CASE("fit: the ski stance is the basic slalom stance, on the snow", "[fit]") {
  const BodyModel& model = DefaultModelForTests();
  const DofVector q = RoughPose(model, -5, 0.3, 0);
  CHECK(q[DofIndexOrDie("r_lower_leg.ry")] == 0.75);  // scenarios' default knee flexion
  CHECK(q[DofIndexOrDie("l_upper_leg.ry")] == -0.55);
  CHECK(q[DofIndexOrDie("trunk.ry")] == 0.25);
  CHECK(q[DofIndexOrDie("trunk.rx")] == 0);
  CHECK(std::abs(LowestPointZ(model, q)) < 1e-6);
  CHECK_THROWS_WITH(RoughPose(model, 0, 0, 0, "crouch"), Catch::Contains("ski or upright"));
}

TEST_CASE("fit: headless refinement pulls a rough start onto the skier", "[fit]") {
  const fs::path dir = FreshTestDir("fit_refine");
  const std::string clip = LongClip().string();
  const Trajectory truth = ReadTrajectoryCsv((LongClip() / "truth.csv").string(), kNumDofs);
  const int ty = DofIndexOrDie("trunk.ty");
  // 0.3 m sideways (about 20 px at this distance: beyond the region term's own reach) and 8 deg
  // of heading off, joints in the ski stance.
  const double start_y = truth.values(0, ty) + 0.3;
  const ProcessResult r =
      RunSkiskill("fit '" + clip + "' --out fitted --rough " + std::to_string(truth.values(0, 0)) +
                      "," + std::to_string(start_y) + "," +
                      std::to_string(truth.values(0, 5) * 180 / std::numbers::pi + 8),
                  dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("refined against frame 0's silhouette") != std::string::npos);
  std::ifstream in(dir / "fitted" / "fit.json");
  const nlohmann::json fit = nlohmann::json::parse(in);
  const double before = fit["refinement"]["silhouette_iou_before"];
  const double after = fit["refinement"]["silhouette_iou_after"];
  INFO("silhouette IoU " << before << " -> " << after);
  CHECK(before < 0.3);
  CHECK(after > 0.7);
  const Trajectory init = ReadTrajectoryCsv((dir / "fitted" / "init.csv").string(), 1);
  const double error_m = std::abs(init.values(0, ty) - truth.values(0, ty));
  INFO("pelvis lateral error after refinement: " << error_m << " m");
  CHECK(error_m < 0.05);
  CHECK(fit["pose"]["trunk.ty"] == init.values(0, ty));
  CHECK(fit["refinement"]["moved"]["trunk.ty"].get<double>() ==
        Approx(init.values(0, ty) - start_y).margin(1e-12));
  // What the silhouette cannot check from this frontal view is named, in fit.json and on stdout:
  // the pelvis's distance and the knees keep the start's values; its height is determined.
  const nlohmann::json& undetermined = fit["refinement"]["undetermined_by_silhouette"];
  auto named = [&](const char* dof) {
    return std::find(undetermined.begin(), undetermined.end(), dof) != undetermined.end();
  };
  CHECK(named("trunk.tx"));
  CHECK(named("r_lower_leg.ry"));
  CHECK_FALSE(named("trunk.tz"));
  CHECK(fit["refinement"]["silhouette_standard_error"]["trunk.tz"].get<double>() < 0.0333);
  CHECK(r.out.find("not determined by the silhouette") != std::string::npos);
  // Whether anything vouches for the fit is said either way (a boolean), and on stdout when not.
  REQUIRE(fit["refinement"]["hand_fit_unverified"].is_boolean());
  CHECK((r.out.find("nothing vouches for this fit") != std::string::npos) ==
        fit["refinement"]["hand_fit_unverified"].get<bool>());

  // No blob near the start (4 m off to the side): refused, nothing written.
  const ProcessResult far =
      RunSkiskill("fit '" + clip + "' --out far --rough " + std::to_string(truth.values(0, 0)) +
                      "," + std::to_string(truth.values(0, ty) + 4) + ",0",
                  dir);
  INFO(far.err);
  CHECK(far.status == 1);
  CHECK(far.err.find("does not agree") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "far"));
  // A clip too short for a background: the refinement cannot see the skier, says so.
  const ProcessResult short_clip =
      RunSkiskill("fit '" + Clip().string() + "' --out short --rough -5,0,0", dir);
  INFO(short_clip.err);
  CHECK(short_clip.status == 2);
  CHECK(short_clip.err.find("too few for a background") != std::string::npos);
  CHECK(short_clip.err.find("--no-refine") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "short"));
}

TEST_CASE(
    "fit: a realistic clip's true first pose keeps its pelvis, and a hand fit's guesses are named",
    "[fit]") {
  // Expert A under the real camera (lighting, a plainer suit, blur, noise, JPEG; 30 frames, the
  // skier crossing 3 m). The shaded trunk stands out less from the dark backdrop than the legs
  // from the snow, and blur widens the mask more where the contrast is higher, so the foreground
  // blob's centroid lies about 5 px below the model's at the true pose. Shifted onto it without
  // checking the IoU, the pelvis moved 5.4 cm (5.2 cm down); with the check 1.6 cm.
  const fs::path dir = FreshTestDir("fit_true_pose");
  const std::string scenario =
      std::string(SKISKILL_SOURCE_DIR) + "/scenarios/realistic/paper/expert_a.yaml";
  const ProcessResult rendered =
      RunSkiskill("render '" + scenario + "' --max-frames 30 --out clip --quiet", dir);
  INFO(rendered.err);
  REQUIRE(rendered.status == 0);
  const ProcessResult r = RunSkiskill("fit clip --init clip/truth.csv --out fitted", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const Trajectory truth = ReadTrajectoryCsv((dir / "clip" / "truth.csv").string(), kNumDofs);
  const Trajectory init = ReadTrajectoryCsv((dir / "fitted" / "init.csv").string(), 1);
  double squared = 0;
  for (int d = 0; d < 3; ++d) squared += std::pow(init.values(0, d) - truth.values(0, d), 2);
  INFO("the refined pelvis is " << std::sqrt(squared) << " m from the truth");
  CHECK(std::sqrt(squared) < 0.03);
  auto moved_unchecked = [&](const std::string& folder) {
    std::ifstream in(dir / folder / "fit.json");
    return nlohmann::json::parse(in)["refinement"]["moved_unchecked"];
  };
  CHECK(moved_unchecked("fitted").empty());  // from the truth nothing unchecked moves far
  // From the clip's hand fit (3 deg, 2 cm off) the limb search swings the left leg to match the
  // silhouette, twisting the hip and bending the knee, which the silhouette cannot check: the
  // refined values there are guesses, and fit says so (track makes frame 0 weak by the same rule).
  const ProcessResult hand = RunSkiskill("fit clip --init clip/init.csv --out hand", dir);
  INFO(hand.out << hand.err);
  REQUIRE(hand.status == 0);
  const nlohmann::json guessed = moved_unchecked("hand");
  CHECK(std::find(guessed.begin(), guessed.end(), "l_upper_leg.rz") != guessed.end());
  CHECK(hand.out.find("their refined values are guesses") != std::string::npos);
}

TEST_CASE("fit: a suit too plain to track is said at fit time, and fit.json says so", "[fit]") {
  // Texture contrast 5 grey: the suit measures about 6 grey SD, under the tracker's 10, and
  // `track` would make frame 0 weak (docs/tracker.md, "A suit too plain to track"). The coach
  // learns it when fitting, not after tracking.
  const fs::path plain =
      RenderClip("fit_plain_clip", 1.0, 6, "render: {texture: {contrast_grey: 5}}\n");
  const fs::path dir = FreshTestDir("fit_plain");
  const ProcessResult r = RunSkiskill(
      "fit '" + plain.string() + "' --out fitted --init '" + (plain / "init.csv").string() + "'",
      dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);  // a fit is written: the pose may be right, the track is what is doubtful
  CHECK(r.out.find("the suit is too plain to track (its texture ") != std::string::npos);
  std::ifstream in(dir / "fitted" / "fit.json");
  const nlohmann::json fit = nlohmann::json::parse(in);
  CHECK(fit["refinement"]["texture_plain"].get<bool>());
  // 6.2 measured (4.2 when the synthetic skier's boots were sunk in the snow): well under 10.
  CHECK(fit["refinement"]["texture_std_grey"].get<double>() == Approx(6.2).margin(1.5));

  // The default suit (contrast 40, about 33 grey SD) is not plain: nothing said.
  const fs::path textured = FreshTestDir("fit_textured");
  const ProcessResult ok = RunSkiskill("fit '" + LongClip().string() + "' --out fitted --init '" +
                                           (LongClip() / "init.csv").string() + "'",
                                       textured);
  INFO(ok.out << ok.err);
  REQUIRE(ok.status == 0);
  CHECK(ok.out.find("too plain") == std::string::npos);
  std::ifstream in_ok(textured / "fitted" / "fit.json");
  const nlohmann::json fit_ok = nlohmann::json::parse(in_ok);
  CHECK_FALSE(fit_ok["refinement"]["texture_plain"].get<bool>());
  CHECK(fit_ok["refinement"]["texture_std_grey"].get<double>() > 20);
}

TEST_CASE("fit: the rough pose stands on the snow, facing its heading", "[fit]") {
  const BodyModel& model = DefaultModelForTests();
  const DofVector q = RoughPose(model, -5, 0.3, 30 * std::numbers::pi / 180, "upright");
  CHECK(q[0] == -5);
  CHECK(q[1] == 0.3);
  CHECK(q[5] == Approx(30 * std::numbers::pi / 180).epsilon(1e-12));
  for (int d = 6; d < kNumDofs; ++d) CHECK(q[d] == 0);
  CHECK(std::abs(LowestPointZ(model, q)) < 1e-6);  // on the snow, not in it or above it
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
  const ProcessResult r =
      RunSkiskill("fit '" + clip + "' --out fitted --rough -5,0.2,10 --no-refine", dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Trajectory init = ReadTrajectoryCsv((dir / "fitted" / "init.csv").string(), 1);
  REQUIRE(init.num_frames() == 1);
  CHECK(init.values(0, 1) == 0.2);
  CHECK(init.values(0, 5) == Approx(10 * std::numbers::pi / 180).epsilon(1e-12));
  std::ifstream in(dir / "fitted" / "fit.json");
  const nlohmann::json fit = nlohmann::json::parse(in);
  CHECK(fit["frame"] == 0);
  CHECK(fit["pose"]["trunk.ty"] == 0.2);
  CHECK_FALSE(fit.contains("refinement"));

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
