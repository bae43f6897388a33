// A camera from what a coach can measure (docs/contracts.md, "skiskill camera"): a focal length in
// millimetres or a field of view, a position and a look-at point, or the paper's set-up of slalom
// markers at a known equal spacing on a line parallel to the optical axis.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "body/camera.h"

namespace skiskill {

// Focal length in pixels from a lens's focal length and the sensor's width (both mm): the image
// width spans the sensor width. Throws InputError(field) for a non-positive or non-finite value.
double FocalPxFromMm(double focal_mm, double sensor_width_mm, int width_px);
// Focal length in pixels from the horizontal field of view, degrees, in (0, 180).
double FocalPxFromFieldOfView(double horizontal_fov_deg, int width_px);

// The markers fix only four combinations of the five unknowns (height, pitch, focal length,
// distance, lateral offset): points on one line parallel to the optical axis are seen alike by a
// one-parameter family of cameras (a longer lens farther up and pitched less; the test builds two).
// So one of the focal length or the camera's height must be given; the markers give the rest.
struct MarkerCalibrationOptions {
  double spacing_m = 0;  // distance between neighbouring markers along the line, m (> 0)
  int width = 640;       // image size, pixels
  int height = 480;
  double fps = 30;           // frames per second of the clip, written into the camera
  double cx = -1, cy = -1;   // principal point, pixels; < 0: the image centre
  double focal_px = 0;       // > 0: the focal length is known (fx = fy), pixels
  double height_m = 0;       // > 0: the camera centre's height above the snow is known, m
  int max_iterations = 200;  // Levenberg-Marquardt iterations per start

  bool Check(std::string* why) const;  // also: at least one of focal_px and height_m is given
};

// The paper's set-up, solved. W as docs/contracts.md has it (x along the line toward the camera,
// y to the left, z up) with its origin at the first marker given, on the snow: marker i is at
// W (-i * spacing_m, 0, 0). The camera looks along -x (no yaw, no roll), pitched down by pitch_rad,
// with square pixels and its principal point at (cx, cy) (by default the image centre).
struct MarkerCalibration {
  Camera camera;
  double height_m = 0;    // the camera centre's height above the snow
  double pitch_rad = 0;   // downward tilt of the optical axis
  double focal_px = 0;    // fx = fy
  double distance_m = 0;  // the camera centre's x: its distance from the first marker along x
  double lateral_m = 0;   // the camera centre's y: its offset from the markers' line (+ left)
  double rms_px = 0;      // reprojection error of the markers, RMS over both coordinates
  double max_px = 0;      // the largest marker's reprojection distance
  // Standard errors of (height_m, pitch_rad, focal_px, distance_m, lateral_m), from the fit's
  // covariance with the residuals' own scale; 0 when the fit is exactly determined.
  std::array<double, 5> standard_error{};
  // Standard errors of height, focal length and distance within 5%, of pitch within 1 degree, and
  // the markers fitted within 2 px RMS; else `message` names what is not.
  bool well_determined = false;
  std::string message;  // what is poorly determined, or "ok"
};

// Throws InputError("markers", ...) for fewer than 3 markers (6 coordinates for at most 4
// unknowns, so that the fit checks itself), a marker outside the image or out of order (each
// farther marker higher in the image), and RunError when no start converges to markers in front of
// the camera.
MarkerCalibration CalibrateFromMarkers(const std::vector<Eigen::Vector2d>& marker_pixels,
                                       const MarkerCalibrationOptions& options);

}  // namespace skiskill
