#include "body/camera_calibration.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/error.h"

namespace skiskill {
namespace {

constexpr int kNumUnknowns = 5;  // height, pitch, focal, distance, lateral
using Params = Eigen::Matrix<double, kNumUnknowns, 1>;

Camera CameraFromParams(const Params& p, const MarkerCalibrationOptions& options) {
  Camera camera;
  camera.width = options.width;
  camera.height = options.height;
  camera.fx = camera.fy = p[2];
  camera.cx = options.cx >= 0 ? options.cx : (options.width - 1) / 2.0;
  camera.cy = options.cy >= 0 ? options.cy : (options.height - 1) / 2.0;
  camera.fps = options.fps;
  const Eigen::Vector3d centre(p[3], p[4], p[0]);
  const Eigen::Vector3d forward(-std::cos(p[1]), 0, -std::sin(p[1]));
  camera.cam_from_world = CamFromWorldLookAt(centre, centre + forward);
  return camera;
}

// Marker pixels minus the observed ones (u, v interleaved); false when a marker is not in front
// of the camera or the parameters leave the physical range.
bool Residuals(const Params& p, const std::vector<Eigen::Vector2d>& observed,
               const MarkerCalibrationOptions& options, Eigen::VectorXd* residuals) {
  if (!p.allFinite() || p[0] <= 0 || p[2] <= 0 || std::abs(p[1]) >= std::numbers::pi / 2)
    return false;
  const Camera camera = CameraFromParams(p, options);
  residuals->resize(2 * observed.size());
  for (size_t i = 0; i < observed.size(); ++i) {
    const Eigen::Vector3d marker_in_world(-static_cast<double>(i) * options.spacing_m, 0, 0);
    const Eigen::Vector3d marker_in_cam = camera.cam_from_world * marker_in_world;
    if (marker_in_cam.z() <= 1e-3) return false;
    const Eigen::Vector2d pixel = camera.ProjectFromCam(marker_in_cam);
    residuals->segment<2>(2 * i) = pixel - observed[i];
  }
  return true;
}

struct Fit {
  Params p;
  double cost = std::numeric_limits<double>::infinity();  // sum of squared residuals, px²
  Eigen::MatrixXd jacobian;
};

// Levenberg-Marquardt from `start`, the Jacobian by central differences; `free[k]` false holds
// unknown k at its start value.
Fit Solve(const Params& start, const std::array<bool, kNumUnknowns>& free,
          const std::vector<Eigen::Vector2d>& observed, const MarkerCalibrationOptions& options) {
  Fit fit;
  fit.p = start;
  Eigen::VectorXd r;
  if (!Residuals(fit.p, observed, options, &r)) return fit;
  fit.cost = r.squaredNorm();
  const int m = static_cast<int>(r.size());
  double lambda = 1e-3;
  auto jacobian_at = [&](const Params& p, Eigen::MatrixXd* J) {
    J->setZero(m, kNumUnknowns);
    Eigen::VectorXd plus, minus;
    for (int k = 0; k < kNumUnknowns; ++k) {
      if (!free[k]) continue;
      const double h = 1e-6 * std::max(1.0, std::abs(p[k]));
      Params a = p, b = p;
      a[k] += h;
      b[k] -= h;
      if (!Residuals(a, observed, options, &plus) || !Residuals(b, observed, options, &minus))
        return false;
      J->col(k) = (plus - minus) / (2 * h);
    }
    return true;
  };
  Eigen::MatrixXd J;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (!jacobian_at(fit.p, &J)) break;
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool accepted = false;
    for (int attempt = 0; attempt < 20 && !accepted; ++attempt) {
      Eigen::MatrixXd A = H;
      for (int k = 0; k < kNumUnknowns; ++k) {
        if (free[k]) {
          A(k, k) += lambda * std::max(H(k, k), 1e-12);
        } else {
          A.row(k).setZero();
          A.col(k).setZero();
          A(k, k) = 1;
        }
      }
      Eigen::VectorXd rhs = -g;
      for (int k = 0; k < kNumUnknowns; ++k) {
        if (!free[k]) rhs[k] = 0;
      }
      const Params step = A.ldlt().solve(rhs);
      Eigen::VectorXd trial_r;
      const Params trial = fit.p + step;
      if (step.allFinite() && Residuals(trial, observed, options, &trial_r) &&
          trial_r.squaredNorm() < fit.cost) {
        const double decrease = fit.cost - trial_r.squaredNorm();
        fit.p = trial;
        r = trial_r;
        fit.cost = trial_r.squaredNorm();
        lambda = std::max(lambda / 3, 1e-12);
        accepted = true;
        if (decrease <= 1e-14 * (1 + fit.cost)) iteration = options.max_iterations;  // converged
      } else {
        lambda *= 4;
      }
    }
    if (!accepted) break;
  }
  jacobian_at(fit.p, &fit.jacobian);
  return fit;
}

}  // namespace

double FocalPxFromMm(double focal_mm, double sensor_width_mm, int width_px) {
  if (!(std::isfinite(focal_mm) && focal_mm > 0))
    throw InputError("", "--focal-mm", "expected a positive focal length in mm");
  if (!(std::isfinite(sensor_width_mm) && sensor_width_mm > 0))
    throw InputError("", "--sensor-width-mm", "expected a positive sensor width in mm");
  return focal_mm / sensor_width_mm * width_px;
}

double FocalPxFromFieldOfView(double horizontal_fov_deg, int width_px) {
  if (!(std::isfinite(horizontal_fov_deg) && horizontal_fov_deg > 0 && horizontal_fov_deg < 180))
    throw InputError("", "--fov-deg", "expected a horizontal field of view in (0, 180) degrees");
  return width_px / 2.0 / std::tan(horizontal_fov_deg * std::numbers::pi / 360);
}

bool MarkerCalibrationOptions::Check(std::string* why) const {
  if (!(std::isfinite(spacing_m) && spacing_m > 0))
    return *why = "the marker spacing must be a positive number of metres", false;
  if (width < kMinImageSidePx || width > kMaxImageSidePx || height < kMinImageSidePx ||
      height > kMaxImageSidePx)
    return *why = "the image size must be 16 to 8192 pixels a side", false;
  if (!(std::isfinite(fps) && fps >= kMinFps && fps <= kMaxFps))
    return *why = "fps must be in [0.1, 10000]", false;
  if (!(std::isfinite(focal_px) && focal_px >= 0))
    return *why = "a given focal length must be a positive number of pixels", false;
  if (focal_px > 0 && (focal_px < kMinFocalPerSide * width || focal_px > kMaxFocalPerSide * width))
    return *why = "a given focal length must be 0.05 to 50 times the image width", false;
  if (!(std::isfinite(height_m) && height_m >= 0 && height_m <= kMaxCameraTranslationM))
    return *why = "a given camera height must be a positive number of metres", false;
  if (focal_px == 0 && height_m == 0)
    return *why =
               "markers on one line fix the camera only with its focal length or its height "
               "given (a one-parameter family of cameras sees them alike)",
           false;
  if (max_iterations < 1) return *why = "max_iterations must be >= 1", false;
  if (!(std::isfinite(cx) && std::isfinite(cy) && cx < 2 * width && cy < 2 * height))
    return *why = "the principal point must lie within twice the image size", false;
  return true;
}

MarkerCalibration CalibrateFromMarkers(const std::vector<Eigen::Vector2d>& markers,
                                       const MarkerCalibrationOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw InputError("", "marker calibration", why);
  if (markers.size() < 3) {
    throw InputError(
        "", "markers",
        "at least 3 markers are needed (found " + std::to_string(markers.size()) + ")");
  }
  for (size_t i = 0; i < markers.size(); ++i) {
    const Eigen::Vector2d& m = markers[i];
    const std::string which = "marker " + std::to_string(i + 1);
    if (!m.allFinite() || m.x() < -0.5 || m.y() < -0.5 || m.x() > options.width - 0.5 ||
        m.y() > options.height - 0.5) {
      throw InputError("", "markers", which + " lies outside the image");
    }
    if (i > 0 && !(m.y() < markers[i - 1].y())) {
      throw InputError("", "markers",
                       which +
                           " is not higher in the image than the one before: give the "
                           "markers nearest first, each farther one higher");
    }
  }
  const bool focal_known = options.focal_px > 0, height_known = options.height_m > 0;
  std::array<bool, kNumUnknowns> free = {!height_known, true, !focal_known, true, true};
  const double cx = options.cx >= 0 ? options.cx : (options.width - 1) / 2.0;
  const double cy = options.cy >= 0 ? options.cy : (options.height - 1) / 2.0;
  Fit best;
  const double focal_starts[] = {0.7, 1.2, 2.5, 5.0};
  const double pitch_starts_deg[] = {1, 5, 10, 20, 35};
  const std::vector<double> height_starts =
      height_known ? std::vector<double>{options.height_m} : std::vector<double>{1.0, 3.0};
  for (double focal_factor : focal_starts) {
    const double f = focal_known ? options.focal_px : focal_factor * options.width;
    for (double pitch_deg : pitch_starts_deg) {
      for (double h : height_starts) {
        const double pitch = pitch_deg * std::numbers::pi / 180;
        // The first marker's depression below the horizon gives its distance for this start.
        const double depression = pitch + std::atan((markers[0].y() - cy) / f);
        if (depression <= 0.01) continue;
        const double distance = h / std::tan(depression);
        const double lateral = -(markers[0].x() - cx) * distance / f;
        Params start;
        start << h, pitch, f, distance, lateral;
        Fit fit = Solve(start, free, markers, options);
        if (fit.cost < best.cost) best = std::move(fit);
      }
    }
    if (focal_known) break;
  }
  if (!std::isfinite(best.cost)) {
    throw RunError(
        "no camera on the markers' side puts every marker in front of it: check the "
        "markers' pixels and their order");
  }
  MarkerCalibration result;
  result.camera = CameraFromParams(best.p, options);
  result.height_m = best.p[0];
  result.pitch_rad = best.p[1];
  result.focal_px = best.p[2];
  result.distance_m = best.p[3];
  result.lateral_m = best.p[4];
  const int m = static_cast<int>(2 * markers.size());
  const int unknowns = 5 - focal_known - height_known;
  result.rms_px = std::sqrt(best.cost / m);
  Eigen::VectorXd r;
  Residuals(best.p, markers, options, &r);
  for (size_t i = 0; i < markers.size(); ++i)
    result.max_px = std::max(result.max_px, r.segment<2>(2 * i).norm());
  // Covariance of the free unknowns, with the residuals' own variance (pixel noise not assumed).
  std::vector<int> index;
  for (int k = 0; k < kNumUnknowns; ++k) {
    if (free[k]) index.push_back(k);
  }
  Eigen::MatrixXd Jf(m, index.size());
  for (size_t j = 0; j < index.size(); ++j) Jf.col(j) = best.jacobian.col(index[j]);
  const double variance = best.cost / std::max(1, m - unknowns);
  const Eigen::MatrixXd normal = Jf.transpose() * Jf;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(normal);
  std::vector<std::string> poor;
  if (!lu.isInvertible()) {
    poor.push_back("the markers do not determine the camera (a degenerate set)");
  } else {
    const Eigen::MatrixXd covariance = variance * lu.inverse();
    for (size_t j = 0; j < index.size(); ++j)
      result.standard_error[index[j]] = std::sqrt(std::max(0.0, covariance(j, j)));
    const auto& se = result.standard_error;
    if (se[0] > 0.05 * result.height_m) poor.push_back("height");  // (0 when given)
    if (se[1] > 1.0 * std::numbers::pi / 180) poor.push_back("pitch");
    if (se[2] > 0.05 * result.focal_px) poor.push_back("focal length");
    if (se[3] > 0.05 * result.distance_m) poor.push_back("distance");
  }
  if (result.rms_px > 2) {
    poor.push_back("the markers fit the model only to " + std::to_string(result.rms_px) +
                   " px RMS (not on one line parallel to the optical axis, or lens distortion)");
  }
  result.well_determined = poor.empty();
  if (poor.empty()) {
    result.message = "ok";
  } else {
    result.message = "poorly determined:";
    for (size_t i = 0; i < poor.size(); ++i) result.message += (i ? ", " : " ") + poor[i];
  }
  return result;
}

}  // namespace skiskill
