#include "pipeline/camera.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "pipeline/parse_number.h"
#include "tracker/frame_source.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

std::string Trim(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

// The markers file: a header "u,v", then one "u,v" row per marker, nearest first.
std::vector<Eigen::Vector2d> ReadMarkers(const std::string& path) {
  std::istringstream text(ReadFileOrThrow(path));
  std::string line;
  std::vector<Eigen::Vector2d> markers;
  int number = 0;
  bool header = false;
  while (std::getline(text, line)) {
    ++number;
    line = Trim(line);
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(number);
    if (!header) {
      if (line != "u,v") throw InputError(path, where, "expected the header \"u,v\"");
      header = true;
      continue;
    }
    const size_t comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw InputError(path, where, "expected two numbers \"u,v\" (pixels)");
    Eigen::Vector2d pixel;
    const std::string fields[2] = {Trim(line.substr(0, comma)), Trim(line.substr(comma + 1))};
    for (int i = 0; i < 2; ++i) {
      const std::optional<double> value = ParseFiniteNumber(fields[i]);
      if (!value)
        throw InputError(path, where, "\"" + fields[i] + "\" is not a finite number of pixels");
      pixel[i] = *value;
    }
    markers.push_back(pixel);
  }
  if (!header) throw InputError(path, "", "empty: expected a header \"u,v\" and a row a marker");
  return markers;
}

struct OpenCvCalibration {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};
  int width = 0, height = 0;  // 0 when the file does not say
};

// An OpenCV calibration file (cv::FileStorage YAML or XML, as calibrateCamera's samples write):
// camera_matrix (3x3), distortion_coefficients (4 or 5: k1 k2 p1 p2 [k3]), and optionally
// image_width and image_height.
OpenCvCalibration ReadOpenCvCalibration(const std::string& path) {
  ReadFileOrThrow(path);  // names the file when it cannot be read at all
  OpenCvCalibration calibration;
  try {
    cv::FileStorage storage(path, cv::FileStorage::READ);
    if (!storage.isOpened())
      throw InputError(path, "", "not an OpenCV calibration file (cv::FileStorage)");
    cv::Mat k, d;
    storage["camera_matrix"] >> k;
    storage["distortion_coefficients"] >> d;
    if (k.empty()) throw InputError(path, "camera_matrix", "missing");
    if (k.rows != 3 || k.cols != 3) throw InputError(path, "camera_matrix", "expected 3x3");
    k.convertTo(k, CV_64F);
    if (k.at<double>(0, 1) != 0 || k.at<double>(1, 0) != 0 || k.at<double>(2, 0) != 0 ||
        k.at<double>(2, 1) != 0 || k.at<double>(2, 2) != 1) {
      throw InputError(path, "camera_matrix", "expected [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
    }
    calibration.fx = k.at<double>(0, 0);
    calibration.fy = k.at<double>(1, 1);
    calibration.cx = k.at<double>(0, 2);
    calibration.cy = k.at<double>(1, 2);
    if (!d.empty()) {
      d.convertTo(d, CV_64F);
      const int n = static_cast<int>(d.total());
      if (n != 4 && n != 5) {
        throw InputError(path, "distortion_coefficients",
                         "expected 4 or 5 (k1 k2 p1 p2 [k3]); the rational and thin-prism models "
                         "(8, 12, 14) are not supported, found " +
                             std::to_string(n));
      }
      for (int i = 0; i < n; ++i) calibration.distortion[i] = d.at<double>(i);
    }
    if (!storage["image_width"].empty())
      calibration.width = static_cast<int>(storage["image_width"]);
    if (!storage["image_height"].empty())
      calibration.height = static_cast<int>(storage["image_height"]);
  } catch (const cv::Exception& e) {
    throw InputError(path, "", std::string("not a readable OpenCV calibration file: ") + e.msg);
  }
  return calibration;
}

void CheckOutPath(const CameraRequest& request) {
  if (request.out_path.empty()) throw InputError("", "--out", "required: the camera.json to write");
  std::error_code error;
  if (fs::is_directory(request.out_path, error)) {
    throw InputError(request.out_path, "--out", "is a folder: name the camera.json file to write");
  }
  // An input is never replaced, --force or not.
  for (const auto& [flag, input] :
       {std::pair<const char*, std::string>{"--markers", request.markers_path},
        {"--opencv", request.opencv_path}}) {
    if (!input.empty() && fs::exists(input, error) &&
        fs::equivalent(input, request.out_path, error)) {
      throw InputError(
          request.out_path, "--out",
          std::string("is the ") + flag + " file, an input: name another file for camera.json");
    }
  }
  if (fs::exists(request.out_path, error) && !request.force) {
    throw InputError(request.out_path, "--out", "exists: pass --force to replace it");
  }
}

std::string Fixed(double value, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

}  // namespace

CameraResult RunCamera(const CameraRequest& request) {
  CheckOutPath(request);
  // 0 is "not given"; anything else must be a length or an angle.
  for (const auto& [flag, value] : {std::pair<const char*, double>{"--focal-px", request.focal_px},
                                    {"--focal-mm", request.focal_mm},
                                    {"--sensor-width-mm", request.sensor_width_mm},
                                    {"--fov-deg", request.fov_deg},
                                    {"--spacing", request.spacing_m},
                                    {"--height", request.height_m}}) {
    if (value != 0 && !(std::isfinite(value) && value > 0)) {
      throw InputError("", flag, "must be a positive finite number");
    }
  }
  const int intrinsics = (request.focal_px > 0) +
                         (request.focal_mm > 0 || request.sensor_width_mm > 0) +
                         (request.fov_deg > 0) + !request.opencv_path.empty();
  if (intrinsics > 1) {
    throw InputError(
        "", "intrinsics",
        "give one of --focal-px, --focal-mm with --sensor-width-mm, --fov-deg, --opencv");
  }
  const bool look_at = request.position_m.has_value() || request.look_at_m.has_value();
  const bool markers_mode = !request.markers_path.empty();
  if (look_at == markers_mode) {
    throw InputError("", "pose",
                     "give the camera's pose either as --position and --look-at, or as --markers "
                     "with --spacing");
  }
  if (look_at && !(request.position_m && request.look_at_m))
    throw InputError("", "pose", "--position and --look-at go together");
  if (look_at && (request.spacing_m != 0 || request.height_m != 0)) {
    throw InputError("", request.spacing_m != 0 ? "--spacing" : "--height",
                     "only with --markers: --position and --look-at give the whole pose");
  }

  Camera camera;
  camera.fps = request.fps;
  camera.width = request.width;
  camera.height = request.height;
  double focal = 0;
  std::optional<OpenCvCalibration> calibration;
  if (!request.opencv_path.empty()) {
    calibration = ReadOpenCvCalibration(request.opencv_path);
    if (camera.width == 0) camera.width = calibration->width;
    if (camera.height == 0) camera.height = calibration->height;
    if ((calibration->width && calibration->width != camera.width) ||
        (calibration->height && calibration->height != camera.height)) {
      throw InputError(request.opencv_path, "image_width",
                       "the calibration is for " + std::to_string(calibration->width) + "x" +
                           std::to_string(calibration->height) + ", --size says " +
                           std::to_string(camera.width) + "x" + std::to_string(camera.height));
    }
  }
  if (camera.width < kMinImageSidePx || camera.width > kMaxImageSidePx ||
      camera.height < kMinImageSidePx || camera.height > kMaxImageSidePx) {
    throw InputError("", "--size", "expected WIDTHxHEIGHT, 16 to 8192 pixels a side");
  }
  camera.cx = (camera.width - 1) / 2.0;
  camera.cy = (camera.height - 1) / 2.0;
  if (request.focal_px > 0) focal = request.focal_px;
  if (request.focal_mm > 0 || request.sensor_width_mm > 0)
    focal = FocalPxFromMm(request.focal_mm, request.sensor_width_mm, camera.width);
  if (request.fov_deg > 0) focal = FocalPxFromFieldOfView(request.fov_deg, camera.width);
  if (calibration) {
    camera.cx = calibration->cx;
    camera.cy = calibration->cy;
    camera.distortion = calibration->distortion;
  }

  CameraResult result;
  if (look_at) {
    if (!calibration && focal == 0)
      throw InputError("", "intrinsics",
                       "--position/--look-at needs a focal length: --focal-px, --focal-mm with "
                       "--sensor-width-mm, --fov-deg or --opencv");
    camera.fx = camera.fy = focal;
    if (calibration) {
      camera.fx = calibration->fx;
      camera.fy = calibration->fy;
    }
    try {
      camera.cam_from_world = CamFromWorldLookAt(*request.position_m, *request.look_at_m);
    } catch (const RunError& e) {
      throw InputError("", "--look-at", e.what());
    }
  } else {
    if (!(request.spacing_m > 0))
      throw InputError("", "--spacing", "required with --markers: the markers' spacing, metres");
    std::vector<Eigen::Vector2d> markers = ReadMarkers(request.markers_path);
    MarkerCalibrationOptions options;
    options.spacing_m = request.spacing_m;
    options.width = camera.width;
    options.height = camera.height;
    options.fps = request.fps;
    options.height_m = request.height_m;
    options.cx = camera.cx;
    options.cy = camera.cy;
    options.focal_px = focal;
    if (calibration) {
      // The fit is a pinhole's with square pixels: the markers are undistorted first.
      if (std::abs(calibration->fx - calibration->fy) > 0.01 * calibration->fx) {
        throw InputError(
            request.opencv_path, "camera_matrix",
            "the markers' fit assumes square pixels; fx and fy differ by more than 1%");
      }
      options.focal_px = (calibration->fx + calibration->fy) / 2;
      for (Eigen::Vector2d& m : markers) {
        const Eigen::Vector2d xy = UndistortNormalized(
            {(m.x() - camera.cx) / calibration->fx, (m.y() - camera.cy) / calibration->fy},
            calibration->distortion);
        m = {calibration->fx * xy.x() + camera.cx, calibration->fy * xy.y() + camera.cy};
      }
    }
    MarkerCalibration solved;
    try {
      solved = CalibrateFromMarkers(markers, options);
    } catch (const InputError& e) {
      throw InputError(request.markers_path, "", e.what());
    }
    const std::array<double, 5> distortion = camera.distortion;
    camera = solved.camera;
    camera.distortion = distortion;
    if (calibration) {
      camera.fx = calibration->fx;
      camera.fy = calibration->fy;
    }
    result.markers = solved;
    const auto& se = solved.standard_error;
    result.summary = std::to_string(markers.size()) + " markers fitted to " +
                     Fixed(solved.rms_px, 2) + " px RMS (largest " + Fixed(solved.max_px, 2) +
                     " px)\n  height " + Fixed(solved.height_m, 3) + " m" +
                     (request.height_m > 0 ? " (given)" : " +- " + Fixed(se[0], 3)) + ", pitch " +
                     Fixed(solved.pitch_rad * 180 / std::numbers::pi, 2) + " deg +- " +
                     Fixed(se[1] * 180 / std::numbers::pi, 2) + ", focal " +
                     Fixed(solved.focal_px, 1) + " px" +
                     (options.focal_px > 0 ? " (given)" : " +- " + Fixed(se[2], 1)) +
                     "\n  distance " + Fixed(solved.distance_m, 2) + " m +- " + Fixed(se[3], 2) +
                     " from the first marker, " + Fixed(solved.lateral_m, 2) + " m +- " +
                     Fixed(se[4], 2) + " along +y from its line\n  " + solved.message + "\n";
    if (!solved.well_determined && !request.accept_poorly_determined) {
      throw RunError(request.markers_path + ": the camera is " + solved.message +
                     "; nothing written (more markers, a farther spread, or the focal length or "
                     "height measured; --accept-poorly-determined writes it anyway, marked "
                     "\"well_determined\": false)\n" +
                     result.summary);
    }
  }
  // The camera as it will be read back: the same ranges as any camera.json.
  std::string text = CameraToJson(camera);
  try {
    CameraFromJsonText(text, "the camera these options give");
  } catch (const InputError& e) {
    throw InputError("", "options", e.what());
  }
  if (result.markers) {
    nlohmann::ordered_json json = nlohmann::ordered_json::parse(text);
    const MarkerCalibration& m = *result.markers;
    json["calibration"] = {{"method", "markers"},
                           {"markers", request.markers_path},
                           {"spacing_m", request.spacing_m},
                           {"height_m", m.height_m},
                           {"pitch_rad", m.pitch_rad},
                           {"focal_px", m.focal_px},
                           {"distance_m", m.distance_m},
                           {"lateral_m", m.lateral_m},
                           {"standard_error",
                            {{"height_m", m.standard_error[0]},
                             {"pitch_rad", m.standard_error[1]},
                             {"focal_px", m.standard_error[2]},
                             {"distance_m", m.standard_error[3]},
                             {"lateral_m", m.standard_error[4]}}},
                           {"rms_px", m.rms_px},
                           {"max_px", m.max_px},
                           {"well_determined", m.well_determined},
                           {"message", m.message}};
    text = json.dump(2) + "\n";
  }
  WriteFileAtomically(request.out_path, text);
  const Eigen::Vector3d centre = camera.CentreInWorld();
  result.summary = request.out_path + ": " + std::to_string(camera.width) + "x" +
                   std::to_string(camera.height) + ", fx " + Fixed(camera.fx, 1) + " fy " +
                   Fixed(camera.fy, 1) + " px, centre (" + Fixed(centre.x(), 3) + ", " +
                   Fixed(centre.y(), 3) + ", " + Fixed(centre.z(), 3) + ") m in W, " +
                   Fixed(camera.fps, 3) + " fps" +
                   (camera.HasDistortion() ? ", lens distortion (undone on input frames)" : "") +
                   "\n" + result.summary;
  result.camera = camera;
  return result;
}

std::string PoorCalibrationWarning(const std::string& clip, const std::string& camera_path) {
  const std::string path = CameraFileOfClip(clip, camera_path);
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(ReadFileOrThrow(path));
  } catch (const std::exception&) {
    return "";  // opening the clip says what is wrong with it
  }
  if (!json.is_object() || !json.contains("calibration")) return "";
  const nlohmann::json& calibration = json["calibration"];
  if (!calibration.is_object() || !calibration.contains("well_determined") ||
      calibration["well_determined"] != false) {
    return "";
  }
  const nlohmann::json message = calibration.value("message", nlohmann::json());
  return path + ": the camera was calibrated from markers that leave it " +
         (message.is_string() ? message.get<std::string>() : std::string("poorly determined")) +
         " (written with --accept-poorly-determined): the tracked pose, and every length and "
         "speed, inherit its error";
}

}  // namespace skiskill
