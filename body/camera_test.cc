#include "body/camera.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>

#include "common/error.h"

using namespace skiskill;

namespace {

// camera.json text that must be refused with a message holding `fragment`.
void ExpectRefused(const std::string& text, const std::string& fragment) {
  try {
    CameraFromJsonText(text, "cam.json");
    FAIL("expected an error");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find(fragment) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("the default camera sees +y_W to the image right and +z_W up", "[body]") {
  const Camera camera = DefaultCamera();
  const Eigen::Vector2d centre = camera.Project({0, 0, 0.9});
  CHECK(centre.x() == Approx(319.5).margin(1e-9));
  CHECK(centre.y() == Approx(239.5).margin(1e-9));
  CHECK(camera.Project({0, 0.1, 0.9}).x() == Approx(319.5 + 1600 * 0.1 / 15).margin(1e-9));
  CHECK(camera.Project({0, 0, 1.0}).y() < 239.5);
  CHECK(camera.CentreInWorld().isApprox(Eigen::Vector3d(15, 0, 0.9)));
}

TEST_CASE("the projection Jacobian matches central differences", "[body]") {
  const Camera camera = DefaultCamera();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(3 * u(rng), u(rng), 0.9 + u(rng));
    Eigen::Matrix<double, 2, 3> analytic;
    camera.ProjectWithJacobian(p, &analytic);
    Eigen::Matrix<double, 2, 3> numeric;
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d plus = p, minus = p;
      plus[k] += h;
      minus[k] -= h;
      numeric.col(k) = (camera.Project(plus) - camera.Project(minus)) / (2 * h);
    }
    CHECK((analytic - numeric).norm() <= 1e-6 * numeric.norm());
  }
}

TEST_CASE("camera.json round-trips and bad fields are named", "[body]") {
  Camera camera = DefaultCamera();
  camera.fps = 15;
  const Camera read = CameraFromJsonText(CameraToJson(camera), "camera.json");
  CHECK(read.fps == 15);
  CHECK(read.cam_from_world.isApprox(camera.cam_from_world, 1e-12));
  CHECK(read.width == 640);
  const auto& expect = ExpectRefused;
  std::string text = CameraToJson(camera);
  expect("{", "not valid JSON");
  expect(text.replace(text.find("\"fx\""), 4, "\"fq\""), "field fx");
  expect(R"({"width":640,"height":480,"fx":-1,"fy":1,"cx":0,"cy":0,"fps":30,
             "world_from_cam":{"rotation":[[1,0,0],[0,1,0],[0,0,1]],"translation":[0,0,0]}})",
         "field fx: expected a number in [32, 32000] pixels");
  expect(R"({"width":640,"height":480,"fx":1600,"fy":1600,"cx":0,"cy":0,"fps":30,
             "world_from_cam":{"rotation":[[0.5,0,0],[0,1,0],[0,0,1]],"translation":[0,0,0]}})",
         "not a rotation");
}

TEST_CASE("scaling a camera keeps the image of a point at the same relative place", "[body]") {
  const Camera camera = DefaultCamera();
  const Camera half = camera.Scaled(0.5);
  const Eigen::Vector3d p(0, 0.3, 1.2);
  CHECK((camera.Project(p).array() + 0.5)
            .matrix()
            .isApprox((half.Project(p).array() + 0.5).matrix() * 2, 1e-12));
}

namespace {

// The default camera's JSON with one field replaced (a JSON value as text).
std::string CameraJsonWith(const std::string& field, const std::string& value) {
  nlohmann::json json = nlohmann::json::parse(CameraToJson(DefaultCamera()));
  nlohmann::json replacement = nlohmann::json::parse(value);
  if (field == "translation") {
    json["world_from_cam"]["translation"] = replacement;
  } else if (field == "rotation") {
    json["world_from_cam"]["rotation"] = replacement;
  } else {
    json[field] = replacement;
  }
  return json.dump();
}

void ExpectCameraError(const std::string& text, const std::string& fragment) {
  try {
    CameraFromJsonText(text, "dir/camera.json");
    FAIL("expected an InputError containing '" << fragment << "'");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(e.file() == "dir/camera.json");
    CHECK(std::string(e.what()).find(fragment) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("camera.json values out of range are refused naming the field and the range", "[body]") {
  ExpectCameraError(CameraJsonWith("width", "100000"),
                    "field width: expected a number in [16, 8192] pixels, found 100000");
  ExpectCameraError(CameraJsonWith("width", "1e10"),
                    "field width: expected a number in [16, 8192]");
  ExpectCameraError(CameraJsonWith("height", "8"), "field height: expected a number in [16, 8192]");
  ExpectCameraError(CameraJsonWith("height", "480.5"), "field height: expected a whole number");
  ExpectCameraError(CameraJsonWith("fx", "1e300"),
                    "field fx: expected a number in [32, 32000] pixels (0.05 to 50 x width)");
  ExpectCameraError(CameraJsonWith("fy", "1e-300"),
                    "field fy: expected a number in [24, 24000] pixels (0.05 to 50 x height)");
  ExpectCameraError(CameraJsonWith("cx", "1e300"), "field cx: expected a number in [-640, 1280]");
  ExpectCameraError(CameraJsonWith("fps", "0"), "field fps: expected a number in [0.1, 10000]");
  ExpectCameraError(CameraJsonWith("fps", "-30"), "field fps: expected a number in [0.1, 10000]");
  ExpectCameraError(CameraJsonWith("fps", "\"30\""), "field fps: expected a number");
  std::string huge = CameraToJson(DefaultCamera());
  huge.replace(huge.find("\"fps\": ") + 7, 4, "1e400");
  ExpectCameraError(huge, "not valid JSON");  // JSON has no infinity: nlohmann refuses overflow
  ExpectCameraError(CameraJsonWith("translation", "[1e300, 0, 0.9]"),
                    "field world_from_cam.translation: expected a number in [-10000, 10000]");
  // Rows scaled by 1 - 1e-5: orthogonal, not orthonormal.
  ExpectCameraError(
      CameraJsonWith("rotation", "[[0, 0.99999, 0], [0, 0, -0.99999], [-0.99999, 0, 0]]"),
      "field world_from_cam.rotation: not a rotation (orthonormal within 1e-6");
  ExpectCameraError(CameraJsonWith("rotation", "[[0, 1, 0], [0, 0, -1], [1, 0, 0]]"),
                    "not a rotation");  // a reflection, det -1
  ExpectCameraError("[1, 2]", "expected a JSON object");
  // The limits themselves are accepted.
  const Camera edge = CameraFromJsonText(CameraJsonWith("width", "8192"), "camera.json");
  CHECK(edge.width == 8192);
  CHECK(CameraFromJsonText(CameraJsonWith("fps", "0.1"), "camera.json").fps == 0.1);
}

TEST_CASE("a key repeated in camera.json is refused naming it", "[body]") {
  std::string text = CameraToJson(DefaultCamera());
  text.insert(text.find("\"fps\""), "\"fps\": 60,\n  ");
  ExpectCameraError(text, "field fps: duplicate key");
  std::string nested = CameraToJson(DefaultCamera());
  nested.insert(nested.find("\"translation\""), "\"translation\": [0, 0, 0], ");
  ExpectCameraError(nested, "field world_from_cam.translation: duplicate key");
  // The same key in two objects is not a repeat.
  CHECK_NOTHROW(CameraFromJsonText(CameraToJson(DefaultCamera()), "camera.json"));
}

TEST_CASE("a camera cannot look at its own centre", "[body]") {
  CHECK_THROWS_AS(CamFromWorldLookAt({1, 2, 3}, {1, 2, 3}), RunError);
  CHECK_THROWS_AS(CamFromWorldLookAt({1, 2, 3}, {1, 2, NAN}), RunError);
}

TEST_CASE("a rotation read a little off orthonormal is used as the nearest rotation", "[body]") {
  // 3e-7 off: accepted (within 1e-6), and then exact, so that writing it back gives the same pose.
  const std::string text =
      R"({"width": 640, "height": 480, "fx": 1600, "fy": 1600, "cx": 319.5, "cy": 239.5, "fps": 30,
 "world_from_cam": {"rotation": [[0, 0.6000003, -0.8], [1, 0, 0], [0, -0.8, -0.6]],
                    "translation": [12.0, 1.5, 3.2]}})";
  const Camera first = CameraFromJsonText(text, "camera.json");
  const Eigen::Matrix3d r = first.cam_from_world.linear();
  CHECK((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(first.CentreInWorld().isApprox(Eigen::Vector3d(12.0, 1.5, 3.2), 1e-12));
  const Camera second = CameraFromJsonText(CameraToJson(first), "written");
  CHECK((second.cam_from_world.matrix() - first.cam_from_world.matrix()).cwiseAbs().maxCoeff() <
        1e-12);
}

TEST_CASE("camera.json carries lens distortion, and refuses it on a pinhole", "[body]") {
  Camera camera = DefaultCamera();
  camera.distortion = {-0.21, 0.05, 0.001, -0.0005, 0.0};
  const std::string text = CameraToJson(camera);
  CHECK(text.find("\"opencv\"") != std::string::npos);
  const Camera read = CameraFromJsonText(text, "camera.json");
  for (int i = 0; i < 5; ++i) CHECK(read.distortion[i] == camera.distortion[i]);
  CHECK(read.HasDistortion());
  CHECK_FALSE(CameraFromJsonText(CameraToJson(DefaultCamera()), "c.json").HasDistortion());

  auto expect = [](std::string text, const std::string& from, const std::string& to,
                   const std::string& fragment) {
    text.replace(text.find(from), from.size(), to);
    ExpectRefused(text, fragment);
  };
  expect(text, "\"opencv\"", "\"pinhole\"", "field distortion: a \"pinhole\" camera has no");
  expect(text, "\"opencv\"", "\"fisheye\"", "field model: expected \"pinhole\" or \"opencv\"");
  expect(text, "-0.21", "\"a\"", "field distortion: expected a number in [-100, 100]");
  expect(text, "-0.21", "1e300", "field distortion: expected a number in [-100, 100]");
  const std::string pinhole = CameraToJson(DefaultCamera());
  expect(pinhole, "\"pinhole\"", "\"opencv\"", "field distortion: missing");
  expect(pinhole, "\"model\"", "\"distortion\": [0, 0], \"model\"",
         "field distortion: expected 5 numbers");
}

TEST_CASE("the lens model matches hand-computed values and undistorts back", "[body]") {
  const std::array<double, 5> k = {-0.2, 0.05, 0.001, -0.002, 0.01};
  // x = 0.3, y = -0.2: r² = 0.13, radial = 1 - 0.026 + 0.000845 + 0.00002197 = 0.97486697.
  const Eigen::Vector2d d = DistortNormalized({0.3, -0.2}, k);
  CHECK(d.x() ==
        Approx(0.3 * 0.97486697 + 2 * 0.001 * 0.3 * -0.2 - 0.002 * (0.13 + 0.18)).epsilon(1e-9));
  CHECK(d.y() ==
        Approx(-0.2 * 0.97486697 + 0.001 * (0.13 + 0.08) + 2 * -0.002 * 0.3 * -0.2).epsilon(1e-9));
  for (double x = -0.5; x <= 0.5; x += 0.1) {
    for (double y = -0.4; y <= 0.4; y += 0.1) {
      const Eigen::Vector2d back = UndistortNormalized(DistortNormalized({x, y}, k), k);
      CHECK((back - Eigen::Vector2d(x, y)).norm() < 1e-10);
    }
  }
  CHECK(DistortNormalized({0.3, -0.2}, {}) == Eigen::Vector2d(0.3, -0.2));
}
