// `skiskill camera` end to end: each mode writes a camera.json that reads back to the camera it
// was built from; every bad input is refused with exit 2, naming it, and writes nothing.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "body/camera.h"
#include "tests/skiskill_process.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// Markers every 3 m from W's origin along -x, as a camera 1.2 m up, 8 m from the first, 0.5 m to
// +y, pitched 5 degrees down with f = 1600 px sees them (through `distortion` when given).
std::string MarkersCsv(const std::array<double, 5>& distortion = {}) {
  Camera camera;
  const Eigen::Vector3d centre(8, 0.5, 1.2);
  const double pitch = 5 * std::numbers::pi / 180;
  camera.cam_from_world =
      CamFromWorldLookAt(centre, centre + Eigen::Vector3d(-std::cos(pitch), 0, -std::sin(pitch)));
  std::ostringstream csv;
  csv.precision(12);
  csv << "u,v\n";
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = camera.cam_from_world * Eigen::Vector3d(-3.0 * i, 0, 0);
    const Eigen::Vector2d lens = DistortNormalized({p.x() / p.z(), p.y() / p.z()}, distortion);
    csv << camera.fx * lens.x() + camera.cx << "," << camera.fy * lens.y() + camera.cy << "\n";
  }
  return csv.str();
}

const char* kOpenCvFile = R"(%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1600., 0., 319.5, 0., 1600., 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.12, 0.03, 0.0005, -0.0004, 0. ]
)";

}  // namespace

TEST_CASE("camera: a position and a look-at point give the default camera", "[camera_cli]") {
  const fs::path dir = FreshTestDir("camera_look_at");
  const ProcessResult r = RunSkiskill(
      "camera --out c.json --size 640x480 --focal-px 1600 --position 15,0,0.9 --look-at 0,0,0.9",
      dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("centre (15.000, 0.000, 0.900)") != std::string::npos);
  const Camera camera = ReadCameraJson((dir / "c.json").string());
  const Camera expected = DefaultCamera();
  CHECK(camera.cam_from_world.isApprox(expected.cam_from_world, 1e-12));
  CHECK(camera.fx == 1600);
  CHECK(camera.cx == 319.5);
  CHECK_FALSE(camera.HasDistortion());

  // The same focal length from millimetres and from a field of view.
  REQUIRE(RunSkiskill("camera --out mm.json --size 640x480 --focal-mm 90 --sensor-width-mm 36 "
                      "--position 15,0,0.9 --look-at 0,0,0.9",
                      dir)
              .status == 0);
  CHECK(ReadCameraJson((dir / "mm.json").string()).fx == Approx(1600).epsilon(1e-12));
  REQUIRE(RunSkiskill("camera --out fov.json --size 640x480 --fov-deg 22.6198649 "
                      "--position 15,0,0.9 --look-at 0,0,0.9",
                      dir)
              .status == 0);
  CHECK(ReadCameraJson((dir / "fov.json").string()).fx == Approx(1600).epsilon(1e-6));
}

TEST_CASE("camera: markers with a measured height give the pose and focal length", "[camera_cli]") {
  const fs::path dir = FreshTestDir("camera_markers");
  WriteTestFile(dir / "markers.csv", MarkersCsv());
  const ProcessResult r = RunSkiskill(
      "camera --out c.json --size 640x480 --markers markers.csv --spacing 3 --height 1.2", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const Camera camera = ReadCameraJson((dir / "c.json").string());
  CHECK(camera.fx == Approx(1600).epsilon(1e-6));
  CHECK((camera.CentreInWorld() - Eigen::Vector3d(8, 0.5, 1.2)).norm() < 1e-6);
  std::ifstream in(dir / "c.json");
  const nlohmann::json json = nlohmann::json::parse(in);
  CHECK(json["calibration"]["method"] == "markers");
  CHECK(json["calibration"]["well_determined"] == true);
  CHECK(json["calibration"]["pitch_rad"].get<double>() ==
        Approx(5 * std::numbers::pi / 180).epsilon(1e-6));
  CHECK(json["calibration"]["rms_px"].get<double>() < 1e-6);
}

TEST_CASE("camera: an OpenCV calibration carries its distortion, and its markers are undistorted",
          "[camera_cli]") {
  const fs::path dir = FreshTestDir("camera_opencv");
  WriteTestFile(dir / "calib.yml", kOpenCvFile);
  WriteTestFile(dir / "markers.csv", MarkersCsv({-0.12, 0.03, 0.0005, -0.0004, 0}));
  ProcessResult r = RunSkiskill(
      "camera --out c.json --opencv calib.yml --position 15,0,0.9 --look-at 0,0,0.9", dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  Camera camera = ReadCameraJson((dir / "c.json").string());
  CHECK(camera.width == 640);
  CHECK(camera.distortion[0] == -0.12);
  CHECK(camera.distortion[3] == -0.0004);
  r = RunSkiskill("camera --out m.json --opencv calib.yml --markers markers.csv --spacing 3", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  camera = ReadCameraJson((dir / "m.json").string());
  CHECK((camera.CentreInWorld() - Eigen::Vector3d(8, 0.5, 1.2)).norm() < 1e-4);
  CHECK(camera.distortion[0] == -0.12);
}

TEST_CASE(
    "camera: markers that leave the camera poorly determined write nothing unless accepted by "
    "name, and track and fit warn of such a camera",
    "[camera_cli]") {
  const fs::path dir = FreshTestDir("camera_poor");
  // Three markers close together far away: the focal length is barely seen.
  WriteTestFile(dir / "markers.csv", "u,v\n320.0,250.0\n320.3,249.0\n320.6,248.1\n");
  ProcessResult r = RunSkiskill(
      "camera --out c.json --size 640x480 --markers markers.csv --spacing 1 --height 1.2", dir);
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  CHECK(r.err.find("poorly determined") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "c.json"));
  // --force replaces a file; it does not accept a poor calibration.
  WriteTestFile(dir / "c.json", "{}");
  r = RunSkiskill(
      "camera --out c.json --size 640x480 --markers markers.csv --spacing 1 --height 1.2 --force",
      dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("--accept-poorly-determined") != std::string::npos);
  CHECK(ReadFileOrThrow(dir / "c.json") == "{}");
  r = RunSkiskill(
      "camera --out c.json --size 640x480 --markers markers.csv --spacing 1 --height 1.2 --force "
      "--accept-poorly-determined",
      dir);
  CHECK(r.status == 0);
  {
    std::ifstream in(dir / "c.json");
    CHECK(nlohmann::json::parse(in)["calibration"]["well_determined"] == false);
  }
  // A clip (a frames folder) read with that camera: track and fit say so on stderr.
  fs::create_directories(dir / "clip/frames");
  for (int i = 0; i < 3; ++i) {
    cv::imwrite((dir / "clip/frames" / ("00000" + std::to_string(i) + ".png")).string(),
                cv::Mat(480, 640, CV_8UC1, cv::Scalar(128 + i)));
  }
  fs::copy_file(dir / "c.json", dir / "clip/camera.json");
  for (const std::string command : {"fit clip --out fit --rough 0,0,0 --no-refine",
                                    "track clip --init fit/init.csv --out track --quiet"}) {
    const ProcessResult warned = RunSkiskill(command, dir);
    INFO(command << "\n" << warned.out << warned.err);
    CHECK(warned.err.find("warning: ") != std::string::npos);
    CHECK(warned.err.find("poorly determined") != std::string::npos);
  }
  // A well-determined camera (the markers of the case above) brings no warning.
  WriteTestFile(dir / "good.csv", MarkersCsv());
  REQUIRE(RunSkiskill("camera --out clip/camera.json --size 640x480 --markers good.csv "
                      "--spacing 3 --height 1.2 --force",
                      dir)
              .status == 0);
  const ProcessResult good_fit =
      RunSkiskill("fit clip --out fit_good --rough 0,0,0 --no-refine", dir);
  INFO(good_fit.err);
  CHECK(good_fit.status == 0);
  CHECK(good_fit.err.find("warning: ") == std::string::npos);
}

TEST_CASE("camera: bad input is refused with exit 2, naming it, and nothing is written",
          "[camera_cli]") {
  const fs::path dir = FreshTestDir("camera_bad");
  WriteTestFile(dir / "markers.csv", MarkersCsv());
  WriteTestFile(dir / "no_header.csv", "320,250\n");
  WriteTestFile(dir / "bad_number.csv", "u,v\n320,250\n320,x\n");
  WriteTestFile(dir / "no_matrix.yml", "%YAML:1.0\n---\nimage_width: 640\n");
  std::string eight = kOpenCvFile;
  eight.replace(eight.find("rows: 5"), 7, "rows: 8");
  eight.replace(eight.find("0.0005, -0.0004, 0. ]"), 21, "0.0005, -0.0004, 0., 0., 0., 0. ]");
  WriteTestFile(dir / "eight.yml", eight);
  WriteTestFile(dir / "calib.yml", kOpenCvFile);
  WriteTestFile(dir / "exists.json", "{}");
  fs::create_directories(dir / "folder");
  const std::string look = " --position 15,0,0.9 --look-at 0,0,0.9";
  const struct {
    std::string arguments, message;
  } cases[] = {
      {"--size 640x480 --focal-px 1600" + look, "--out"},
      {"--out exists.json --size 640x480 --focal-px 1600" + look, "exists: pass --force"},
      {"--out folder --size 640x480 --focal-px 1600" + look, "is a folder"},
      {"--out c.json --size 640x480" + look, "needs a focal length"},
      {"--out c.json --size 640x480 --focal-px 1600 --fov-deg 40" + look, "give one of"},
      {"--out c.json --size 640 --focal-px 1600" + look, "expected WIDTHxHEIGHT"},
      {"--out c.json --size 640x480 --focal-px 1600 --position 15,0,0.9", "go together"},
      {"--out c.json --size 640x480 --focal-px 1600 --position 1,2,3 --look-at 1,2,3",
       "cannot look at its own centre"},
      {"--out c.json --size 640x480 --focal-px 1600 --markers markers.csv --spacing 3" + look,
       "either as --position"},
      {"--out c.json --size 640x480 --focal-px 1600 --markers markers.csv", "--spacing"},
      {"--out c.json --size 640x480 --markers markers.csv --spacing 3",
       "focal length or its height"},
      {"--out c.json --size 640x480 --markers no_header.csv --spacing 3 --height 1",
       "no_header.csv: line 1: expected the header"},
      {"--out c.json --size 640x480 --markers bad_number.csv --spacing 3 --height 1",
       "bad_number.csv: line 3: \"x\" is not a finite number"},
      {"--out c.json --size 640x480 --markers missing.csv --spacing 3 --height 1", "missing.csv"},
      {"--out c.json --opencv no_matrix.yml" + look, "no_matrix.yml: camera_matrix: missing"},
      {"--out c.json --opencv eight.yml" + look, "eight.yml: distortion_coefficients"},
      {"--out c.json --opencv calib.yml --size 320x240" + look, "the calibration is for 640x480"},
      {"--out c.json --size 640x480 --focal-px 1600 --fps 0" + look, "field fps"},
      // A length or angle is a positive number: none is read as "not given".
      {"--out c.json --size 640x480 --focal-px -1600" + look, "--focal-px"},
      {"--out c.json --size 640x480 --focal-px nan" + look, "--focal-px"},
      {"--out c.json --size 640x480 --fov-deg 0" + look, "--fov-deg"},
      {"--out c.json --size 640x480 --markers markers.csv --spacing -3 --height 1", "--spacing"},
      {"--out c.json --size 640x480 --markers markers.csv --spacing 3 --height nan", "--height"},
      // The markers' options belong to the markers' mode.
      {"--out c.json --size 640x480 --focal-px 1600 --spacing 3" + look, "only with --markers"},
      {"--out c.json --size 640x480 --focal-px 1600 --height 1.2" + look, "only with --markers"},
      // An input is never the output, even with --force.
      {"--out markers.csv --size 640x480 --focal-px 1600 --markers markers.csv --spacing 3 "
       "--force",
       "is the --markers file, an input"},
      {"--out ./calib.yml --opencv calib.yml --force" + look, "is the --opencv file, an input"},
  };
  for (const auto& c : cases) {
    const ProcessResult r = RunSkiskill("camera " + c.arguments, dir);
    INFO("skiskill camera " << c.arguments << "\n" << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "c.json"));
  }
  CHECK(ReadFileOrThrow(dir / "exists.json") == "{}");
  CHECK(ReadFileOrThrow(dir / "markers.csv") == MarkersCsv());
  CHECK(ReadFileOrThrow(dir / "calib.yml") == kOpenCvFile);
}
