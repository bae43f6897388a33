#include "body/camera.h"

#include <Eigen/SVD>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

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
  const Eigen::Vector3d view = target_in_world - centre_in_world;
  if (!view.allFinite() || !(view.norm() > kMinLookAtDistanceM)) {
    throw RunError("a camera cannot look at its own centre (no view direction)");
  }
  const Eigen::Vector3d forward = view.normalized();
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

Eigen::Vector2d DistortNormalized(const Eigen::Vector2d& xy, const std::array<double, 5>& k) {
  const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  return {x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x),
          y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y};
}

Eigen::Vector2d UndistortNormalized(const Eigen::Vector2d& distorted,
                                    const std::array<double, 5>& k) {
  Eigen::Vector2d xy = distorted;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
    const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
    const Eigen::Vector2d tangential(2 * k[2] * x * y + k[3] * (r2 + 2 * x * x),
                                     k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y);
    const Eigen::Vector2d next = (distorted - tangential) / radial;
    const bool converged = (next - xy).norm() < 1e-12;
    xy = next;
    if (converged) break;
  }
  return xy;
}

Camera DefaultCamera() {
  Camera camera;
  camera.cam_from_world = CamFromWorldLookAt(Eigen::Vector3d(kDefaultCameraCentreInWorld.data()),
                                             Eigen::Vector3d(kDefaultCameraTargetInWorld.data()));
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
  if (camera.HasDistortion()) {
    json["model"] = "opencv";
    json["distortion"] = camera.distortion;
  } else {
    json["model"] = "pinhole";
  }
  return json.dump(2) + "\n";
}

namespace {

std::string Text(double value) {
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general);
  return std::string(buffer, result.ptr);
}

// Parses JSON, refusing a key repeated in one object (nlohmann would keep the last silently).
nlohmann::json ParseWithoutDuplicates(const std::string& text, const std::string& path) {
  std::vector<std::set<std::string>> keys;  // per open object
  std::vector<std::string> names;           // the key being read, per open object
  std::string duplicate;
  auto callback = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      keys.emplace_back();
      names.emplace_back();
    } else if (event == Event::object_end) {
      if (!keys.empty()) keys.pop_back();
      if (!names.empty()) names.pop_back();
    } else if (event == Event::key && !keys.empty()) {
      const std::string key = parsed.get<std::string>();
      names.back() = key;
      if (!keys.back().insert(key).second && duplicate.empty()) {
        for (const std::string& name : names) duplicate += (duplicate.empty() ? "" : ".") + name;
      }
    }
    return true;
  };
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text, callback);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!duplicate.empty()) {
    throw InputError(path, "field " + duplicate,
                     "duplicate key (JSON would keep the last one silently)");
  }
  return json;
}

}  // namespace

Camera CameraFromJsonText(const std::string& text, const std::string& path) {
  const nlohmann::json json = ParseWithoutDuplicates(text, path);
  if (!json.is_object()) throw InputError(path, "", "expected a JSON object");
  auto number = [&](const nlohmann::json& node, const std::string& field, double lower,
                    double upper, const std::string& unit) {
    const std::string range = "[" + Text(lower) + ", " + Text(upper) + "]" + unit;
    if (!node.is_number())
      throw InputError(path, "field " + field, "expected a number in " + range);
    const double value = node.get<double>();
    if (!std::isfinite(value) || value < lower || value > upper) {
      throw InputError(path, "field " + field,
                       "expected a number in " + range + ", found " + Text(value));
    }
    return value;
  };
  auto required = [&](const std::string& field) -> const nlohmann::json& {
    if (!json.contains(field)) throw InputError(path, "field " + field, "missing");
    return json.at(field);
  };
  auto whole = [&](const std::string& field) {
    const double value =
        number(required(field), field, kMinImageSidePx, kMaxImageSidePx, " pixels");
    if (value != std::floor(value)) {
      throw InputError(path, "field " + field,
                       "expected a whole number of pixels, found " + Text(value));
    }
    return static_cast<int>(value);
  };
  Camera camera;
  camera.width = whole("width");
  camera.height = whole("height");
  const double w = camera.width, h = camera.height;
  camera.fx = number(required("fx"), "fx", kMinFocalPerSide * w, kMaxFocalPerSide * w,
                     " pixels (0.05 to 50 x width)");
  camera.fy = number(required("fy"), "fy", kMinFocalPerSide * h, kMaxFocalPerSide * h,
                     " pixels (0.05 to 50 x height)");
  camera.cx = number(required("cx"), "cx", -w, 2 * w, " pixels (-1 to 2 x width)");
  camera.cy = number(required("cy"), "cy", -h, 2 * h, " pixels (-1 to 2 x height)");
  camera.fps = number(required("fps"), "fps", kMinFps, kMaxFps, " frames per second");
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
      world_from_cam.linear()(r, c) = number(rotation[r][c], "world_from_cam.rotation", -1.0 - 1e-6,
                                             1.0 + 1e-6, " (an orthonormal matrix)");
    world_from_cam.translation()[r] =
        number(translation[r], "world_from_cam.translation", -kMaxCameraTranslationM,
               kMaxCameraTranslationM, " metres");
  }
  const Eigen::Matrix3d& r = world_from_cam.linear();
  const double error = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > kRotationTolerance || r.determinant() < 0) {
    throw InputError(path, "field world_from_cam.rotation",
                     "not a rotation (orthonormal within 1e-6, det +1): |R^T R - I| = " +
                         Text(error) + ", det " + Text(r.determinant()));
  }
  // Accepted within 1e-6, used exactly: the nearest rotation (U V^T of the SVD), so that the pose's
  // inverse (a transpose) is exact and a camera written back reads to the same pose to rounding,
  // not to 1e-6.
  if (error > 1e-14) {  // (an orthonormal matrix to rounding is kept as it is, bit for bit)
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
    world_from_cam.linear() = svd.matrixU() * svd.matrixV().transpose();
  }
  camera.cam_from_world = world_from_cam.inverse();

  std::string model = "pinhole";
  if (json.contains("model")) {
    if (!json.at("model").is_string() ||
        (json.at("model") != "pinhole" && json.at("model") != "opencv")) {
      throw InputError(path, "field model", "expected \"pinhole\" or \"opencv\"");
    }
    model = json.at("model").get<std::string>();
  }
  if (json.contains("distortion")) {
    const nlohmann::json& distortion = json.at("distortion");
    if (!distortion.is_array() || distortion.size() != camera.distortion.size()) {
      throw InputError(path, "field distortion",
                       "expected 5 numbers, OpenCV's [k1, k2, p1, p2, k3]");
    }
    for (size_t i = 0; i < camera.distortion.size(); ++i) {
      camera.distortion[i] = number(distortion[i], "distortion", -kMaxDistortionCoefficient,
                                    kMaxDistortionCoefficient, " (OpenCV's k1, k2, p1, p2, k3)");
    }
    if (model == "pinhole" && camera.HasDistortion()) {
      throw InputError(path, "field distortion",
                       "a \"pinhole\" camera has no distortion (say \"model\": \"opencv\")");
    }
  } else if (model == "opencv") {
    throw InputError(path, "field distortion",
                     "missing (\"model\": \"opencv\" needs [k1, k2, p1, p2, k3])");
  }
  return camera;
}

Camera ReadCameraJson(const std::string& path) {
  return CameraFromJsonText(ReadFileOrThrow(path), path);
}

}  // namespace skiskill
