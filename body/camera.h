// Pinhole camera (docs/contracts.md): OpenCV's camera frame (x right, y down, z forward), with its
// pose in W and the frame rate of the sequence it films. camera.json reads and writes it. A real
// lens's distortion is carried beside (OpenCV's k1, k2, p1, p2, k3) and undone on the input frames
// (tracker/undistort.h), so everything that projects works with the pinhole alone.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

namespace skiskill {

// docs/contracts.md's default camera, the one home of its numbers (Camera's defaults,
// DefaultCamera(), a scenario's render: defaults): 640x480 pixels, f = 1600 px, at W (15, 0, 0.9)
// looking at (0, 0, 0.9), along -x.
inline constexpr int kDefaultImageWidth = 640;   // pixels
inline constexpr int kDefaultImageHeight = 480;  // pixels
inline constexpr double kDefaultFocalPx = 1600;  // pixels, at kDefaultImageWidth
inline constexpr std::array<double, 3> kDefaultCameraCentreInWorld = {15, 0, 0.9};  // metres
inline constexpr std::array<double, 3> kDefaultCameraTargetInWorld = {0, 0, 0.9};   // metres

// The default field of view's focal length for an image `width` pixels wide, pixels.
inline double DefaultFocalPx(int width) {
  return kDefaultFocalPx * (width / static_cast<double>(kDefaultImageWidth));
}

struct Camera {
  int width = kDefaultImageWidth;                     // pixels
  int height = kDefaultImageHeight;                   // pixels
  double fx = kDefaultFocalPx, fy = kDefaultFocalPx;  // focal lengths, pixels
  double cx = (kDefaultImageWidth - 1) / 2.0;         // principal point, pixels (pixel centres at
  double cy = (kDefaultImageHeight - 1) / 2.0;        // integers)
  double fps = 30;  // frames per second: frame i is at t = i / fps
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  // Lens distortion of the frames as filmed, OpenCV's model and order (k1, k2, p1, p2, k3; all 0:
  // none). The projections below are the pinhole's: frames are undistorted before use.
  std::array<double, 5> distortion{};

  bool HasDistortion() const {
    for (double k : distortion) {
      if (k != 0) return true;
    }
    return false;
  }

  // Pixel of a point given in the camera frame (z > 0).
  Eigen::Vector2d ProjectFromCam(const Eigen::Vector3d& point_in_cam) const {
    return {fx * point_in_cam.x() / point_in_cam.z() + cx,
            fy * point_in_cam.y() / point_in_cam.z() + cy};
  }
  Eigen::Vector2d Project(const Eigen::Vector3d& point_in_world) const {
    return ProjectFromCam(cam_from_world * point_in_world);
  }
  // Pixel of a world point and d(pixel)/d(point_in_world).
  Eigen::Vector2d ProjectWithJacobian(const Eigen::Vector3d& point_in_world,
                                      Eigen::Matrix<double, 2, 3>* d_pixel_d_point_in_world) const;
  // Camera centre in W.
  Eigen::Vector3d CentreInWorld() const { return cam_from_world.inverse().translation(); }
  // Scales intrinsics and image size (a resolution change: the image's continuous extent scales).
  Camera Scaled(double factor) const;
  // The camera of the next level of cv::pyrDown: pixel i there is centred on pixel 2i here.
  Camera HalvedForPyramid() const;
};

// OpenCV's lens model on normalised image coordinates (x/z, y/z): r² = x² + y²,
//   x' = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²),
//   y' = y (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2 y²) + 2 p2 x y,
// with distortion = (k1, k2, p1, p2, k3): where the lens puts the ray of the pinhole point (x, y).
Eigen::Vector2d DistortNormalized(const Eigen::Vector2d& xy, const std::array<double, 5>& k);
// Its inverse by fixed-point iteration, as OpenCV's undistortPoints (converged to 1e-12, or the
// last of 50 iterations).
Eigen::Vector2d UndistortNormalized(const Eigen::Vector2d& distorted_xy,
                                    const std::array<double, 5>& k);

// docs/contracts.md's default (the constants above).
Camera DefaultCamera();

// A camera at `centre_in_world` looking at `target_in_world` with no roll (image down = -z_W as
// far as the view direction allows). Throws RunError when the two points are closer than
// kMinLookAtDistanceM (no view direction; scenario files are refused before that).
Eigen::Isometry3d CamFromWorldLookAt(const Eigen::Vector3d& centre_in_world,
                                     const Eigen::Vector3d& target_in_world);

// Ranges camera.json is held to (ReadCameraJson); each refusal names the file, the field and the
// range. Focal lengths are relative to the image side (fx to width, fy to height); the principal
// point lies within [-1, 2] x the side; every rotation entry within 1 + 1e-6.
inline constexpr int kMinImageSidePx = 16;
inline constexpr int kMaxImageSidePx = 8192;
inline constexpr double kMinFocalPerSide = 0.05;  // x the image side, pixels
inline constexpr double kMaxFocalPerSide = 50;
inline constexpr double kMinFps = 0.1;
inline constexpr double kMaxFps = 10000;
inline constexpr double kMaxCameraTranslationM = 1e4;  // |each coordinate| of the centre
inline constexpr double kRotationTolerance = 1e-6;     // max |R^T R - I| entry
inline constexpr double kMinLookAtDistanceM = 1e-6;
inline constexpr double kMaxDistortionCoefficient = 100;  // |each of k1, k2, p1, p2, k3|

// camera.json: {"width", "height", "fx", "fy", "cx", "cy", "fps",
//               "world_from_cam": {"rotation": [[3x3 row-major]], "translation": [x, y, z]},
//               "model": "pinhole" | "opencv", "distortion": [k1, k2, p1, p2, k3]}
// translation is the camera centre in W; rotation's columns are the camera axes in W. "model" and
// "distortion" are optional: "opencv" needs "distortion", "pinhole" refuses a non-zero one.
std::string CameraToJson(const Camera& camera);
// Throws InputError naming the file and field (and the allowed range): missing, wrong type, a key
// repeated in one object, any value outside the ranges above, a rotation that is not orthonormal.
Camera ReadCameraJson(const std::string& path);
Camera CameraFromJsonText(const std::string& text, const std::string& path_for_errors);

}  // namespace skiskill
