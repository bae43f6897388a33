// The README's "Your own clip" commands, run as written, on a clip made the way a coach's would
// be: a rendered skier encoded to Motion-JPEG, the slalom markers' pixels projected with the true
// camera. Checks that the calibration, the fit, the track and the scores agree with the truth.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "body/camera.h"
#include "common/files.h"
#include "common/trajectory.h"
#include "evaluator/uncertainty.h"
#include "tests/skiskill_process.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// The shell block after the README's "<!-- own-clip" marker.
std::string OwnClipCommands() {
  const std::string readme = ReadFileOrThrow(fs::path(SKISKILL_SOURCE_DIR) / "README.md");
  const size_t marker = readme.find("<!-- own-clip");
  REQUIRE(marker != std::string::npos);
  const size_t open = readme.find("```sh\n", marker);
  REQUIRE(open != std::string::npos);
  const size_t begin = open + 6, end = readme.find("```", begin);
  REQUIRE(end != std::string::npos);
  return readme.substr(begin, end - begin);
}

}  // namespace

TEST_CASE("own_clip: the README's commands calibrate, fit, track and score a filmed skier",
          "[own_clip]") {
  const fs::path dir = FreshTestDir("own_clip");
  // The skier, rendered; then what the coach has: a video and the markers' pixels.
  const ProcessResult render = RunSkiskill(
      "render '" SKISKILL_SOURCE_DIR "/scenarios/paper/expert_a.yaml' --out rendered --quiet", dir);
  INFO(render.err);
  REQUIRE(render.status == 0);
  const Camera camera = ReadCameraJson((dir / "rendered" / "camera.json").string());
  {
    cv::VideoWriter video((dir / "clip.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                          camera.fps, cv::Size(camera.width, camera.height), false);
    REQUIRE(video.isOpened());
    for (int i = 0;; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", i);
      const cv::Mat frame = cv::imread((dir / "rendered" / "frames" / name).string(),
                                       cv::IMREAD_GRAYSCALE);
      if (frame.empty()) break;
      video.write(frame);
    }
  }
  // Markers every 3 m on the line y = 0 from W's origin away from the camera (the README's
  // first marker is the origin), as clicked: to the nearest tenth of a pixel.
  std::ostringstream markers;
  markers << "u,v\n";
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector2d pixel = camera.Project(Eigen::Vector3d(-3.0 * k, 0, 0));
    markers << std::round(pixel.x() * 10) / 10 << "," << std::round(pixel.y() * 10) / 10 << "\n";
  }
  WriteTestFile(dir / "markers.csv", markers.str());

  const ProcessResult run =
      RunShell("set -e\nPATH='" + fs::path(SKISKILL_EXE).parent_path().string() + "':$PATH\n" +
                   OwnClipCommands(),
               dir);
  INFO(run.out << run.err);
  REQUIRE(run.status == 0);

  // The calibration: the true camera.
  const Camera solved = ReadCameraJson((dir / "camera.json").string());
  CHECK(solved.fx == Approx(camera.fx).epsilon(0.01));
  CHECK((solved.CentreInWorld() - camera.CentreInWorld()).norm() < 0.1);
  // The fit: on the skier.
  std::ifstream fit_in(dir / "fit" / "fit.json");
  const nlohmann::json fit = nlohmann::json::parse(fit_in);
  INFO("fit: silhouette IoU " << fit["refinement"]["silhouette_iou_before"] << " -> "
                              << fit["refinement"]["silhouette_iou_after"]);
  CHECK(fit["refinement"]["silhouette_iou_after"].get<double>() > 0.7);
  // The track: whole, every frame ok, and near the truth.
  const Trajectory truth = ReadTrajectoryCsv((dir / "rendered" / "truth.csv").string(), 1);
  const Trajectory track = ReadTrajectoryCsv((dir / "track" / "track.csv").string(), 1);
  REQUIRE(track.num_frames() == truth.num_frames());
  const std::string diagnostics = ReadFileOrThrow(dir / "track" / "diagnostics.csv");
  CHECK(diagnostics.find(",lost,") == std::string::npos);
  double pelvis_error_m = 0;
  for (int i = 0; i < track.num_frames(); ++i) {
    pelvis_error_m = std::max(
        pelvis_error_m, (track.values.row(i).head<2>() - truth.values.row(i).head<2>()).norm());
  }
  INFO("largest pelvis error on the snow: " << pelvis_error_m << " m");
  CHECK(pelvis_error_m < 0.25);
  // The scores: one skier, scored.
  std::ifstream scores_in(dir / "scores.json");
  const nlohmann::json scores = nlohmann::json::parse(scores_in);
  INFO(scores.dump().substr(0, 2000));
  REQUIRE(scores["skiers"].size() == 1);
  CHECK(scores["skiers"][0]["name"] == "you");
  // From the track folder: an interval around each score (with the model error), holding the
  // noise's alone, which is named as such and says how often it covered the truth.
  const nlohmann::json& smoothness = scores["skiers"][0]["intervals"]["scores"]["smoothness"];
  INFO("smoothness " << smoothness.dump());
  CHECK(smoothness["lower"].get<double>() < smoothness["estimate"].get<double>());
  CHECK(smoothness["estimate"].get<double>() < smoothness["upper"].get<double>());
  CHECK(smoothness["lower"].get<double>() <= smoothness["noise_only"]["lower"].get<double>());
  CHECK(smoothness["noise_only"]["upper"].get<double>() <= smoothness["upper"].get<double>());
  // The coverages are those measured at 30 fps, the clip's, on clips pooled as its periods were
  // (evaluator/uncertainty.h), not the nominal 0.95: the noise's alone covered far less.
  const MeasuredCoverage* measured =
      MeasuredCoverageAt(UncertaintyOptions().measured_coverage, 30,
                         scores["skiers"][0]["intervals"]["periods_pooled"].get<bool>());
  REQUIRE(measured != nullptr);
  CHECK(smoothness["measured_coverage"].get<double>() == measured->with_model_error[1]);
  CHECK(smoothness["noise_only"]["measured_coverage"].get<double>() == measured->noise_only[1]);
  CHECK(measured->noise_only[1] < 0.5);
  // The raw track smoothed again with the smoother it was made with gives the same scores; the
  // smoother's noise estimated from the track gives others, and no coverage (none was measured).
  for (const std::string smoother : {"fixed", "likelihood"}) {
    const ProcessResult again = RunSkiskill(
        "evaluate --track track --name you --resmooth --smoother-noise " + smoother, dir);
    INFO(smoother << ": " << again.err);
    REQUIRE(again.status == 0);
    const nlohmann::json resmoothed = nlohmann::json::parse(again.out)["skiers"][0];
    const double paper = scores["skiers"][0]["scores"]["smoothness"].get<double>(),
                 now = resmoothed["scores"]["smoothness"].get<double>();
    const nlohmann::json& coverage = resmoothed["intervals"]["scores"]["smoothness"];
    if (smoother == "fixed") {
      CHECK(now == Approx(paper).margin(1e-6));
      CHECK(coverage["measured_coverage"] == smoothness["measured_coverage"]);
    } else {
      CHECK(std::abs(now - paper) > 1e-4);
      CHECK(coverage["measured_coverage"].is_null());
    }
  }
  // Smoothed again with another process noise than the track's: other scores, and no coverage.
  const ProcessResult looser = RunSkiskill(
      "evaluate --track track --name you --resmooth --accel-sigma 30 --accel-sigma-m 10", dir);
  INFO(looser.err);
  REQUIRE(looser.status == 0);
  const nlohmann::json loosened = nlohmann::json::parse(looser.out)["skiers"][0];
  CHECK(std::abs(loosened["scores"]["smoothness"].get<double>() -
                 scores["skiers"][0]["scores"]["smoothness"].get<double>()) > 1e-4);
  CHECK(loosened["intervals"]["scores"]["smoothness"]["measured_coverage"].is_null());
  // Told another smoother than the track was made with, without --resmooth: the draws would not
  // match velocity.csv, which it says, and it claims no coverage.
  const ProcessResult other =
      RunSkiskill("evaluate --track track --name you --smoother-noise likelihood", dir);
  REQUIRE(other.status == 0);
  const nlohmann::json mismatched = nlohmann::json::parse(other.out)["skiers"][0];
  CHECK(mismatched["intervals"]["scores"]["smoothness"]["measured_coverage"].is_null());
  CHECK(mismatched["warnings"].dump().find("not track_raw.csv smoothed with the smoother given") !=
        std::string::npos);
  CHECK(scores["skiers"][0]["warnings"].dump().find("not track_raw.csv smoothed") ==
        std::string::npos);
  // A lost track is not scored: its scores would be of the frames before the loss alone.
  fs::copy(dir / "track", dir / "track_lost", fs::copy_options::recursive);
  {
    std::string diagnostics = ReadFileOrThrow(dir / "track_lost" / "diagnostics.csv");
    const size_t last_row = diagnostics.rfind('\n', diagnostics.size() - 2) + 1;
    // frame,t,status,...: the last row's third field.
    const size_t status = diagnostics.find(',', diagnostics.find(',', last_row) + 1) + 1;
    diagnostics.replace(status, diagnostics.find(',', status) - status, "lost");
    std::ofstream(dir / "track_lost" / "diagnostics.csv") << diagnostics;
  }
  const ProcessResult lost = RunSkiskill("evaluate --track track_lost --name you", dir);
  INFO(lost.err);
  CHECK(lost.status == 2);
  CHECK_THAT(lost.err, Catch::Contains("diagnostics.csv") && Catch::Contains("lost at frame") &&
                           Catch::Contains("--trajectory"));
  CHECK(lost.out.empty());
}

TEST_CASE("own_clip: a span of a longer clip is tracked from its first frame", "[own_clip]") {
  const fs::path dir = FreshTestDir("own_clip_span");
  WriteTestFile(dir / "clip.yaml", "name: span\nduration_s: 1.2\nfps: 30\nseed: 8\n");
  const ProcessResult render = RunSkiskill("render clip.yaml --out clip --quiet", dir);
  INFO(render.err);
  REQUIRE(render.status == 0);
  const Trajectory truth = ReadTrajectoryCsv((dir / "clip" / "truth.csv").string(), 1);
  // The pose at frame 12, as a one-row init.csv.
  Trajectory init;
  init.t_s = {0.0};
  init.values = truth.values.row(12);
  WriteTrajectoryCsv((dir / "init12.csv").string(), init);
  const ProcessResult track = RunSkiskill(
      "track clip --first-frame 12 --frame-count 15 --init init12.csv --out span --quiet", dir);
  INFO(track.err);
  REQUIRE(track.status == 0);
  const Trajectory tracked = ReadTrajectoryCsv((dir / "span" / "track.csv").string(), 1);
  REQUIRE(tracked.num_frames() == 15);
  CHECK(tracked.t_s[0] == 0);
  double pelvis_error_m = 0;
  for (int i = 0; i < 15; ++i) {
    pelvis_error_m = std::max(
        pelvis_error_m, (tracked.values.row(i).head<3>() - truth.values.row(12 + i).head<3>()).norm());
  }
  INFO("largest pelvis error: " << pelvis_error_m << " m");
  CHECK(pelvis_error_m < 0.05);  // frame i of the span is the clip's frame 12 + i
  const ProcessResult past =
      RunSkiskill("track clip --first-frame 99 --init init12.csv --out past --quiet", dir);
  CHECK(past.status == 2);
  CHECK(past.err.find("--first-frame") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "past"));
}
