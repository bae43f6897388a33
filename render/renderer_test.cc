#include "render/renderer.h"

#include <EGL/egl.h>
#include <GL/osmesa.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <functional>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "common/dof.h"
#include "common/error.h"
#include "tests/test_support.h"

using namespace skiskill;

namespace {

DofVector SkiingPose(double phase) {
  DofVector q = DofVector::Zero();
  auto set = [&](const char* name, double value) { q[DofIndexOrDie(name)] = value; };
  set("trunk.tx", 0.5 * phase);
  set("trunk.ty", 0.35 * std::sin(phase));
  set("trunk.tz", 0.80);
  set("trunk.ry", 0.25);
  set("trunk.rz", 0.2 * std::cos(phase));
  set("r_upper_arm.rx", -0.3);
  set("l_upper_arm.rx", 0.3);
  set("r_lower_arm.ry", -0.5);
  set("l_lower_arm.ry", -0.5);
  set("r_upper_leg.rx", 0.25 * std::sin(phase));
  set("l_upper_leg.rx", 0.25 * std::sin(phase));
  set("r_upper_leg.ry", -0.5);
  set("l_upper_leg.ry", -0.6);
  set("r_upper_leg.rz", 0.1);
  set("l_upper_leg.rz", 0.1);
  set("r_lower_leg.ry", 0.7);
  set("l_lower_leg.ry", 0.8);
  return q;
}

RenderOptions Options(GlBackend backend, Background background = Background::kSnow) {
  RenderOptions options;
  options.backend = backend;
  options.background = background;
  return options;
}

// Nearest hit of the ray through pixel (c, r) with the posed meshes: part index and the hit in W.
struct Hit {
  int part = -1;
  double depth_m = std::numeric_limits<double>::infinity();
  Eigen::Vector3d point_in_world;
};

Hit CastRay(const Camera& camera, const BodyData& pose, double c, double r) {
  const Eigen::Vector3d direction_in_cam((c - camera.cx) / camera.fx, (r - camera.cy) / camera.fy,
                                         1.0);
  Hit hit;
  const Eigen::Isometry3d world_from_cam = camera.cam_from_world.inverse();
  for (int part = 0; part < kNumParts; ++part) {
    const Mesh& mesh = DefaultModelForTests().meshes[part];
    const Eigen::Isometry3d cam_from_part = camera.cam_from_world * pose.world_from_part[part];
    for (size_t t = 0; t < mesh.indices.size(); t += 3) {
      const Eigen::Vector3d a =
          cam_from_part * mesh.positions_in_part[mesh.indices[t]].cast<double>();
      const Eigen::Vector3d b =
          cam_from_part * mesh.positions_in_part[mesh.indices[t + 1]].cast<double>();
      const Eigen::Vector3d d =
          cam_from_part * mesh.positions_in_part[mesh.indices[t + 2]].cast<double>();
      // Moller-Trumbore from the camera centre.
      const Eigen::Vector3d e1 = b - a, e2 = d - a;
      const Eigen::Vector3d p = direction_in_cam.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-14) continue;
      const Eigen::Vector3d s = -a;
      const double u = s.dot(p) / det;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d q = s.cross(e1);
      const double v = direction_in_cam.dot(q) / det;
      if (v < 0 || u + v > 1) continue;
      const double z = e2.dot(q) / det;  // direction has unit z, so the parameter is the depth
      if (z > 0 && z < hit.depth_m) {
        hit.part = part;
        hit.depth_m = z;
        hit.point_in_world = world_from_cam * (direction_in_cam * z);
      }
    }
  }
  return hit;
}

}  // namespace

namespace {

// The context current on this thread for a backend's API, or null.
const void* CurrentContext(GlBackend backend) {
  return backend == GlBackend::kEgl ? static_cast<const void*>(eglGetCurrentContext())
                                    : static_cast<const void*>(OSMesaGetCurrentContext());
}

}  // namespace

TEST_CASE("SKISKILL_GL_BACKEND picks the default backend; a bad value names the variable",
          "[render]") {
  const char* saved = std::getenv("SKISKILL_GL_BACKEND");
  const std::string saved_value = saved ? saved : "";
  setenv("SKISKILL_GL_BACKEND", "osmesa", 1);
  CHECK(DefaultGlBackend() == GlBackend::kOsMesa);
  setenv("SKISKILL_GL_BACKEND", "", 1);
  CHECK(DefaultGlBackend() == GlBackend::kEgl);
  setenv("SKISKILL_GL_BACKEND", "foo", 1);
  try {
    DefaultGlBackend();
    FAIL("SKISKILL_GL_BACKEND=foo was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("environment variable SKISKILL_GL_BACKEND") &&
                             Catch::Contains("found 'foo'"));
  }
  if (saved) {
    setenv("SKISKILL_GL_BACKEND", saved_value.c_str(), 1);
  } else {
    unsetenv("SKISKILL_GL_BACKEND");
  }
}

TEST_CASE("a context is unbound when destroyed, and another can be made after it", "[render]") {
  for (GlBackend backend : {GlBackend::kEgl, GlBackend::kOsMesa}) {
    for (int round = 0; round < 3; ++round) {
      auto context = GlContext::Create(backend);
      CHECK(context->gl().GetString(GL_VERSION) != nullptr);  // current after Create
      CHECK(CurrentContext(backend) != nullptr);
      context.reset();
      CHECK(CurrentContext(backend) == nullptr);  // unbound, not left dangling
    }
    // Two at once: destroying the one not current leaves the current one working.
    auto first = GlContext::Create(backend);
    auto second = GlContext::Create(backend);
    first.reset();
    second->MakeCurrent();
    CHECK(second->gl().GetString(GL_RENDERER) != nullptr);
  }
}

TEST_CASE("both GL backends make a 3.3 core context", "[render]") {
  for (GlBackend backend : {GlBackend::kEgl, GlBackend::kOsMesa}) {
    auto context = GlContext::Create(backend);
    INFO(context->Description());
    const std::string description = context->Description();
    const size_t slash = description.find(" / ");
    REQUIRE(slash != std::string::npos);
    const double version = std::stod(description.substr(slash + 3));  // "4.5 (Core Profile) ..."
    CHECK(version >= 3.3);
    CHECK(description.find("Core Profile") != std::string::npos);
    CHECK(context->backend() == backend);
  }
}

TEST_CASE(
    "part ids and depth agree with rays cast through the posed meshes and flow with moved points",
    "[render]") {
  const Camera camera = DefaultCamera();
  BodyData pose, next_pose;
  ForwardKinematics(DefaultModelForTests(), SkiingPose(0.3), &pose);
  ForwardKinematics(DefaultModelForTests(), SkiingPose(0.45), &next_pose);
  Renderer renderer(DefaultModelForTests(), Options(DefaultGlBackend(), Background::kUniform));
  RenderedFrame frame;
  renderer.Render(camera, pose, &next_pose, true, &frame);

  int body_pixels = 0, id_agree = 0, compared = 0;
  double max_depth_error_m = 0, flow_square_sum = 0;
  for (int r = 0; r < camera.height; r += 2) {
    for (int c = 0; c < camera.width; c += 2) {
      const int id = frame.part_id.at<std::uint8_t>(r, c);
      if (id == 0) continue;
      ++body_pixels;
      const Hit hit = CastRay(camera, pose, c, r);
      if (hit.part + 1 != id) continue;
      ++id_agree;
      max_depth_error_m =
          std::max(max_depth_error_m, std::abs(frame.depth_m.at<float>(r, c) - hit.depth_m));
      // The same surface point one pose later, projected: the flow of a projected surface point.
      const Eigen::Vector3d point_in_part =
          pose.world_from_part[hit.part].inverse() * hit.point_in_world;
      const Eigen::Vector2d next_pixel =
          camera.Project(next_pose.world_from_part[hit.part] * point_in_part);
      const cv::Vec2f flow = frame.flow_px.at<cv::Vec2f>(r, c);
      flow_square_sum += (next_pixel - Eigen::Vector2d(c + flow[0], r + flow[1])).squaredNorm();
      ++compared;
    }
  }
  INFO("body pixels " << body_pixels << ", id agreement " << id_agree);
  REQUIRE(body_pixels > 1000);  // the skier covers ~6000 pixels at 15 m; every 4th is compared
  CHECK(id_agree >= 0.995 * body_pixels);  // disagreement only on exact triangle edges
  CHECK(max_depth_error_m <= 1e-3);
  CHECK(std::sqrt(flow_square_sum / compared) <= 0.05);
  // And every background pixel that a ray says is body? The body is drawn where it should be.
  int missed = 0;
  for (int r = 1; r < camera.height; r += 8) {
    for (int c = 1; c < camera.width; c += 8) {
      if (frame.part_id.at<std::uint8_t>(r, c) == 0 && CastRay(camera, pose, c, r).part >= 0)
        ++missed;
    }
  }
  CHECK(missed <= 2);
}

TEST_CASE("the same pose renders to the same bytes, and both backends agree", "[render]") {
  const Camera camera = DefaultCamera();
  BodyData pose;
  ForwardKinematics(DefaultModelForTests(), SkiingPose(1.0), &pose);
  RenderedFrame egl_frame, egl_again, osmesa_frame;
  {
    Renderer renderer(DefaultModelForTests(), Options(GlBackend::kEgl));
    renderer.Render(camera, pose, nullptr, true, &egl_frame);
    renderer.Render(camera, pose, nullptr, true, &egl_again);
  }
  {
    Renderer renderer(DefaultModelForTests(), Options(GlBackend::kOsMesa));
    renderer.Render(camera, pose, nullptr, true, &osmesa_frame);
  }
  CHECK(cv::norm(egl_frame.grey, egl_again.grey, cv::NORM_INF) == 0);
  CHECK(cv::norm(egl_frame.grey, osmesa_frame.grey, cv::NORM_INF) == 0);
  CHECK(cv::norm(egl_frame.part_id, osmesa_frame.part_id, cv::NORM_INF) == 0);
  CHECK(cv::norm(egl_frame.depth_m, osmesa_frame.depth_m, cv::NORM_INF) == 0);
}

TEST_CASE("render/some_parts_draw_those_parts_alone_and_with_the_rest_make_the_whole_silhouette",
          "[render]") {
  // What the tracker's limb search relies on: the rest of the body drawn once, each candidate
  // limb alone, and their union is the silhouette of the whole body, pixel for pixel; the limb
  // drawn in a region of interest (the camera's principal point moved by whole pixels) covers the
  // same pixels as in the whole frame.
  const Camera camera = DefaultCamera();
  BodyData pose;
  ForwardKinematics(DefaultModelForTests(), SkiingPose(0.3), &pose);
  Renderer renderer(DefaultModelForTests(), Options(DefaultGlBackend(), Background::kUniform));
  const int upper = PartIndex("l_upper_leg"), lower = PartIndex("l_lower_leg");
  const std::uint32_t leg = (1u << upper) | (1u << lower);
  RenderedFrame whole, leg_alone, rest;
  renderer.Render(camera, pose, nullptr, true, &whole);
  renderer.Render(camera, pose, nullptr, true, &leg_alone, leg);
  renderer.Render(camera, pose, nullptr, true, &rest, kAllParts & ~leg);
  int leg_pixels = 0, other_ids = 0, union_differs = 0, leg_shown_differs = 0;
  for (int r = 0; r < camera.height; ++r) {
    for (int c = 0; c < camera.width; ++c) {
      const int id = leg_alone.part_id.at<std::uint8_t>(r, c);
      const int whole_id = whole.part_id.at<std::uint8_t>(r, c);
      leg_pixels += id != 0;
      other_ids += id != 0 && id != upper + 1 && id != lower + 1;
      union_differs += (whole_id != 0) != (id != 0 || rest.part_id.at<std::uint8_t>(r, c) != 0);
      // Where the whole body shows the leg, the leg alone shows it too.
      leg_shown_differs += (whole_id == upper + 1 || whole_id == lower + 1) && id != whole_id;
    }
  }
  INFO("leg pixels " << leg_pixels);
  REQUIRE(leg_pixels > 200);
  CHECK(other_ids == 0);
  CHECK(union_differs == 0);
  CHECK(leg_shown_differs == 0);

  // The leg in a region of interest round it.
  cv::Rect box = cv::boundingRect(leg_alone.part_id > 0);
  box = cv::Rect(box.x - 8, box.y - 8, box.width + 16, box.height + 16) &
        cv::Rect(0, 0, camera.width, camera.height);
  Camera roi_camera = camera;
  roi_camera.width = box.width;
  roi_camera.height = box.height;
  roi_camera.cx = camera.cx - box.x;
  roi_camera.cy = camera.cy - box.y;
  RenderedFrame in_roi;
  renderer.Render(roi_camera, pose, nullptr, true, &in_roi, leg);
  const int roi_differs = cv::countNonZero(in_roi.part_id != leg_alone.part_id(box));
  const int outside = leg_pixels - cv::countNonZero(leg_alone.part_id(box) > 0);
  INFO("pixels that differ in the region of interest: " << roi_differs);
  CHECK(outside == 0);
  CHECK(roi_differs <= 2);  // at most a pixel centre on a triangle's edge, rounded the other way
}

TEST_CASE("the body is textured: the gradient method has something to see", "[render]") {
  const Camera camera = DefaultCamera();
  BodyData pose;
  ForwardKinematics(DefaultModelForTests(), SkiingPose(0.0), &pose);
  Renderer renderer(DefaultModelForTests(), Options(DefaultGlBackend()));
  RenderedFrame frame;
  renderer.Render(camera, pose, nullptr, true, &frame);
  cv::Mat body_mask = frame.part_id > 0;
  cv::Scalar mean, stddev;
  cv::meanStdDev(frame.grey, mean, stddev, body_mask);
  CHECK(stddev[0] > 15);  // the default contrast is 40 grey levels before filtering to pixels
  for (int part = 1; part <= kNumParts; ++part) CHECK(cv::countNonZero(frame.part_id == part) > 20);
}

TEST_CASE("bad render options are refused by name", "[render]") {
  RenderOptions options;
  options.ambient = 2;
  std::string why;
  CHECK_FALSE(options.Check(&why));
  CHECK(why.find("ambient") != std::string::npos);
  options = RenderOptions();
  options.body_texture.feature_size_m = 0;
  CHECK_FALSE(options.Check(&why));
  CHECK(why.find("feature_size_m") != std::string::npos);
}

TEST_CASE("render/geometry_alone_gives_render's_ids_and_depth_pixel_for_pixel", "[render]") {
  // RenderGeometry (the tracker's visibility renders) draws no colour and reads back ids and
  // depth alone: they must be the very values Render gives, for the whole body and for a limb,
  // over a scene, and a later Render must not see anything of it.
  const Camera camera = DefaultCamera();
  BodyData pose;
  ForwardKinematics(DefaultModelForTests(), SkiingPose(0.7), &pose);
  Renderer renderer(DefaultModelForTests(), Options(DefaultGlBackend()));
  const std::uint32_t leg = (1u << PartIndex("r_upper_leg")) | (1u << PartIndex("r_lower_leg"));
  for (const std::uint32_t parts : {kAllParts, leg}) {
    RenderedFrame full, geometry;
    renderer.Render(camera, pose, nullptr, true, &full, parts);
    renderer.RenderGeometry(camera, pose, &geometry, parts);
    REQUIRE(cv::countNonZero(full.part_id) > 200);
    CHECK(geometry.grey.empty());
    CHECK(geometry.flow_px.empty());
    CHECK(cv::countNonZero(geometry.part_id != full.part_id) == 0);
    CHECK(cv::norm(geometry.depth_m, full.depth_m, cv::NORM_INF) == 0.0);
    RenderedFrame again;
    renderer.Render(camera, pose, nullptr, true, &again, parts);
    CHECK(cv::norm(again.grey, full.grey, cv::NORM_INF) == 0.0);
  }
}
