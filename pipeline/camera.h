// `skiskill camera`: camera.json from what a coach can measure (docs/contracts.md, "skiskill
// camera"). Intrinsics from a focal length in pixels, in millimetres with the sensor width, a
// field of view, or an OpenCV calibration file (with its lens distortion); the pose from a
// position and a look-at point, or from slalom markers on the snow (body/camera_calibration.h).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "body/camera.h"
#include "body/camera_calibration.h"

namespace skiskill {

struct CameraRequest {
  std::string out_path;       // camera.json to write
  bool force = false;         // replace an existing file
  bool accept_poorly_determined = false;  // write a calibration the markers leave poorly determined
  int width = 0, height = 0;  // image size, pixels (0: from the OpenCV file)
  double fps = 30;            // frames per second of the clip
  // Intrinsics: at most one of these (none: the markers solve the focal length, which then needs
  // height_m).
  double focal_px = 0;         // pixels
  double focal_mm = 0;         // with sensor_width_mm
  double sensor_width_mm = 0;  // the sensor's width, mm
  double fov_deg = 0;          // horizontal field of view, degrees
  std::string opencv_path;     // cv::FileStorage YAML: camera_matrix, distortion_coefficients
  // Pose: position and look-at (metres, in W), or markers.
  std::optional<Eigen::Vector3d> position_m, look_at_m;
  std::string markers_path;  // CSV "u,v", one marker a row, nearest first
  double spacing_m = 0;      // the markers' spacing along their line
  double height_m = 0;       // the camera's measured height above the snow (markers mode)
};

struct CameraResult {
  Camera camera;
  std::optional<MarkerCalibration> markers;  // in markers mode
  std::string summary;                       // what was solved, for the terminal
};

// Writes request.out_path whole (camera.json, with a "calibration" record in markers mode).
// InputError for bad or conflicting options and unreadable files (naming them), an --out that is a
// folder, or one that exists without --force; a length or angle given that is not a positive
// finite number (0 is "not given"); --spacing or --height without --markers. RunError (nothing
// written) for markers that leave the camera poorly determined, unless accept_poorly_determined.
CameraResult RunCamera(const CameraRequest& request);

// What the camera.json a clip is read with says of its own calibration, for `track` and `fit`,
// which warn of it: "" when it has no "calibration" record, its markers fit is well determined, or
// the file cannot be read (opening the clip says why); otherwise the record's message ("poorly
// determined: ...") and what it means for a track. The camera.json is CameraFileOfClip's, the one
// OpenFrames reads.
std::string PoorCalibrationWarning(const std::string& clip, const std::string& camera_path);

}  // namespace skiskill
