// `skiskill camera`'s options: they fill a CameraRequest (pipeline/camera.h) and print the
// summary RunCamera returns.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "pipeline/camera.h"
#include "tools/commands.h"

namespace skiskill {

std::function<int()> DefineCameraCommand(CLI::App* app) {
  auto request = std::make_shared<CameraRequest>();
  auto size = std::make_shared<std::string>();
  auto position = std::make_shared<std::vector<double>>();
  auto look_at = std::make_shared<std::vector<double>>();
  app->add_option("--out", request->out_path, "camera.json to write")->required();
  app->add_option("--size", *size, "image size WIDTHxHEIGHT, pixels (or from --opencv)");
  app->add_option("--fps", request->fps, "frames per second of the clip")->capture_default_str();
  app->add_option("--focal-px", request->focal_px, "focal length, pixels")
      ->check(CLI::PositiveNumber);
  app->add_option("--focal-mm", request->focal_mm, "focal length, mm (with --sensor-width-mm)")
      ->check(CLI::PositiveNumber);
  app->add_option("--sensor-width-mm", request->sensor_width_mm, "the sensor's width, mm")
      ->check(CLI::PositiveNumber);
  app->add_option("--fov-deg", request->fov_deg, "horizontal field of view, degrees")
      ->check(CLI::PositiveNumber);
  app->add_option("--opencv", request->opencv_path,
                  "OpenCV calibration file (camera_matrix, distortion_coefficients)");
  app->add_option("--position", *position, "camera centre X,Y,Z in W, metres")
      ->delimiter(',')
      ->expected(3);
  app->add_option("--look-at", *look_at, "a point X,Y,Z in W the optical axis passes through")
      ->delimiter(',')
      ->expected(3);
  app->add_option("--markers", request->markers_path,
                  "CSV \"u,v\" of slalom markers on one line parallel to the optical axis, "
                  "nearest first (W's origin is the first)");
  app->add_option("--spacing", request->spacing_m, "the markers' spacing, metres")
      ->check(CLI::PositiveNumber);
  app->add_option("--height", request->height_m,
                  "the camera's height above the snow, metres (markers mode, when the focal "
                  "length is not given)")
      ->check(CLI::PositiveNumber);
  app->add_flag("--force", request->force, "replace an existing --out");
  app->add_flag("--accept-poorly-determined", request->accept_poorly_determined,
                "write a markers calibration that is poorly determined anyway (camera.json says "
                "\"well_determined\": false, and track and fit warn of it)");
  return [=] {
    if (!size->empty()) {
      int w = 0, h = 0;
      char x = 0, extra = 0;
      std::istringstream in(*size);
      if (!(in >> w >> x >> h) || x != 'x' || (in >> extra)) {
        throw InputError("", "--size", "expected WIDTHxHEIGHT, such as 640x480");
      }
      request->width = w;
      request->height = h;
    }
    if (!position->empty())
      request->position_m = Eigen::Vector3d((*position)[0], (*position)[1], (*position)[2]);
    if (!look_at->empty())
      request->look_at_m = Eigen::Vector3d((*look_at)[0], (*look_at)[1], (*look_at)[2]);
    const CameraResult result = RunCamera(*request);
    std::cout << result.summary;
    return 0;
  };
}

}  // namespace skiskill
