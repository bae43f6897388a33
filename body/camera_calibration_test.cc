#include "body/camera_calibration.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "common/error.h"

using namespace skiskill;

namespace {

// The paper's set-up with a known answer: markers every spacing_m from W's origin along -x, seen by
// a camera at (distance, lateral, height) pitched down, looking along -x.
struct Setup {
  double height_m = 1.2, pitch_rad = 5 * std::numbers::pi / 180, focal_px = 1600, distance_m = 8,
         lateral_m = 0.5, spacing_m = 3;
  int markers = 8;
};

std::vector<Eigen::Vector2d> MarkerPixels(const Setup& s, double noise_px, unsigned seed) {
  Camera camera;
  camera.fx = camera.fy = s.focal_px;
  const Eigen::Vector3d centre(s.distance_m, s.lateral_m, s.height_m);
  camera.cam_from_world = CamFromWorldLookAt(
      centre, centre + Eigen::Vector3d(-std::cos(s.pitch_rad), 0, -std::sin(s.pitch_rad)));
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, noise_px);
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i < s.markers; ++i) {
    Eigen::Vector2d pixel = camera.Project({-i * s.spacing_m, 0, 0});
    if (noise_px > 0) pixel += Eigen::Vector2d(noise(rng), noise(rng));
    pixels.push_back(pixel);
  }
  return pixels;
}

// The markers and what is measured beside them: the camera's height (or, with_focal, the focal
// length instead).
MarkerCalibrationOptions OptionsFor(const Setup& s, bool with_focal = false) {
  MarkerCalibrationOptions options;
  options.spacing_m = s.spacing_m;
  if (with_focal) {
    options.focal_px = s.focal_px;
  } else {
    options.height_m = s.height_m;
  }
  return options;
}

}  // namespace

TEST_CASE("focal lengths from millimetres and from a field of view", "[body]") {
  CHECK(FocalPxFromMm(50, 36, 640) == Approx(640 * 50 / 36.0).epsilon(1e-12));
  CHECK(FocalPxFromFieldOfView(90, 640) == Approx(320).epsilon(1e-12));
  CHECK(FocalPxFromFieldOfView(60, 640) ==
        Approx(320 / std::tan(std::numbers::pi / 6)).epsilon(1e-12));
  CHECK_THROWS_AS(FocalPxFromMm(0, 36, 640), InputError);
  CHECK_THROWS_AS(FocalPxFromMm(50, -1, 640), InputError);
  CHECK_THROWS_AS(FocalPxFromFieldOfView(180, 640), InputError);
  CHECK_THROWS_AS(FocalPxFromFieldOfView(std::nan(""), 640), InputError);
}

TEST_CASE("markers on the snow give the camera exactly, with its height or its focal length",
          "[body]") {
  for (const Setup& s : {Setup{}, Setup{2.5, 12 * std::numbers::pi / 180, 900, 12, -1.0, 5, 6},
                         Setup{0.8, 2 * std::numbers::pi / 180, 2400, 20, 0.2, 2, 10}})
    for (bool with_focal : {false, true}) {
      const MarkerCalibration c =
          CalibrateFromMarkers(MarkerPixels(s, 0, 1), OptionsFor(s, with_focal));
      INFO("height " << c.height_m << " pitch " << c.pitch_rad << " focal " << c.focal_px);
      CHECK(c.height_m == Approx(s.height_m).epsilon(1e-6));
      CHECK(c.pitch_rad == Approx(s.pitch_rad).epsilon(1e-6));
      CHECK(c.focal_px == Approx(s.focal_px).epsilon(1e-6));
      CHECK(c.distance_m == Approx(s.distance_m).epsilon(1e-6));
      CHECK(c.lateral_m == Approx(s.lateral_m).epsilon(1e-5));
      CHECK(c.rms_px < 1e-6);
      // The solved camera puts marker i where it was seen.
      const auto pixels = MarkerPixels(s, 0, 1);
      for (int i = 0; i < s.markers; ++i)
        CHECK((c.camera.Project({-i * s.spacing_m, 0, 0}) - pixels[i]).norm() < 1e-6);
      CHECK(c.well_determined);
    }
}

TEST_CASE("markers alone cannot tell a longer lens higher up: the height or focal is required",
          "[body]") {
  // Two cameras that see every marker at the same pixel: v - cy = f (h - D t) / (D + h t) and
  // u - cx = -f l / (cos(pitch) (D + h t)), with D = d + i s and t = tan(pitch), depend on the
  // camera only through f t, f (h - d t), d + h t and f l / cos(pitch).
  const Setup a;
  Setup b = a;
  b.focal_px = 1.3 * a.focal_px;
  const double ta = std::tan(a.pitch_rad), tb = a.focal_px * ta / b.focal_px;
  const double c = a.distance_m + a.height_m * ta;
  const double k = a.focal_px * (a.height_m - a.distance_m * ta) / b.focal_px;
  b.pitch_rad = std::atan(tb);
  b.height_m = (k + c * tb) / (1 + tb * tb);
  b.distance_m = c - b.height_m * tb;
  b.lateral_m =
      a.focal_px * a.lateral_m / std::cos(a.pitch_rad) * std::cos(b.pitch_rad) / b.focal_px;
  const auto pa = MarkerPixels(a, 0, 1), pb = MarkerPixels(b, 0, 1);
  for (int i = 0; i < a.markers; ++i) CHECK((pa[i] - pb[i]).norm() < 1e-9);
  CHECK(std::abs(b.height_m - a.height_m) > 0.1);  // a different camera indeed
  MarkerCalibrationOptions neither;
  neither.spacing_m = a.spacing_m;
  try {
    CalibrateFromMarkers(pa, neither);
    FAIL("expected an error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("its focal length or its height") != std::string::npos);
  }
  // Either one measured fixes the rest: b's height gives b, a's gives a.
  CHECK(CalibrateFromMarkers(pb, OptionsFor(b)).focal_px == Approx(b.focal_px).epsilon(1e-6));
  CHECK(CalibrateFromMarkers(pa, OptionsFor(a)).focal_px == Approx(a.focal_px).epsilon(1e-6));
}

TEST_CASE("with half a pixel of noise the calibration is close and its errors are honest",
          "[body]") {
  const Setup s;  // height given: the markers give pitch, focal length, distance and offset
  int within_three_se = 0, cases = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const MarkerCalibration c = CalibrateFromMarkers(MarkerPixels(s, 0.5, seed), OptionsFor(s));
    INFO("seed " << seed << ": " << c.message);
    CHECK(c.height_m == s.height_m);
    CHECK(std::abs(c.pitch_rad - s.pitch_rad) < 0.5 * std::numbers::pi / 180);
    CHECK(c.focal_px == Approx(s.focal_px).epsilon(0.05));
    CHECK(c.rms_px == Approx(0.5).epsilon(0.6));
    const double truth[] = {s.pitch_rad, s.focal_px, s.distance_m};
    const double found[] = {c.pitch_rad, c.focal_px, c.distance_m};
    const double se[] = {c.standard_error[1], c.standard_error[2], c.standard_error[3]};
    for (int k = 0; k < 3; ++k, ++cases)
      within_three_se += std::abs(found[k] - truth[k]) <= 3 * se[k];
  }
  // 3 sigma holds for ~99.7% of Gaussian errors: at most 2 of 60 outside.
  CHECK(within_three_se >= cases - 2);
}

TEST_CASE("a given focal length is kept, and three markers then suffice", "[body]") {
  Setup s;
  s.markers = 3;
  const MarkerCalibration c = CalibrateFromMarkers(MarkerPixels(s, 0, 1), OptionsFor(s, true));
  CHECK(c.focal_px == 1600);
  CHECK(c.standard_error[2] == 0);
  CHECK(c.height_m == Approx(s.height_m).epsilon(1e-6));
  CHECK(c.pitch_rad == Approx(s.pitch_rad).epsilon(1e-6));
}

TEST_CASE("markers that do not fit the set-up are said to be poorly determined", "[body]") {
  const Setup s;
  auto pixels = MarkerPixels(s, 0, 1);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i].x() += 6.0 * i;  // the line is yawed
  const MarkerCalibration c = CalibrateFromMarkers(pixels, OptionsFor(s));
  INFO(c.message);
  CHECK_FALSE(c.well_determined);
  CHECK(c.message.find("poorly determined") != std::string::npos);
  CHECK(c.rms_px > 2);
}

TEST_CASE("too few, disordered or outside markers are refused naming what is wrong", "[body]") {
  const Setup s;
  const auto pixels = MarkerPixels(s, 0, 1);
  auto expect = [&](std::vector<Eigen::Vector2d> markers, const std::string& fragment) {
    try {
      CalibrateFromMarkers(markers, OptionsFor(s));
      FAIL("expected an error");
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
  };
  expect({pixels[0], pixels[1]}, "at least 3 markers");
  expect({pixels[1], pixels[0], pixels[2]}, "marker 2 is not higher");
  expect({pixels[0], pixels[1], {700, 10}}, "marker 3 lies outside the image");
  MarkerCalibrationOptions bad = OptionsFor(s);
  bad.spacing_m = 0;
  CHECK_THROWS_AS(CalibrateFromMarkers(pixels, bad), InputError);
}
