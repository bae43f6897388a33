#include "render/sequence.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "common/error.h"
#include "common/files.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

Trajectory Walk(int frames, double fps) {
  Trajectory trajectory;
  trajectory.values = Eigen::MatrixXd::Zero(frames, kNumDofs);
  for (int i = 0; i < frames; ++i) {
    trajectory.t_s.push_back(i / fps);
    trajectory.values(i, DofIndexOrDie("trunk.tz")) = 0.85;
    trajectory.values(i, DofIndexOrDie("trunk.ty")) = 0.3 * std::sin(i * 0.3);
    trajectory.values(i, DofIndexOrDie("r_lower_leg.ry")) = 0.4 + 0.1 * std::sin(i * 0.5);
  }
  return trajectory;
}

}  // namespace

TEST_CASE("a rendered sequence has docs/contracts.md's folder and files, the same bytes twice",
          "[render]") {
  const BodyModel model = LoadBodyModel(DefaultBodyModelPath());
  Camera camera = DefaultCamera();
  camera.fps = 30;
  const Trajectory truth = Walk(4, 30);
  std::string first_bytes;
  for (int run = 0; run < 2; ++run) {
    const fs::path dir = TestTemp() / ("skiskill_seq_" + std::to_string(run));
    fs::remove_all(dir);
    fs::create_directories(dir);
    SequenceOptions options;
    options.overlay_every = 2;
    RenderSequence(model, camera, RenderOptions(), truth, {}, options, {}, dir);
    CHECK(fs::exists(dir / "frames/000003.png"));
    CHECK(fs::exists(dir / "parts/000003.png"));
    CHECK(fs::exists(dir / "depth/000003.tiff"));
    CHECK(fs::exists(dir / "flow/000002.flo"));
    CHECK_FALSE(fs::exists(dir / "flow/000003.flo"));
    CHECK(fs::exists(dir / "overlay/000002.png"));
    CHECK(ReadCameraJson((dir / "camera.json").string()).fps == 30);
    CHECK(ReadTrajectoryCsv((dir / "truth.csv").string()).values == truth.values);
    const cv::Mat depth = cv::imread((dir / "depth/000000.tiff").string(), cv::IMREAD_UNCHANGED);
    REQUIRE(depth.type() == CV_32FC1);
    double max_depth = 0;
    cv::minMaxLoc(depth, nullptr, &max_depth);
    CHECK(max_depth == Approx(15.1).margin(0.3));
    const cv::Mat flow = cv::readOpticalFlow((dir / "flow/000000.flo").string());
    CHECK(flow.type() == CV_32FC2);
    std::string bytes;
    for (const char* file :
         {"frames/000001.png", "parts/000001.png", "depth/000001.tiff", "flow/000001.flo"}) {
      bytes += ReadFileOrThrow(dir / file);
    }
    if (run == 0)
      first_bytes = bytes;
    else
      CHECK(bytes == first_bytes);
  }
}

TEST_CASE("frames must be uniformly spaced from t = 0", "[render]") {
  Trajectory truth = Walk(5, 30);
  CHECK(FpsOfUniformTrajectory(truth, "t.csv") == Approx(30));
  truth.t_s[3] += 0.01;
  CHECK_THROWS_AS(FpsOfUniformTrajectory(truth, "t.csv"), InputError);
}

TEST_CASE("motion blur averages poses across the shutter", "[render]") {
  const BodyModel model = LoadBodyModel(DefaultBodyModelPath());
  Camera camera = DefaultCamera();
  Trajectory truth = Walk(2, 30);
  // The skier moves sideways at 3 m/s: 0.1 m (10.7 px) a frame.
  for (int i = 0; i < 2; ++i) truth.values(i, DofIndexOrDie("trunk.ty")) = 3.0 * truth.t_s[i];
  const PoseAt pose_at = [&](double t) {
    DofVector q = InterpolateTrajectory(truth, t);
    q[DofIndexOrDie("trunk.ty")] = 3.0 * t;
    return q;
  };
  const fs::path sharp = TestTemp() / "skiskill_sharp", blurred = TestTemp() / "skiskill_blur";
  for (const fs::path& dir : {sharp, blurred}) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  SequenceOptions options;
  options.ground_truth = false;
  RenderSequence(model, camera, RenderOptions(), truth, pose_at, options, {}, sharp);
  options.motion_blur_samples = 8;
  options.shutter_fraction = 1.0;
  RenderSequence(model, camera, RenderOptions(), truth, pose_at, options, {}, blurred);
  const cv::Mat a = cv::imread((sharp / "frames/000000.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat b = cv::imread((blurred / "frames/000000.png").string(), cv::IMREAD_GRAYSCALE);
  REQUIRE(!a.empty());
  cv::Mat dx_a, dx_b;
  cv::Sobel(a, dx_a, CV_32F, 1, 0);
  cv::Sobel(b, dx_b, CV_32F, 1, 0);
  CHECK(cv::norm(dx_b) < 0.8 * cv::norm(dx_a));  // horizontal detail is smeared
  // A pose function that is not the truth at a frame's time would draw blurred frames of another
  // motion than truth.csv's: refused, naming the DOF and the frame.
  const PoseAt lowered = [&](double t) {
    DofVector q = pose_at(t);
    q[DofIndexOrDie("trunk.tz")] -= 0.1;
    return q;
  };
  fs::remove_all(blurred);
  fs::create_directories(blurred);
  CHECK_THROWS_WITH(
      RenderSequence(model, camera, RenderOptions(), truth, lowered, options, {}, blurred),
      Catch::Contains("trunk.tz") && Catch::Contains("frame 0") &&
          Catch::Contains("would not show the truth"));
}
