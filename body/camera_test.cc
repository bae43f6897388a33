#include "body/camera.h"

#include <catch2/catch.hpp>
#include <random>

#include "common/error.h"

using namespace skiskill;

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
  auto expect = [](const std::string& text, const std::string& fragment) {
    try {
      CameraFromJsonText(text, "cam.json");
      FAIL("expected an error");
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
  };
  std::string text = CameraToJson(camera);
  expect("{", "not valid JSON");
  expect(text.replace(text.find("\"fx\""), 4, "\"fq\""), "field fx");
  expect(R"({"width":640,"height":480,"fx":-1,"fy":1,"cx":0,"cy":0,"fps":30,
             "world_from_cam":{"rotation":[[1,0,0],[0,1,0],[0,0,1]],"translation":[0,0,0]}})",
         "focal");
  expect(R"({"width":640,"height":480,"fx":1,"fy":1,"cx":0,"cy":0,"fps":30,
             "world_from_cam":{"rotation":[[2,0,0],[0,1,0],[0,0,1]],"translation":[0,0,0]}})",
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
