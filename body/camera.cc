#include "body/camera.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/files.h"

namespace skiskill {

Eigen::Vector2d Camera::ProjectWithJacobian(
    const Eigen::Vector3d& point_in_world,
    Eigen::Matrix<double, 2, 3>* d_pixel_d_point_in_world) const {
  const Eigen::Vector3d p = cam_from_world * point_in_world;
  const double inv_z = 1.0 / p.z();
  Eigen::Matrix<double, 2, 3> d_pixel_d_point_in_cam;
  d_pixel_d_point_in_cam << fx * inv_z, 0, -fx * p.x() * inv_z * inv_z,  //
      0, fy * inv_z, -fy * p.y() * inv_z * inv_z;
  *d_pixel_d_point_in_world = d_pixel_d_point_in_cam * cam_from_world.linear();
  return {fx * p.x() * inv_z + cx, fy * p.y() * inv_z + cy};
}

Camera Camera::Scaled(double factor) const {
  Camera scaled = *this;
  scaled.width = static_cast<int>(std::lround(width * factor));
  scaled.height = static_cast<int>(std::lround(height * factor));
  scaled.fx = fx * factor;
  scaled.fy = fy * factor;
  // Pixel centres at integers: the image's continuous extent [-0.5, w-0.5] scales about -0.5.
  scaled.cx = (cx + 0.5) * factor - 0.5;
  scaled.cy = (cy + 0.5) * factor - 0.5;
  return scaled;
}

Camera Camera::HalvedForPyramid() const {
  Camera half = *this;
  half.width = (width + 1) / 2;
  half.height = (height + 1) / 2;
  half.fx = fx / 2;
  half.fy = fy / 2;
  half.cx = cx / 2;
  half.cy = cy / 2;
  return half;
}

Eigen::Isometry3d CamFromWorldLookAt(const Eigen::Vector3d& centre_in_world,
                                     const Eigen::Vector3d& target_in_world) {
  const Eigen::Vector3d forward = (target_in_world - centre_in_world).normalized();
  Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  down = (down - down.dot(forward) * forward);
  if (down.norm() < 1e-9) down = Eigen::Vector3d::UnitX();
  down.normalize();
  const Eigen::Vector3d right = down.cross(forward);
  Eigen::Matrix3d world_r_cam;
  world_r_cam.col(0) = right;
  world_r_cam.col(1) = down;
  world_r_cam.col(2) = forward;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear() = world_r_cam;
  world_from_cam.translation() = centre_in_world;
  return world_from_cam.inverse();
}

Camera DefaultCamera() {
  Camera camera;
  camera.cam_from_world = CamFromWorldLookAt({15, 0, 0.9}, {0, 0, 0.9});
  return camera;
}

std::string CameraToJson(const Camera& camera) {
  const Eigen::Isometry3d world_from_cam = camera.cam_from_world.inverse();
  nlohmann::ordered_json json;
  json["width"] = camera.width;
  json["height"] = camera.height;
  json["fx"] = camera.fx;
  json["fy"] = camera.fy;
  json["cx"] = camera.cx;
  json["cy"] = camera.cy;
  json["fps"] = camera.fps;
  nlohmann::ordered_json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    rotation.push_back({world_from_cam.linear()(r, 0), world_from_cam.linear()(r, 1),
                        world_from_cam.linear()(r, 2)});
  }
  const Eigen::Vector3d t = world_from_cam.translation();
  json["world_from_cam"] = {{"rotation", rotation}, {"translation", {t.x(), t.y(), t.z()}}};
  json["model"] = "pinhole";
  return json.dump(2) + "\n";
}

Camera CameraFromJsonText(const std::string& text, const std::string& path) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  auto number = [&](const nlohmann::json& node, const std::string& field) {
    if (!node.is_number()) throw InputError(path, "field " + field, "expected a number");
    const double value = node.get<double>();
    if (!std::isfinite(value)) throw InputError(path, "field " + field, "expected a finite number");
    return value;
  };
  auto required = [&](const std::string& field) -> const nlohmann::json& {
    if (!json.is_object() || !json.contains(field))
      throw InputError(path, "field " + field, "missing");
    return json.at(field);
  };
  Camera camera;
  const double width = number(required("width"), "width");
  const double height = number(required("height"), "height");
  if (width < 1 || height < 1 || width != std::floor(width) || height != std::floor(height)) {
    throw InputError(path, "field width/height", "expected positive whole numbers of pixels");
  }
  camera.width = static_cast<int>(width);
  camera.height = static_cast<int>(height);
  camera.fx = number(required("fx"), "fx");
  camera.fy = number(required("fy"), "fy");
  if (camera.fx <= 0 || camera.fy <= 0)
    throw InputError(path, "field fx/fy", "expected positive focal lengths (pixels)");
  camera.cx = number(required("cx"), "cx");
  camera.cy = number(required("cy"), "cy");
  camera.fps = number(required("fps"), "fps");
  if (camera.fps <= 0) throw InputError(path, "field fps", "expected a positive frame rate");
  const nlohmann::json& pose = required("world_from_cam");
  if (!pose.is_object() || !pose.contains("rotation") || !pose.contains("translation")) {
    throw InputError(path, "field world_from_cam",
                     "expected {\"rotation\": 3x3, \"translation\": [x, y, z]}");
  }
  const nlohmann::json& rotation = pose.at("rotation");
  const nlohmann::json& translation = pose.at("translation");
  if (!rotation.is_array() || rotation.size() != 3 || !translation.is_array() ||
      translation.size() != 3) {
    throw InputError(path, "field world_from_cam",
                     "expected a 3x3 rotation and a 3-vector translation");
  }
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    if (!rotation[r].is_array() || rotation[r].size() != 3) {
      throw InputError(path, "field world_from_cam.rotation", "expected 3 rows of 3 numbers");
    }
    for (int c = 0; c < 3; ++c)
      world_from_cam.linear()(r, c) = number(rotation[r][c], "world_from_cam.rotation");
    world_from_cam.translation()[r] = number(translation[r], "world_from_cam.translation");
  }
  const Eigen::Matrix3d& r = world_from_cam.linear();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0) {
    throw InputError(path, "field world_from_cam.rotation", "not a rotation (orthonormal, det +1)");
  }
  camera.cam_from_world = world_from_cam.inverse();
  return camera;
}

Camera ReadCameraJson(const std::string& path) {
  return CameraFromJsonText(ReadFileOrThrow(path), path);
}

}  // namespace skiskill
