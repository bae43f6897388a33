#include "tracker/tracker.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/elapsed.h"
#include "common/error.h"
#include "render/overlay.h"
#include "tracker/solve_steps.h"

namespace skiskill {
namespace {

constexpr int kMaxLevels = 7;
constexpr double kDepthToleranceM = 0.02;  // an anchor is visible where the render's depth agrees
// A surface point's normal is taken from the rendered depth this many pixels either side (wider
// than one facet of the mesh, whose vertex normals the renderer interpolates).
constexpr int kNormalBaselinePx = 2;
constexpr int kMinTextureAnchors = 40;  // a part with fewer anchors does not enter the texture SD
constexpr size_t kNoiseFloorFrames = 5;    // first frames whose residual sets the noise floor
constexpr double kFirstStepPriorScale =
    0.01;  // on the pelvis translation, first step (no velocity yet)
// Levenberg-Marquardt damping after an accepted step (÷) and a rejected one (×, at least the
// floor).
constexpr double kDampingDecrease = 3;
constexpr double kDampingIncrease = 10;
constexpr double kMinRejectedDamping = 1e-2;
constexpr double kMinRegionScale = 8;
constexpr double kRegionBlurPx = 2;
constexpr int kRegionMarginPx = 64;       // the region term's window around the rendered model, px
constexpr int kRefinePasses = 4;          // render, outline, solve; repeated
// The refinement's first, coarse step (AlignToForegroundBlob): blobs smaller than this share of
// the model's pixels are ignored; with no blob under the model, one within this many model heights
// is taken.
constexpr double kMinBlobShare = 0.2;
constexpr double kBlobSearchHeights = 2;
constexpr int kBlobAlignPasses = 2;
// SearchLimbs: a 5-value grid of this step per DOF of the limb, then a 3-value grid of the fine
// step around the best (up to ±0.75 rad from the start); the IoU a move costs, per rad^2.
constexpr double kLimbSearchCoarseRad = 0.3;
constexpr double kLimbSearchFineRad = 0.1;
constexpr double kLimbMoveCost = 0.01;
// JudgeHandFit: fewer determined joint angles than this estimate nothing.
constexpr int kMinCheckedAngles = 3;
constexpr float kContourTarget = 127.5f;  // the outline sits where the probability is one half
constexpr float kInteriorTarget = 255.f;  // the inside is foreground
constexpr int kInteriorStep = 4;  // grid step of the interior region points, px

// The camera-frame point at pixel (u, w) and depth z (m).
inline Eigen::Vector3d PointInCam(const Camera& camera, int u, int w, double z) {
  return {(u - camera.cx) / camera.fx * z, (w - camera.cy) / camera.fy * z, z};
}

// The surface's unit normal at pixel (r, c) of a render whose pixel (0, 0) is image pixel
// (x0, y0), in the camera frame and facing the camera: the cross product of the rendered depth's
// central differences kNormalBaselinePx to each side. False where a neighbour lies outside the
// render or shows another part (an outline or occlusion edge), or the surface is degenerate.
bool RenderedNormalInCam(const Camera& camera, const cv::Mat& part_id, const cv::Mat& depth_m,
                         int x0, int y0, int r, int c, Eigen::Vector3d* normal_in_cam) {
  const int h = kNormalBaselinePx;
  if (r < h || c < h || r + h >= part_id.rows || c + h >= part_id.cols) return false;
  const std::uint8_t id = part_id.at<std::uint8_t>(r, c);
  if (part_id.at<std::uint8_t>(r, c - h) != id || part_id.at<std::uint8_t>(r, c + h) != id ||
      part_id.at<std::uint8_t>(r - h, c) != id || part_id.at<std::uint8_t>(r + h, c) != id)
    return false;
  auto at = [&](int dr, int dc) {
    return PointInCam(camera, c + dc + x0, r + dr + y0, depth_m.at<float>(r + dr, c + dc));
  };
  Eigen::Vector3d n = (at(0, h) - at(0, -h)).cross(at(h, 0) - at(-h, 0));
  if (!(n.norm() > 0)) return false;
  n.normalize();
  if (n.dot(at(0, 0)) > 0) n = -n;  // toward the camera
  *normal_in_cam = n;
  return true;
}

// Bilinear sample of a CV_32F image at (x, y); the caller keeps 0 <= x < cols-1, 0 <= y < rows-1.
inline float Bilinear(const cv::Mat& image, double x, double y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const float* row0 = image.ptr<float>(y0) + x0;
  const float* row1 = image.ptr<float>(y0 + 1) + x0;
  return (1 - ay) * ((1 - ax) * row0[0] + ax * row0[1]) + ay * ((1 - ax) * row1[0] + ax * row1[1]);
}

}  // namespace

namespace {

std::string OneDecimal(double value, const char* unit) {
  char text[48];
  std::snprintf(text, sizeof text, "%.1f %s", value, unit);
  return text;
}

// " name value" for every DOF of `moved` (rad, m) beyond 0.5 deg / 5 mm; empty when none.
std::string MovedDofsText(const DofVector& moved) {
  std::string text;
  for (int d = 0; d < kNumDofs; ++d) {
    if (std::abs(moved[d]) >= (IsTranslationDof(d) ? 0.005 : 0.5 * M_PI / 180))
      text += " " + std::string(kDofNames[d]) + " " + DofValueText(d, moved[d]);
  }
  return text;
}

}  // namespace

std::string DofValueText(int dof, double value) {
  return IsTranslationDof(dof) ? OneDecimal(value * 100, "cm")
                               : OneDecimal(value * 180 / M_PI, "deg");
}

std::string MovedUncheckedText(const FrameSummary& frame, const DofVector& moved) {
  std::string text;
  for (int d : frame.moved_unchecked_dofs)
    text += " " + std::string(kDofNames[d]) + " " + DofValueText(d, moved[d]);
  return text;
}

std::string UndeterminedDofsText(const FrameSummary& frame) {
  std::string text;
  if (!frame.silhouette_se_measured) return text;
  for (int d : frame.undetermined_dofs)
    text += " " + std::string(kDofNames[d]) + " ±" +
            DofValueText(d, frame.silhouette_standard_error[d]);
  return text;
}

const char* TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kOk:
      return "ok";
    case TrackStatus::kWeak:
      return "weak";
    case TrackStatus::kLost:
      return "lost";
  }
  return "?";
}

std::vector<std::string> OptionsNotAsCalibrated(const TrackerOptions& o) {
  const TrackerOptions d;
  std::vector<std::string> differ;
  auto number = [&](const char* name, double value, double default_value) {
    if (value != default_value) {
      std::ostringstream text;
      text << name << " " << value;
      differ.push_back(text.str());
    }
  };
  number("pyramid_levels", o.pyramid_levels, d.pyramid_levels);
  number("iterations_per_level", o.iterations_per_level, d.iterations_per_level);
  number("fine_iterations", o.fine_iterations, d.fine_iterations);
  number("sample_step_px", o.sample_step_px, d.sample_step_px);
  number("edge_margin_px", o.edge_margin_px, d.edge_margin_px);
  number("min_part_width_px", o.min_part_width_px, d.min_part_width_px);
  number("huber_k", o.huber_k, d.huber_k);
  number("min_scale_grey", o.min_scale_grey, d.min_scale_grey);
  number("prior_accel_rad", o.prior_accel_rad, d.prior_accel_rad);
  number("prior_accel_m", o.prior_accel_m, d.prior_accel_m);
  number("damping", o.damping, d.damping);
  number("cost_tolerance", o.cost_tolerance, d.cost_tolerance);
  number("anchor_weight", o.anchor_weight, d.anchor_weight);
  number("region_weight", o.region_weight, d.region_weight);
  number("use_foreground", o.use_foreground, d.use_foreground);
  number("foreground.shadow_ratio", o.foreground.shadow_ratio, d.foreground.shadow_ratio);
  if (o.foreground.background_image != d.foreground.background_image)
    differ.push_back("foreground.background_image " + o.foreground.background_image);
  number("refine_initial_pose", o.refine_initial_pose, d.refine_initial_pose);
  number("compensate_brightness", o.compensate_brightness, d.compensate_brightness);
  number("shading", o.ShadingOrderOrOff(), d.ShadingOrderOrOff());
  number("search_limbs_each_frame", o.search_limbs_each_frame, d.search_limbs_each_frame);
  number("recheck_occlusion", o.recheck_occlusion, d.recheck_occlusion);
  std::string fixed;
  for (int dof = 0; dof < kNumDofs; ++dof) {
    if (o.fixed_dofs[dof]) fixed += (fixed.empty() ? "" : ",") + std::string(kDofNames[dof]);
  }
  if (!fixed.empty()) differ.push_back("fixed_dofs " + fixed);
  number("smooth", o.smooth, d.smooth);
  number("smoother.accel_sigma_rad", o.smoother.accel_sigma_rad, d.smoother.accel_sigma_rad);
  number("smoother.accel_sigma_m", o.smoother.accel_sigma_m, d.smoother.accel_sigma_m);
  number("smoother.strength", o.smoother.strength, d.smoother.strength);
  if (o.smoother.noise != d.smoother.noise) differ.push_back("smoother.noise likelihood");
  number("smoother.estimate_measurement_scale", o.smoother.estimate_measurement_scale,
         d.smoother.estimate_measurement_scale);
  return differ;
}

bool TrackerOptions::Check(std::string* why) const {
  // Every real-valued option is finite (an infinite weight or prior would pass a ">= 0" test and
  // freeze or lose the track instead of being refused).
  const std::pair<const char*, double> reals[] = {
      {"huber_k", huber_k},
      {"min_scale_grey", min_scale_grey},
      {"min_part_width_px", min_part_width_px},
      {"prior_accel_rad", prior_accel_rad},
      {"prior_accel_m", prior_accel_m},
      {"damping", damping},
      {"anchor_weight", anchor_weight},
      {"plain_texture_std_grey", plain_texture_std_grey},
      {"lost_residual_grey", lost_residual_grey},
      {"lost_residual_factor", lost_residual_factor},
      {"refine_prior_sigma_rad", refine_prior_sigma_rad},
      {"refine_prior_sigma_m", refine_prior_sigma_m},
      {"region_weight", region_weight},
      {"undetermined_se_rad", undetermined_se_rad},
      {"undetermined_se_m", undetermined_se_m},
      {"brightness.max_gain", brightness.max_gain},
      {"shading.coefficient_sigma", shading.coefficient_sigma}};
  for (const auto& [name, value] : reals) {
    if (!std::isfinite(value)) return *why = std::string(name) + " must be finite", false;
  }
  if (pyramid_levels < 1 || pyramid_levels > kMaxLevels)
    return *why = "pyramid_levels must be in [1, 7]", false;
  if (iterations_per_level < 1 || iterations_per_level > 50)
    return *why = "iterations_per_level must be in [1, 50]", false;
  if (fine_iterations < 1 || fine_iterations > 50)
    return *why = "fine_iterations must be in [1, 50]", false;
  if (sample_step_px < 1 || sample_step_px > 16)
    return *why = "sample_step_px must be in [1, 16]", false;
  if (edge_margin_px < 0 || edge_margin_px > 10)
    return *why = "edge_margin_px must be in [0, 10]", false;
  if (!(huber_k > 0)) return *why = "huber_k must be positive", false;
  if (!(min_scale_grey > 0)) return *why = "min_scale_grey must be positive", false;
  if (!(min_part_width_px >= 0)) return *why = "min_part_width_px must be >= 0", false;
  if (!(prior_accel_rad > 0 && prior_accel_m > 0))
    return *why = "prior accelerations must be positive", false;
  if (!(damping >= 0)) return *why = "damping must be >= 0", false;
  if (!(cost_tolerance >= 0 && cost_tolerance <= 1))
    return *why = "cost_tolerance must be in [0, 1]", false;
  if (!(anchor_weight >= 0 && anchor_weight <= 100))
    return *why = "anchor_weight must be in [0, 100]", false;
  if (!(plain_texture_std_grey >= 0)) return *why = "plain_texture_std_grey must be >= 0", false;
  if (!(lost_residual_grey > 0)) return *why = "lost_residual_grey must be positive", false;
  if (!(lost_residual_factor > 1)) return *why = "lost_residual_factor must exceed 1", false;
  if (min_points < 10) return *why = "min_points must be >= 10", false;
  if (!(weak_iou >= 0 && weak_iou <= 1)) return *why = "weak_iou must be in [0, 1]", false;
  if (!(weak_part_foreground >= 0 && weak_part_foreground <= 1))
    return *why = "weak_part_foreground must be in [0, 1]", false;
  if (min_part_pixels < 1) return *why = "min_part_pixels must be >= 1", false;
  if (lost_after_weak_frames < 0) return *why = "lost_after_weak_frames must be >= 0", false;
  if (max_reacquisitions < 0) return *why = "max_reacquisitions must be >= 0", false;
  if (!(refine_prior_sigma_rad > 0 && refine_prior_sigma_m > 0))
    return *why = "refine_prior_sigma_rad and refine_prior_sigma_m must be positive", false;
  if (!(refuse_initial_iou >= 0 && refuse_initial_iou <= 1))
    return *why = "refuse_initial_iou must be in [0, 1]", false;
  if (!(region_weight >= 0 && region_weight <= 100))
    return *why = "region_weight must be in [0, 100]", false;
  if (!(undetermined_se_rad > 0 && undetermined_se_m > 0))
    return *why = "undetermined_se_rad and undetermined_se_m must be positive", false;
  if (!(brightness.min_gain > 0 && brightness.min_gain <= 1 && brightness.max_gain >= 1))
    return *why = "brightness gains must satisfy 0 < min_gain <= 1 <= max_gain", false;
  if (!(brightness.min_template_std_grey >= 0 && brightness.trim_scales > 0))
    return *why = "brightness: min_template_std_grey >= 0 and trim_scales > 0", false;
  if (!(shading.order == 1 || shading.order == 2))
    return *why = "shading.order must be 1 or 2", false;
  if (!(shading.min_rows >= 10 && shading.trim_scales > 0 && shading.coefficient_sigma > 0 &&
        shading.min_shading > 0 && shading.memory_frames >= 1 &&
        shading.rows_per_independent_error >= 1))
    return *why =
               "shading: min_rows >= 10, trim_scales, coefficient_sigma, min_shading > 0, "
               "memory_frames >= 1 and rows_per_independent_error >= 1",
           false;
  if (brightness.min_rows_for_offset < 2 ||
      brightness.min_rows_for_gain < brightness.min_rows_for_offset)
    return *why = "brightness: 2 <= min_rows_for_offset <= min_rows_for_gain", false;
  if (!foreground.Check(why)) return false;
  return smoother.Check(why);
}

// A frame as float images per pyramid level, with central-difference gradients, interleaved as
// (I, dI/dx, dI/dy) so that one bilinear lookup reads all three.
struct Tracker::Pyramid {
  std::vector<cv::Mat> image;               // CV_32F
  std::vector<cv::Mat> image_and_gradient;  // CV_32FC3
  std::vector<Camera> camera;               // the camera at each level
};

struct Tracker::SurfacePoint {
  int part = 0;
  Eigen::Vector3d point_in_part;
  std::array<float, kMaxLevels> template_grey{};  // intensity where it was seen, per level
  // The surface's unit normal in the part's frame, and in the world where it was seen (from the
  // rendered depth round it; zero where a neighbour is another part or background).
  Eigen::Vector3d normal_in_part = Eigen::Vector3d::Zero();
  std::array<float, 3> normal_seen_in_world{};
};

// The model rendered at a pose, in a region of interest around it.
struct Tracker::Visibility {
  int x0 = 0, y0 = 0;  // the region's top-left pixel in the image
  Camera roi_camera;
  cv::Mat part_id, depth_m, interior;  // interior: far enough from silhouette and occlusion edges
  BodyData pose;
  bool empty = true;
};

namespace {

// Bilinear sample of the three channels of a CV_32FC3 image at (x, y), same bounds as Bilinear.
inline void Bilinear3(const cv::Mat& image, double x, double y, float out[3]) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const float* row0 = image.ptr<float>(y0) + 3 * x0;
  const float* row1 = image.ptr<float>(y0 + 1) + 3 * x0;
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
  for (int c = 0; c < 3; ++c)
    out[c] = w00 * row0[c] + w01 * row0[3 + c] + w10 * row1[c] + w11 * row1[3 + c];
}

void BuildPyramid(const cv::Mat& grey, const Camera& camera, int levels,
                  std::vector<cv::Mat>* image, std::vector<cv::Mat>* image_and_gradient,
                  std::vector<Camera>* cameras) {
  image->resize(levels);
  image_and_gradient->resize(levels);
  cameras->resize(levels);
  grey.convertTo((*image)[0], CV_32F);
  (*cameras)[0] = camera;
  for (int l = 1; l < levels; ++l) {
    cv::pyrDown((*image)[l - 1], (*image)[l]);
    (*cameras)[l] = (*cameras)[l - 1].HalvedForPyramid();
  }
  const cv::Mat kernel = (cv::Mat_<float>(1, 3) << -0.5f, 0.f, 0.5f);
  for (int l = 0; l < levels; ++l) {
    cv::Mat channels[3];
    channels[0] = (*image)[l];
    cv::filter2D((*image)[l], channels[1], CV_32F, kernel, cv::Point(-1, -1), 0,
                 cv::BORDER_REPLICATE);
    cv::filter2D((*image)[l], channels[2], CV_32F, kernel.t(), cv::Point(-1, -1), 0,
                 cv::BORDER_REPLICATE);
    cv::merge(channels, 3, (*image_and_gradient)[l]);
  }
}

}  // namespace

Tracker::Tracker(const BodyModel& model, const Camera& camera, const TrackerOptions& options)
    : model_(model), camera_(camera), options_(options) {
  std::string why;
  if (!options_.Check(&why)) throw InputError("", "tracker options", why);
  RenderOptions render_options;
  render_options.backend = options_.backend;
  render_options.background = Background::kUniform;
  renderer_ = std::make_unique<Renderer>(model_, render_options);
  for (int part = 0; part < kNumParts; ++part) {
    for (int d = 0; d < kNumDofs; ++d) {
      if (model_.parts[part].moved_by & (1u << d)) part_dofs_[part].push_back(d);
    }
    for (int c = 0; c < kNumJointCoordinates; ++c) {
      if (model_.parts[part].dof[c] >= 0) own_dofs_[part].push_back(model_.parts[part].dof[c]);
    }
    // A part's thickness: the smaller of its mesh's extents across its long axis.
    Eigen::Vector3f low = Eigen::Vector3f::Constant(1e9f), high = -low;
    for (const Eigen::Vector3f& v : model_.meshes[part].positions_in_part) {
      low = low.cwiseMin(v);
      high = high.cwiseMax(v);
    }
    part_width_m_[part] = std::min(high.x() - low.x(), high.y() - low.y());
  }
  current_ = std::make_unique<Pyramid>();
  visibility_ = std::make_unique<Visibility>();
}

Tracker::~Tracker() = default;

void Tracker::RenderVisibility(const DofVector& q, Visibility* v, std::uint32_t parts,
                               bool with_interior) {
  ForwardKinematics(model_, q, &v->pose);
  // The region of interest: the projected mesh vertices' bounding box, with a margin, rounded to
  // 32 pixels so the framebuffer is rarely reallocated.
  double x_min = 1e9, y_min = 1e9, x_max = -1e9, y_max = -1e9;
  for (int part = 0; part < kNumParts; ++part) {
    if (!(parts >> part & 1u)) continue;
    const Eigen::Isometry3d cam_from_part = camera_.cam_from_world * v->pose.world_from_part[part];
    for (const Eigen::Vector3f& vertex : model_.meshes[part].positions_in_part) {
      const Eigen::Vector3d p = cam_from_part * vertex.cast<double>();
      if (p.z() <= 0.1) continue;
      const Eigen::Vector2d pixel = camera_.ProjectFromCam(p);
      x_min = std::min(x_min, pixel.x());
      x_max = std::max(x_max, pixel.x());
      y_min = std::min(y_min, pixel.y());
      y_max = std::max(y_max, pixel.y());
    }
  }
  const int margin = 8;
  const int x0 = std::max(0, static_cast<int>(std::floor(x_min)) - margin);
  const int y0 = std::max(0, static_cast<int>(std::floor(y_min)) - margin);
  const int x1 = std::min(camera_.width, static_cast<int>(std::ceil(x_max)) + margin);
  const int y1 = std::min(camera_.height, static_cast<int>(std::ceil(y_max)) + margin);
  v->empty = x1 - x0 < 4 || y1 - y0 < 4;
  if (v->empty) return;
  auto round_up = [](int size) { return (size + 31) / 32 * 32; };
  v->x0 = x0;
  v->y0 = y0;
  v->roi_camera = camera_;
  v->roi_camera.width = round_up(x1 - x0);
  v->roi_camera.height = round_up(y1 - y0);
  v->roi_camera.cx = camera_.cx - x0;
  v->roi_camera.cy = camera_.cy - y0;
  RenderedFrame frame;
  renderer_->RenderGeometry(v->roi_camera, v->pose, &frame, parts);
  v->part_id = frame.part_id;
  v->depth_m = frame.depth_m;
  if (!with_interior) {
    v->interior.release();
    return;
  }
  // Interior: every pixel within edge_margin_px carries the same part id.
  const int size = 2 * options_.edge_margin_px + 1;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(size, size));
  cv::Mat low, high;
  cv::erode(v->part_id, low, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  cv::dilate(v->part_id, high, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  v->interior = (low == high) & (v->part_id > 0);
}

void Tracker::CollectPoints(const Visibility& v, const Pyramid& pyramid,
                            std::vector<SurfacePoint>* points) const {
  points->clear();
  if (v.empty) return;
  const Eigen::Isometry3d world_from_cam = camera_.cam_from_world.inverse();
  std::array<Eigen::Isometry3d, kNumParts> part_from_world;
  for (int p = 0; p < kNumParts; ++p) part_from_world[p] = v.pose.world_from_part[p].inverse();
  const int step = options_.sample_step_px;
  for (int r = 0; r < v.part_id.rows; r += step) {
    for (int c = 0; c < v.part_id.cols; c += step) {
      if (!v.interior.at<std::uint8_t>(r, c)) continue;
      const int u = c + v.x0, w = r + v.y0;  // image pixel
      if (u < 1 || w < 1 || u >= camera_.width - 1 || w >= camera_.height - 1) continue;
      const double z = v.depth_m.at<float>(r, c);
      const Eigen::Vector3d point_in_cam = PointInCam(camera_, u, w, z);
      SurfacePoint point;
      point.part = v.part_id.at<std::uint8_t>(r, c) - 1;
      point.point_in_part = part_from_world[point.part] * (world_from_cam * point_in_cam);
      Eigen::Vector3d normal_in_cam;
      if (RenderedNormalInCam(camera_, v.part_id, v.depth_m, v.x0, v.y0, r, c, &normal_in_cam)) {
        const Eigen::Vector3d n_in_world = world_from_cam.linear() * normal_in_cam;
        point.normal_in_part = part_from_world[point.part].linear() * n_in_world;
        for (int k = 0; k < 3; ++k)
          point.normal_seen_in_world[k] = static_cast<float>(n_in_world[k]);
      }
      bool inside = true;
      for (int l = 0; l < options_.pyramid_levels; ++l) {
        const Camera& camera = pyramid.camera[l];
        const Eigen::Vector2d pixel = camera.ProjectFromCam(point_in_cam);
        if (pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= camera.width - 1 ||
            pixel.y() >= camera.height - 1) {
          inside = false;
          break;
        }
        point.template_grey[l] = Bilinear(pyramid.image[l], pixel.x(), pixel.y());
      }
      if (inside) points->push_back(point);
    }
  }
}

void Tracker::CollectContour(const Visibility& v, bool interior,
                             std::vector<SurfacePoint>* points) const {
  points->clear();
  if (v.empty) return;
  const Eigen::Isometry3d world_from_cam = camera_.cam_from_world.inverse();
  std::array<Eigen::Isometry3d, kNumParts> part_from_world;
  for (int p = 0; p < kNumParts; ++p) part_from_world[p] = v.pose.world_from_part[p].inverse();
  for (int r = 1; r + 1 < v.part_id.rows; ++r) {
    const std::uint8_t* up = v.part_id.ptr<std::uint8_t>(r - 1);
    const std::uint8_t* row = v.part_id.ptr<std::uint8_t>(r);
    const std::uint8_t* down = v.part_id.ptr<std::uint8_t>(r + 1);
    for (int c = 1; c + 1 < v.part_id.cols; ++c) {
      // A model pixel with background beside it is on the silhouette's outline (target one
      // half); every kInteriorStep-th pixel inside is on the foreground (target one).
      if (!row[c]) continue;
      const bool outline = !(row[c - 1] && row[c + 1] && up[c] && down[c]);
      if (!outline && (!interior || r % kInteriorStep || c % kInteriorStep)) continue;
      const int u = c + v.x0, w = r + v.y0;
      if (u < 1 || w < 1 || u >= camera_.width - 1 || w >= camera_.height - 1) continue;
      const double z = v.depth_m.at<float>(r, c);
      const Eigen::Vector3d point_in_cam = PointInCam(camera_, u, w, z);
      SurfacePoint point;
      point.part = row[c] - 1;
      point.point_in_part = part_from_world[point.part] * (world_from_cam * point_in_cam);
      point.template_grey.fill(outline ? kContourTarget : kInteriorTarget);
      points->push_back(point);
    }
  }
}

void Tracker::SelectVisibleAnchors(const Visibility& v) {
  visible_anchors_.clear();
  if (v.empty || options_.anchor_weight <= 0) return;
  for (int i = 0; i < static_cast<int>(anchors_.size()); ++i) {
    const SurfacePoint& anchor = anchors_[i];
    const Eigen::Vector3d point_in_cam =
        v.roi_camera.cam_from_world * (v.pose.world_from_part[anchor.part] * anchor.point_in_part);
    if (point_in_cam.z() <= 0) continue;
    const Eigen::Vector2d pixel = v.roi_camera.ProjectFromCam(point_in_cam);
    const int c = static_cast<int>(std::lround(pixel.x())),
              r = static_cast<int>(std::lround(pixel.y()));
    if (c < 0 || r < 0 || c >= v.part_id.cols || r >= v.part_id.rows) continue;
    if (!v.interior.at<std::uint8_t>(r, c) || v.part_id.at<std::uint8_t>(r, c) != anchor.part + 1)
      continue;
    if (std::abs(v.depth_m.at<float>(r, c) - point_in_cam.z()) > kDepthToleranceM) continue;
    visible_anchors_.push_back(i);
  }
}

int Tracker::DropOccludedPoints(const Visibility& v) {
  if (v.empty) return 0;
  auto occluded = [&](const SurfacePoint& point) {
    const Eigen::Vector3d point_in_cam =
        v.roi_camera.cam_from_world * (v.pose.world_from_part[point.part] * point.point_in_part);
    if (point_in_cam.z() <= 0) return false;
    const Eigen::Vector2d pixel = v.roi_camera.ProjectFromCam(point_in_cam);
    const int c = static_cast<int>(std::lround(pixel.x())),
              r = static_cast<int>(std::lround(pixel.y()));
    if (c < 0 || r < 0 || c >= v.part_id.cols || r >= v.part_id.rows) return false;
    const int id = v.part_id.at<std::uint8_t>(r, c);
    return id != 0 && id != point.part + 1 &&
           v.depth_m.at<float>(r, c) < point_in_cam.z() - kDepthToleranceM;
  };
  const size_t before = frame_points_.size() + visible_anchors_.size();
  frame_points_.erase(std::remove_if(frame_points_.begin(), frame_points_.end(), occluded),
                      frame_points_.end());
  visible_anchors_.erase(std::remove_if(visible_anchors_.begin(), visible_anchors_.end(),
                                        [&](int i) { return occluded(anchors_[i]); }),
                         visible_anchors_.end());
  return static_cast<int>(before - frame_points_.size() - visible_anchors_.size());
}

void Tracker::SetBackground(BackgroundModel background) {
  background_ = std::make_unique<BackgroundModel>(std::move(background));
}

BackgroundModel Tracker::BackgroundIn(const cv::Rect& window) const {
  BackgroundModel local;
  local.grey = background_->grey(window);
  local.spread = background_->spread(window);
  local.trusted = background_->trusted(window);
  return local;
}

struct Tracker::SilhouetteCounts {
  int intersection = 0, union_count = 0;
  std::array<int, kNumParts> part_pixels{}, part_on_foreground{};
  double Iou() const { return union_count ? static_cast<double>(intersection) / union_count : 0.0; }
};

Tracker::SilhouetteCounts Tracker::CountSilhouette(const Visibility& v, const cv::Rect& window,
                                                   const cv::Mat& mask,
                                                   const cv::Mat& trusted) const {
  SilhouetteCounts counts;
  for (int r = 0; r < window.height; ++r) {
    const int roi_row = window.y + r - v.y0;
    const bool row_in_roi = roi_row >= 0 && roi_row < v.part_id.rows;
    const std::uint8_t* id = row_in_roi ? v.part_id.ptr<std::uint8_t>(roi_row) : nullptr;
    const std::uint8_t* fg = mask.ptr<std::uint8_t>(r);
    const std::uint8_t* trust = trusted.ptr<std::uint8_t>(r);
    for (int c = 0; c < window.width; ++c) {
      if (!trust[c]) continue;
      const int roi_col = window.x + c - v.x0;
      const int part = id && roi_col >= 0 && roi_col < v.part_id.cols ? id[roi_col] : 0;
      const bool model = part > 0, foreground = fg[c] > 0;
      counts.intersection += model && foreground;
      counts.union_count += model || foreground;
      if (model) {
        ++counts.part_pixels[part - 1];
        counts.part_on_foreground[part - 1] += foreground;
      }
    }
  }
  return counts;
}

struct Tracker::RestSilhouette {
  cv::Rect window;
  cv::Mat mask;  // CV_8U over the window: 255 where the rest of the body is
  // Integral images (CV_32S, one row and column more than the window) of the trusted pixels with
  // rest and foreground, and with rest or foreground.
  cv::Mat both_integral, either_integral;
};

Tracker::RestSilhouette Tracker::MakeRestSilhouette(const Visibility& rest_visibility,
                                                    const cv::Rect& window, const cv::Mat& mask,
                                                    const cv::Mat& trusted) const {
  RestSilhouette rest;
  rest.window = window;
  rest.mask = cv::Mat::zeros(window.size(), CV_8U);
  if (!rest_visibility.empty) {
    const cv::Rect roi(rest_visibility.x0, rest_visibility.y0, rest_visibility.part_id.cols,
                       rest_visibility.part_id.rows);
    const cv::Rect shared = roi & window;
    if (!shared.empty()) {
      cv::Mat rest_shared = rest.mask(shared - window.tl());  // a view: compare writes into it
      cv::compare(rest_visibility.part_id(shared - roi.tl()), 0, rest_shared, cv::CMP_GT);
    }
  }
  const cv::Mat on_rest = rest.mask > 0, on_foreground = mask > 0, on_trusted = trusted > 0;
  const cv::Mat both = (on_rest & on_foreground & on_trusted) / 255;  // 0 or 1
  const cv::Mat either = ((on_rest | on_foreground) & on_trusted) / 255;
  cv::integral(both, rest.both_integral, CV_32S);
  cv::integral(either, rest.either_integral, CV_32S);
  return rest;
}

double Tracker::UnionIou(const RestSilhouette& rest, const Visibility& moved, const cv::Mat& mask,
                         const cv::Mat& trusted) const {
  const cv::Rect& window = rest.window;
  // The rest's counts over the whole window: the integral images' last entries.
  int intersection = rest.both_integral.at<int>(window.height, window.width);
  int union_count = rest.either_integral.at<int>(window.height, window.width);
  const cv::Rect roi =
      moved.empty
          ? cv::Rect()
          : (cv::Rect(moved.x0, moved.y0, moved.part_id.cols, moved.part_id.rows) & window) -
                window.tl();
  if (!roi.empty()) {
    // Inside the moved parts' region, the rest's own counts are replaced by the union's.
    auto sum = [&](const cv::Mat& integral) {
      return integral.at<int>(roi.y + roi.height, roi.x + roi.width) -
             integral.at<int>(roi.y, roi.x + roi.width) -
             integral.at<int>(roi.y + roi.height, roi.x) + integral.at<int>(roi.y, roi.x);
    };
    intersection -= sum(rest.both_integral);
    union_count -= sum(rest.either_integral);
    for (int r = roi.y; r < roi.y + roi.height; ++r) {
      const std::uint8_t* id = moved.part_id.ptr<std::uint8_t>(window.y + r - moved.y0);
      const std::uint8_t* still = rest.mask.ptr<std::uint8_t>(r);
      const std::uint8_t* fg = mask.ptr<std::uint8_t>(r);
      const std::uint8_t* trust = trusted.ptr<std::uint8_t>(r);
      for (int c = roi.x; c < roi.x + roi.width; ++c) {
        if (!trust[c]) continue;
        const bool model = still[c] || id[window.x + c - moved.x0] > 0, foreground = fg[c] > 0;
        intersection += model && foreground;
        union_count += model || foreground;
      }
    }
  }
  return union_count ? static_cast<double>(intersection) / union_count : 0.0;
}

void Tracker::MeasureSilhouette(const cv::Mat& grey, FrameSummary* summary) const {
  summary->silhouette_measured = false;
  if (!background_ || visibility_->empty) return;
  const Visibility& v = *visibility_;
  // The window: the render's region grown by a quarter of its size (a model too small or off
  // to one side must still meet the foreground it misses), inside the image.
  const int w = std::min(v.part_id.cols, camera_.width - v.x0);
  const int h = std::min(v.part_id.rows, camera_.height - v.y0);
  const int grow_x = std::max(16, w / 4), grow_y = std::max(16, h / 4);
  const cv::Rect window = cv::Rect(v.x0 - grow_x, v.y0 - grow_y, w + 2 * grow_x, h + 2 * grow_y) &
                          cv::Rect(0, 0, camera_.width, camera_.height);
  cv::Mat mask;
  const BackgroundModel local = BackgroundIn(window);
  Foreground(grey(window), local, options_.foreground, &mask, nullptr);
  const SilhouetteCounts counts = CountSilhouette(v, window, mask, local.trusted);
  summary->silhouette_measured = counts.union_count > 0;
  summary->silhouette_iou = counts.Iou();
  summary->worst_part = -1;
  summary->worst_part_foreground = 1;
  for (int part = 0; part < kNumParts; ++part) {
    if (counts.part_pixels[part] < options_.min_part_pixels) continue;
    const double share =
        static_cast<double>(counts.part_on_foreground[part]) / counts.part_pixels[part];
    if (share < summary->worst_part_foreground) {
      summary->worst_part_foreground = share;
      summary->worst_part = part;
    }
  }
}

bool Tracker::SearchLimbs(const cv::Mat& grey) {
  if (!background_ || visibility_->empty) return false;
  // One window and one foreground mask for every candidate: the model's region grown by half its
  // size each way, so a limb swung out stays inside.
  const Visibility& v0 = *visibility_;
  const int w = std::min(v0.part_id.cols, camera_.width - v0.x0);
  const int h = std::min(v0.part_id.rows, camera_.height - v0.y0);
  const cv::Rect window =
      cv::Rect(v0.x0 - std::max(16, w / 2), v0.y0 - std::max(16, h / 2), 2 * w, 2 * h) &
      cv::Rect(0, 0, camera_.width, camera_.height);
  const BackgroundModel local = BackgroundIn(window);
  cv::Mat mask;
  Foreground(grey(window), local, options_.foreground, &mask, nullptr);
  auto misses = [&](const SilhouetteCounts& counts, const std::vector<int>& parts) {
    for (int part : parts) {
      if (counts.part_pixels[part] >= options_.min_part_pixels &&
          counts.part_on_foreground[part] <
              options_.weak_part_foreground * counts.part_pixels[part])
        return true;
    }
    return false;
  };
  bool moved_any = false;
  Visibility candidate;
  for (int top = 0; top < kNumParts; ++top) {
    if (model_.parts[top].parent != 0) continue;  // limbs hang from the trunk, the root
    std::vector<int> limb = {top}, dofs;
    for (int part = top + 1; part < kNumParts; ++part) {  // parents precede their children
      if (std::find(limb.begin(), limb.end(), model_.parts[part].parent) != limb.end())
        limb.push_back(part);
    }
    for (int part : limb) {
      for (int d : own_dofs_[part]) {
        if (!options_.fixed_dofs[d]) dofs.push_back(d);
      }
    }
    if (dofs.empty()) continue;
    SilhouetteCounts counts = CountSilhouette(*visibility_, window, mask, local.trusted);
    if (!misses(counts, limb)) continue;
    // The rest of the body does not move in this search: its silhouette is drawn once, and each
    // candidate draws the limb alone. The union is the whole body's silhouette, so the IoU is the
    // one a render of the whole body would give (occlusion changes which part a pixel shows,
    // not whether the body covers it).
    std::uint32_t limb_parts = 0;
    for (int part : limb) limb_parts |= 1u << part;
    RenderVisibility(pose_, &candidate, kAllParts & ~limb_parts, /*with_interior=*/false);
    const RestSilhouette rest = MakeRestSilhouette(candidate, window, mask, local.trusted);
    auto score_at = [&](const DofVector& q) {
      RenderVisibility(q, &candidate, limb_parts, /*with_interior=*/false);
      return UnionIou(rest, candidate, mask, local.trusted);
    };
    // Score: IoU less kLimbMoveCost per rad^2 moved, so that where the silhouette cannot tell
    // (flexion toward the camera) the limb stays where it was.
    const DofVector start = pose_;
    DofVector best = pose_;
    double best_score = score_at(pose_);
    for (const double step : {kLimbSearchCoarseRad, kLimbSearchFineRad}) {
      const DofVector centre = best;
      const int k = static_cast<int>(dofs.size());
      const int values = step == kLimbSearchCoarseRad ? 5 : 3;
      int combinations = 1;
      for (int i = 0; i < k; ++i) combinations *= values;
      for (int index = 0; index < combinations; ++index) {
        DofVector q = centre;
        for (int i = 0, rest = index; i < k; ++i, rest /= values)
          q[dofs[i]] += (rest % values - values / 2) * step;
        q = ClampToLimits(model_, q);
        const double moved = (q - start).squaredNorm();
        const double score = score_at(q) - kLimbMoveCost * moved;
        if (score > best_score + 1e-9) best_score = score, best = q;
      }
    }
    if (best != start) {
      pose_ = best;
      RenderVisibility(pose_, visibility_.get());
      moved_any = true;
    }
  }
  return moved_any;
}

void Tracker::JudgeSilhouette(const cv::Mat& grey, FrameSummary* summary) {
  MeasureSilhouette(grey, summary);
  const bool disagrees = summary->silhouette_measured &&
                         (summary->silhouette_iou < options_.weak_iou ||
                          (summary->worst_part >= 0 &&
                           summary->worst_part_foreground < options_.weak_part_foreground));
  weak_run_ = disagrees ? weak_run_ + 1 : 0;
  if (!disagrees) return;
  const std::string agreement =
      "silhouette IoU " + std::to_string(summary->silhouette_iou) + ", " +
      (summary->worst_part >= 0 ? model_.parts[summary->worst_part].name : std::string("-")) + " " +
      std::to_string(summary->worst_part_foreground) + " on foreground";
  if (options_.lost_after_weak_frames > 0 && weak_run_ >= options_.lost_after_weak_frames) {
    summary->status = TrackStatus::kLost;
    summary->message = "the model has disagreed with the silhouette for " +
                       std::to_string(weak_run_) + " frames (" + agreement + ")";
  } else {
    summary->status = TrackStatus::kWeak;
    summary->message += (summary->message.empty() ? "" : "; ") +
                        std::string("the model disagrees with the silhouette (") + agreement + ")";
  }
}

void Tracker::MeasureSilhouetteInformation(const Pyramid& region, FrameSummary* summary) const {
  summary->silhouette_se_measured = false;
  summary->undetermined_dofs.clear();
  if (visibility_->empty) return;
  std::vector<SurfacePoint> points;
  CollectContour(*visibility_, true, &points);
  std::vector<const SurfacePoint*> pointers;
  for (const SurfacePoint& p : points) pointers.push_back(&p);
  const std::vector<float> weights(points.size(), 1.f);
  std::array<bool, kNumParts> resolved;
  resolved.fill(true);
  std::vector<Row> rows;
  BuildRowsAt(pointers, weights, pointers.size(), region, 0, 1, resolved, pose_, &rows);
  if (rows.empty()) return;
  std::array<std::vector<double>, kNumParts> scratch;
  const std::array<double, kNumParts> scales = RobustScales(rows, kMinRegionScale, &scratch);
  NormalEquations equations;
  BuildNormalEquations(rows, scales, part_dofs_, options_.huber_k, &equations);
  DofMatrix A = equations.hessian;
  for (int d = 0; d < kNumDofs; ++d) A(d, d) += 1.0;  // (1 rad)^-2, (1 m)^-2
  double condition = 0;
  if (!Uncertainty(A, &summary->silhouette_standard_error, &condition)) return;
  summary->silhouette_se_measured = true;
  for (int d = 0; d < kNumDofs; ++d) {
    const double limit =
        IsTranslationDof(d) ? options_.undetermined_se_m : options_.undetermined_se_rad;
    if (summary->silhouette_standard_error[d] > limit) summary->undetermined_dofs.push_back(d);
  }
}

std::unique_ptr<Tracker::Pyramid> Tracker::RegionPyramid(const cv::Mat& grey,
                                                         bool measure_only) const {
  if (!background_ || visibility_->empty) return nullptr;
  if (options_.region_weight <= 0 && !measure_only) return nullptr;
  // Only around the model (the render's region, grown by kRegionMarginPx): the outline points
  // reach no further within a frame. The corner is a multiple of 2^levels so that the window's
  // pyramid samples the same points as the image's.
  const Visibility& v = *visibility_;
  const int align = 1 << options_.pyramid_levels;
  const int x0 = std::max(0, (v.x0 - kRegionMarginPx) / align * align);
  const int y0 = std::max(0, (v.y0 - kRegionMarginPx) / align * align);
  const int x1 = std::min(camera_.width, v.x0 + v.part_id.cols + kRegionMarginPx);
  const int y1 = std::min(camera_.height, v.y0 + v.part_id.rows + kRegionMarginPx);
  if (x1 - x0 < align || y1 - y0 < align) return nullptr;
  const cv::Rect window(x0, y0, x1 - x0, y1 - y0);
  const BackgroundModel local = BackgroundIn(window);
  cv::Mat mask, probability;
  Foreground(grey(window), local, options_.foreground, &mask, &probability);
  // A smooth probability, in grey-level units, whose pyramid pulls from afar.
  cv::GaussianBlur(probability, probability, cv::Size(), kRegionBlurPx, kRegionBlurPx,
                   cv::BORDER_REPLICATE);
  probability *= 255.0;
  Camera window_camera = camera_;
  window_camera.width = window.width;
  window_camera.height = window.height;
  window_camera.cx -= x0;
  window_camera.cy -= y0;
  auto region = std::make_unique<Pyramid>();
  BuildPyramid(probability, window_camera, options_.pyramid_levels, &region->image,
               &region->image_and_gradient, &region->camera);
  return region;
}

bool Tracker::AlignToForegroundBlob(const cv::Mat& grey) {
  if (!background_ || visibility_->empty) return false;
  cv::Mat mask;
  Foreground(grey, *background_, options_.foreground, &mask, nullptr);
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  // The model's silhouette in image coordinates: its pixel count, centroid and height.
  const Visibility& v = *visibility_;
  const int w = std::min(v.part_id.cols, camera_.width - v.x0);
  const int h = std::min(v.part_id.rows, camera_.height - v.y0);
  std::vector<int> overlap(count, 0);
  double model_pixels = 0, model_x = 0, model_y = 0;
  int model_top = camera_.height, model_bottom = -1;  // rows
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* id = v.part_id.ptr<std::uint8_t>(r);
    const int* label = labels.ptr<int>(v.y0 + r) + v.x0;
    for (int c = 0; c < w; ++c) {
      if (!id[c]) continue;
      ++overlap[label[c]];
      model_pixels += 1;
      model_x += v.x0 + c;
      model_y += v.y0 + r;
      model_top = std::min(model_top, v.y0 + r);
      model_bottom = std::max(model_bottom, v.y0 + r);
    }
  }
  if (model_pixels < options_.min_part_pixels) return false;
  model_x /= model_pixels;
  model_y /= model_pixels;
  const double model_height = model_bottom - model_top + 1;
  // The blob: the one the model overlaps most; with no overlap, the nearest of a plausible size
  // within kBlobSearchHeights model heights. Blobs under kMinBlobShare of the model's pixels are
  // noise or another, farther person.
  int best = -1;
  double best_score = 0;
  for (int label = 1; label < count; ++label) {
    const double area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (area < kMinBlobShare * model_pixels) continue;
    const double distance = std::hypot(centroids.at<double>(label, 0) - model_x,
                                       centroids.at<double>(label, 1) - model_y);
    const double score =
        overlap[label] > 0 ? 1e9 + overlap[label]
                           : (distance < kBlobSearchHeights * model_height ? 1e6 - distance : 0);
    if (score > best_score) best_score = score, best = label;
  }
  if (best < 0) return false;
  // Move the pelvis by the centroids' offset, at its depth. Not in depth: the blob's size also
  // holds the stance, shadow and merges, and scaling the distance by it made the start worse on
  // the paper ladder (IoU after refinement 0.69-0.75 against 0.77-0.80 without).
  Eigen::Vector3d pelvis_in_cam = camera_.cam_from_world * pose_.head<3>();
  if (pelvis_in_cam.z() <= 0.1) return false;
  pelvis_in_cam.x() += (centroids.at<double>(best, 0) - model_x) * pelvis_in_cam.z() / camera_.fx;
  pelvis_in_cam.y() += (centroids.at<double>(best, 1) - model_y) * pelvis_in_cam.z() / camera_.fy;
  const DofVector before = pose_;
  pose_.head<3>() = camera_.cam_from_world.inverse() * pelvis_in_cam;
  for (int d = 0; d < 3; ++d) {
    if (options_.fixed_dofs[d]) pose_[d] = before[d];  // a fixed translation stays
  }
  pose_ = ClampToLimits(model_, pose_);
  RenderVisibility(pose_, visibility_.get());
  return !visibility_->empty;
}

DofVector Tracker::RefineToSilhouette(const cv::Mat& grey) {
  const DofVector start = pose_;
  const std::unique_ptr<Pyramid> region = RegionPyramid(grey);
  if (!region) return DofVector::Zero();
  // First the whole model onto the foreground blob it belongs to (the region term's pull reaches
  // only a few pixels past the outline), then the silhouette alone: no brightness rows (no
  // template yet), a prior centred on the aligned pose (it holds what the silhouette cannot see).
  // A limb the solve leaves off the silhouette is then searched on a grid (SearchLimbs), and the
  // solve run again from there. visibility_ is of pose_ throughout: as the caller left it, as
  // each alignment and the search left it, and rendered again after each accepted solve.
  //
  // An alignment stands only if it raises the silhouette IoU. The blob's centroid is not the
  // body's: blur widens the mask more where the body stands out more (the legs against the snow
  // than the shaded trunk against a dark backdrop), and the closing fills the gap between the
  // legs, so at the true pose of a realistic clip the blob's centroid is 3-6 px below the
  // model's, and an unchecked shift moved the pelvis 3-6 cm down (docs/tracker.md).
  FrameSummary before;
  MeasureSilhouette(grey, &before);
  for (int pass = 0; pass < kBlobAlignPasses; ++pass) {
    const DofVector unaligned = pose_;
    if (!AlignToForegroundBlob(grey)) break;
    FrameSummary after;
    MeasureSilhouette(grey, &after);
    if (before.silhouette_measured &&
        !(after.silhouette_measured && after.silhouette_iou > before.silhouette_iou)) {
      pose_ = unaligned;
      RenderVisibility(pose_, visibility_.get());
      break;
    }
    before = after;
  }
  frame_points_.clear();
  visible_anchors_.clear();
  refining_ = true;
  auto solve_region_alone = [&] {
    const DofVector centre = pose_;
    for (int pass = 0; pass < kRefinePasses && !visibility_->empty; ++pass) {
      CollectContour(*visibility_, true, &contour_points_);
      DofVector q = pose_;
      FrameSummary scratch;
      if (!Solve(*current_, region.get(), centre, &q, &scratch)) break;
      pose_ = q;
      RenderVisibility(pose_, visibility_.get());
    }
  };
  solve_region_alone();
  if (SearchLimbs(grey)) solve_region_alone();
  refining_ = false;
  previous_pose_ = pose_;
  return pose_ - start;
}

void Tracker::JudgeHandFit(const DofVector& moved, FrameSummary* summary) const {
  summary->hand_fit_error_measured = false;
  summary->hand_fit_unverified = false;
  summary->moved_unchecked_dofs.clear();
  if (!summary->silhouette_se_measured) return;
  const std::vector<int>& undetermined = summary->undetermined_dofs;
  // A DOF the silhouette cannot check, moved by the refinement further than the error the
  // silhouette can tell apart there (undetermined_se_*): the move is not the silhouette's
  // evidence but a choice among poses it cannot tell apart (the limb search's grid twisting and
  // bending a leg, a bias of the mask's outline), so the refined value is a guess, and the track
  // built on it must not read as checked.
  for (int d : undetermined) {
    const double limit =
        IsTranslationDof(d) ? options_.undetermined_se_m : options_.undetermined_se_rad;
    if (std::abs(moved[d]) > limit) summary->moved_unchecked_dofs.push_back(d);
  }
  if (!summary->moved_unchecked_dofs.empty()) {
    if (summary->status == TrackStatus::kOk) summary->status = TrackStatus::kWeak;
    summary->message += (summary->message.empty() ? "" : "; ") +
                        std::string(
                            "the refinement moved DOFs the silhouette cannot check "
                            "by more than it can tell apart (") +
                        OneDecimal(options_.undetermined_se_rad * 180 / M_PI, "deg") + ", " +
                        OneDecimal(options_.undetermined_se_m * 100, "cm") +
                        "):" + MovedUncheckedText(*summary, moved) +
                        ": their refined values are guesses; set them by eye";
  }
  double sum = 0;
  int count = 0;
  for (int d = 0; d < kNumDofs; ++d) {
    if (IsTranslationDof(d) ||
        std::find(undetermined.begin(), undetermined.end(), d) != undetermined.end())
      continue;
    sum += moved[d] * moved[d];
    ++count;
  }
  const double rms = count > 0 ? std::sqrt(sum / count) : 0;
  const bool far_off = rms > options_.undetermined_se_rad && !undetermined.empty();
  const std::string separator = summary->message.empty() ? "" : "; ";
  // A large move is evidence of a bad fit however few angles made it (it is a lower bound); a
  // small one from too few angles says nothing of the rest (a fit far off, or frames so noisy,
  // that the robust scales leave nearly every DOF undetermined: one or two checked angles, barely
  // moved). Then nothing vouches for the hand fit, and the track must not read as checked: weak.
  if (!far_off && count < kMinCheckedAngles) {
    summary->hand_fit_unverified = true;
    if (summary->status == TrackStatus::kOk) summary->status = TrackStatus::kWeak;
    summary->message += separator + "only " + std::to_string(count) +
                        " joint angle(s) checked by the silhouette: how far off the hand fit is "
                        "cannot be told, so nothing vouches for it; check it by eye";
    return;
  }
  summary->hand_fit_error_measured = true;
  summary->hand_fit_error_rms_rad = rms;
  summary->message += separator + "the refinement moved the " + std::to_string(count) +
                      " joint angles the silhouette checks by " +
                      OneDecimal(rms * 180 / M_PI, "deg") +
                      " RMS (at most the hand fit's error there: its prior holds it back)";
  if (!far_off) return;
  summary->hand_fit_far_off = true;
  if (summary->status == TrackStatus::kOk) summary->status = TrackStatus::kWeak;
  summary->message += ": those it cannot check are likely off as far or further; set them by eye";
}

void Tracker::JudgeTexture(const std::vector<SurfacePoint>& points, FrameSummary* summary) const {
  std::array<double, kNumParts> n{}, sum{}, square_sum{};
  for (const SurfacePoint& point : points) {
    const double grey = point.template_grey[0];
    n[point.part] += 1;
    sum[point.part] += grey;
    square_sum[point.part] += grey * grey;
  }
  std::vector<double> part_std;
  for (int part = 0; part < kNumParts; ++part) {
    if (n[part] < kMinTextureAnchors) continue;
    const double mean = sum[part] / n[part];
    part_std.push_back(std::sqrt(std::max(0.0, square_sum[part] / n[part] - mean * mean)));
  }
  summary->texture_measured = !part_std.empty();
  summary->texture_plain = false;
  if (!summary->texture_measured) return;
  summary->texture_std_grey = Median(&part_std);
  if (!(summary->texture_std_grey < options_.plain_texture_std_grey)) return;
  summary->texture_plain = true;
  if (summary->status == TrackStatus::kOk) summary->status = TrackStatus::kWeak;
  summary->message += (summary->message.empty() ? "" : "; ") +
                      std::string("the suit is too plain to track unseen motion (texture ") +
                      OneDecimal(summary->texture_std_grey, "grey") + " SD, below " +
                      OneDecimal(options_.plain_texture_std_grey, "grey") +
                      "): what the silhouette does not determine may drift with every frame ok";
}

void Tracker::Reacquire(const cv::Mat& grey, FrameSummary* summary) {
  if (!background_ || reacquisitions_ >= options_.max_reacquisitions || visibility_->empty) return;
  ++reacquisitions_;
  const DofVector lost_pose = pose_, lost_previous = previous_pose_;
  const std::vector<SurfacePoint> lost_points = frame_points_;
  const std::vector<int> lost_visible = visible_anchors_;
  const DofVector moved = RefineToSilhouette(grey);
  FrameSummary check;
  if (!visibility_->empty) MeasureSilhouette(grey, &check);
  const bool agrees =
      check.silhouette_measured && check.silhouette_iou >= options_.weak_iou &&
      (check.worst_part < 0 || check.worst_part_foreground >= options_.weak_part_foreground);
  std::vector<SurfacePoint> points;
  if (agrees) CollectPoints(*visibility_, *current_, &points);
  const std::string attempt = "refined against this frame's silhouette (re-acquisition " +
                              std::to_string(reacquisitions_) + " of at most " +
                              std::to_string(options_.max_reacquisitions) + "): IoU " +
                              (check.silhouette_measured ? std::to_string(check.silhouette_iou)
                                                         : std::string("not measured"));
  if (!agrees || static_cast<int>(points.size()) < options_.min_points) {
    // Stays lost, at the pose it was lost at (for the overlay and the last row).
    pose_ = lost_pose;
    previous_pose_ = lost_previous;
    frame_points_ = lost_points;
    visible_anchors_ = lost_visible;
    RenderVisibility(pose_, visibility_.get());
    CollectContour(*visibility_, false, &contour_points_);
    summary->message += "; not re-acquired: " + attempt;
    return;
  }
  // The track starts again here: this frame's appearance is the new anchor, and no velocity is
  // carried over from the frames that were lost.
  frame_points_ = std::move(points);
  CollectContour(*visibility_, false, &contour_points_);
  anchors_ = frame_points_;
  SelectVisibleAnchors(*visibility_);
  previous_pose_ = pose_;
  weak_run_ = 0;
  const std::string moved_text = MovedDofsText(moved);
  summary->status = TrackStatus::kWeak;
  summary->reacquired = true;
  summary->message = "re-acquired: the track was lost (" + summary->message + "); " + attempt +
                     ", a new appearance anchor; moved:" +
                     (moved_text.empty() ? std::string(" nothing") : moved_text);
  summary->silhouette_measured = check.silhouette_measured;
  summary->silhouette_iou = check.silhouette_iou;
  summary->worst_part = check.worst_part;
  summary->worst_part_foreground = check.worst_part_foreground;
  summary->points_used = static_cast<int>(frame_points_.size());
  summary->anchor_points = static_cast<int>(visible_anchors_.size());
}

PoseRefinement Tracker::RefinePose(const cv::Mat& grey, const DofVector& pose) {
  if (!background_) {
    throw InputError("", "refine", "no background is known: the silhouette cannot be found");
  }
  pose_ = previous_pose_ = ClampToLimits(model_, pose);
  frame_ = 0;
  BuildPyramid(grey, camera_, options_.pyramid_levels, &current_->image,
               &current_->image_and_gradient, &current_->camera);
  RenderVisibility(pose_, visibility_.get());
  if (visibility_->empty)
    throw InputError("", "pose", "the camera does not see the model at this pose");
  PoseRefinement result;
  MeasureSilhouette(grey, &result.before);
  refinement_ = RefineToSilhouette(grey);
  MeasureSilhouette(grey, &result.after);
  if (const std::unique_ptr<Pyramid> region = RegionPyramid(grey, /*measure_only=*/true)) {
    MeasureSilhouetteInformation(*region, &result.after);
    JudgeHandFit(refinement_, &result.after);
  }
  // The suit's texture as Initialize will judge it from this pose: a fit is the first place a
  // plain suit can be told.
  if (!visibility_->empty) {
    CollectPoints(*visibility_, *current_, &frame_points_);
    JudgeTexture(frame_points_, &result.after);
  }
  result.pose = pose_;
  result.moved = refinement_;
  // Not initialised for tracking: Initialize starts again from its own pose.
  frame_points_.clear();
  visible_anchors_.clear();
  anchors_.clear();
  return result;
}

FrameSummary Tracker::Initialize(const cv::Mat& grey, const DofVector& initial_pose) {
  pose_ = previous_pose_ = ClampToLimits(model_, initial_pose);
  frame_ = 0;
  early_residuals_.clear();
  light_ = ShadingFit();
  BuildPyramid(grey, camera_, options_.pyramid_levels, &current_->image,
               &current_->image_and_gradient, &current_->camera);
  const auto start = std::chrono::steady_clock::now();
  RenderVisibility(pose_, visibility_.get());
  if (visibility_->empty)
    throw InputError("", "initial pose", "the camera does not see the model at the first pose");
  refinement_.setZero();
  if (options_.refine_initial_pose) refinement_ = RefineToSilhouette(grey);
  CollectPoints(*visibility_, *current_, &frame_points_);
  CollectContour(*visibility_, false, &contour_points_);
  if (static_cast<int>(frame_points_.size()) < options_.min_points) {
    throw InputError("", "initial pose",
                     "the model at the first pose covers too few pixels to track (" +
                         std::to_string(frame_points_.size()) + " points)");
  }
  FrameSummary summary;
  summary.message = "hand-fitted pose";
  if (refinement_.any()) {
    // How far the refinement moved the hand fit: every DOF that moved more than 0.5 deg / 5 mm.
    summary.message += ", refined against the silhouette:" + MovedDofsText(refinement_);
  }
  weak_run_ = 0;
  reacquisitions_ = 0;
  JudgeSilhouette(grey, &summary);
  if (const std::unique_ptr<Pyramid> region = RegionPyramid(grey, /*measure_only=*/true)) {
    MeasureSilhouetteInformation(*region, &summary);
    if (!summary.undetermined_dofs.empty()) {
      summary.message += "; not determined by the silhouette (the hand fit's values, unchecked):" +
                         UndeterminedDofsText(summary);
    }
    if (options_.refine_initial_pose) JudgeHandFit(refinement_, &summary);
  }
  if (summary.silhouette_measured && summary.silhouette_iou < options_.refuse_initial_iou) {
    throw InputError("", "initial pose",
                     "the hand-fitted pose does not agree with the first frame's foreground "
                     "(silhouette IoU " +
                         std::to_string(summary.silhouette_iou) + ", at least " +
                         std::to_string(options_.refuse_initial_iou) +
                         " needed): fit the model to the skier again");
  }
  anchors_ = frame_points_;
  SelectVisibleAnchors(*visibility_);
  JudgeTexture(anchors_, &summary);
  summary.frame = 0;
  summary.t_s = 0;
  summary.points_used = static_cast<int>(frame_points_.size());
  summary.anchor_points = static_cast<int>(visible_anchors_.size());
  summary.render_ms = MsSince(start);
  return summary;
}

void Tracker::BuildRows(const std::vector<const SurfacePoint*>& points,
                        const std::vector<float>& set_weight, size_t first_anchor,
                        const Pyramid& next, int level, int stride,
                        const std::array<bool, kNumParts>& resolved, const BodyData& data,
                        std::vector<Row>* rows) const {
  const Camera& camera = next.camera[level];
  const cv::Mat& image = next.image_and_gradient[level];
  const std::array<Eigen::Vector3d, kNumDofs> moments = DofMoments(data);
  rows->clear();
  for (size_t i = 0; i < points.size(); i += stride) {
    const SurfacePoint& point = *points[i];
    if (!resolved[point.part]) continue;
    const Eigen::Vector3d point_in_world = data.world_from_part[point.part] * point.point_in_part;
    const Eigen::Vector3d point_in_cam = camera.cam_from_world * point_in_world;
    if (point_in_cam.z() <= 0.1) continue;
    const Eigen::Vector2d pixel = camera.ProjectFromCam(point_in_cam);
    if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < image.cols - 1 &&
          pixel.y() < image.rows - 1))
      continue;
    Row row;
    row.part = point.part;
    float sample[3];
    Bilinear3(image, pixel.x(), pixel.y(), sample);
    row.set = i >= first_anchor ? 1 : 0;
    row.template_grey = point.template_grey[level];
    row.residual = sample[0] - row.template_grey;
    row.weight_set = set_weight[i];
    if (point.normal_in_part.squaredNorm() > 0) {
      const Eigen::Vector3d n_now =
          data.world_from_part[point.part].linear() * point.normal_in_part;
      for (int k = 0; k < 3; ++k) row.normal_now_in_world[k] = static_cast<float>(n_now[k]);
      row.normal_seen_in_world = point.normal_seen_in_world;
    }
    IntensityJacobian(camera, data, moments, part_dofs_[point.part], point_in_world, sample[1],
                      sample[2], row.jacobian.data());
    rows->push_back(row);
  }
}

void Tracker::BuildRowsAt(const std::vector<const SurfacePoint*>& points,
                          const std::vector<float>& set_weight, size_t first_anchor,
                          const Pyramid& next, int level, int stride,
                          const std::array<bool, kNumParts>& resolved, const DofVector& q,
                          std::vector<Row>* rows) const {
  BodyData data;
  ForwardKinematics(model_, q, &data);
  BuildRows(points, set_weight, first_anchor, next, level, stride, resolved, data, rows);
}

bool Tracker::Solve(const Pyramid& next, const Pyramid* region, const DofVector& predicted,
                    DofVector* q, FrameSummary* summary) {
  // The residual set: frame-to-frame points and the visible first-frame anchors.
  std::vector<const SurfacePoint*> points;
  std::vector<float> set_weight;
  for (const SurfacePoint& p : frame_points_) {
    points.push_back(&p);
    set_weight.push_back(1.f);
  }
  const size_t first_anchor = points.size();
  for (int i : visible_anchors_) {
    points.push_back(&anchors_[i]);
    set_weight.push_back(static_cast<float>(options_.anchor_weight));
  }
  // The constant-velocity prior, 0.5 (q - predicted)^T P (q - predicted).
  // Refining against the silhouette, the prior is the hand fit's own error instead.
  DofVector prior_precision;
  for (int d = 0; d < kNumDofs; ++d) {
    const double dt = 1 / camera_.fps;
    const bool translation = IsTranslationDof(d);
    const double sigma =
        refining_ ? (translation ? options_.refine_prior_sigma_m : options_.refine_prior_sigma_rad)
                  : (translation ? options_.prior_accel_m : options_.prior_accel_rad) * dt * dt;
    prior_precision[d] = 1 / (sigma * sigma);
  }
  // The first step has no velocity to predict with: the prior would hold the gliding skier still.
  // (Joints move a prior sigma a frame at most; the pelvis ten times that.)
  if (frame_ == 1 && !refining_) prior_precision.head<3>() *= kFirstStepPriorScale;
  auto prior_cost = [&](const DofVector& x) {
    return 0.5 * (x - predicted).cwiseProduct(prior_precision).dot(x - predicted);
  };

  // The region term: the rendered silhouette's contour points against the next frame's
  // foreground probability (target 0.5), interior points against it (target 1).
  std::vector<const SurfacePoint*> region_points;
  std::vector<float> region_weight;
  if (region) {
    for (const SurfacePoint& p : contour_points_) {
      region_points.push_back(&p);
      region_weight.push_back(static_cast<float>(options_.region_weight));
    }
  }
  std::vector<Row> rows, trial_rows, region_rows, trial_region_rows;
  rows.reserve(points.size());
  trial_rows.reserve(points.size());
  std::array<std::vector<double>, kNumParts> scratch;
  NormalEquations equations;
  summary->rejected_steps = 0;
  for (int level = options_.pyramid_levels - 1; level >= 0; --level) {
    const Camera& camera = next.camera[level];
    // Coarse levels see the same surface through fewer pixels: use every stride-th point.
    const int stride =
        std::max(1, (1 << (2 * level)) / (2 * options_.sample_step_px * options_.sample_step_px));
    // A part thinner than min_part_width_px at this level is not resolved: its points would match
    // a neighbour's (the other leg's) as well as its own. Its joint stays where finer levels
    // will take it up; its parent carries it.
    std::array<bool, kNumParts> resolved;
    BodyData data;
    ForwardKinematics(model_, *q, &data);
    for (int part = 0; part < kNumParts; ++part) {
      const double z = (camera.cam_from_world * data.world_from_part[part].translation()).z();
      resolved[part] =
          part == 0 || (z > 0 && camera.fx * part_width_m_[part] / z >= options_.min_part_width_px);
    }
    std::array<bool, kNumDofs> frozen{};
    for (int part = 0; part < kNumParts; ++part) {
      for (int d : own_dofs_[part]) frozen[d] = !resolved[part];
    }
    for (int d = 0; d < kNumDofs; ++d) frozen[d] = frozen[d] || options_.fixed_dofs[d];

    // 1. Rows at the current pose, 2. robust scales, 3. normal equations and cost; for the
    // brightness term and, when there is one, the region term (each with its own scales).
    const int region_stride = std::max(1, 1 << level);
    auto build_region = [&](const DofVector& x, std::vector<Row>* out) {
      if (region) {
        BuildRowsAt(region_points, region_weight, region_points.size(), *region, level,
                    region_stride, resolved, x, out);
      }
    };
    std::array<double, kNumParts> scales{}, region_scales{};
    auto equations_at = [&](NormalEquations* total) {
      scales = RobustScales(rows, options_.min_scale_grey, &scratch);
      BuildNormalEquations(rows, scales, part_dofs_, options_.huber_k, total);
      if (!region) return;
      region_scales = RobustScales(region_rows, kMinRegionScale, &scratch);
      NormalEquations region_equations;
      BuildNormalEquations(region_rows, region_scales, part_dofs_, options_.huber_k,
                           &region_equations);
      total->hessian += region_equations.hessian;
      total->gradient += region_equations.gradient;
      total->cost += region_equations.cost;
    };
    auto build_brightness = [&](const DofVector& x, std::vector<Row>* out) {
      BodyData at;
      ForwardKinematics(model_, x, &at);
      BuildRows(points, set_weight, first_anchor, next, level, stride, resolved, at, out);
      if (options_.compensate_brightness) CompensateBrightness(options_.brightness, out);
      if (options_.compensate_shading)
        ApplyShading(options_.shading, light_.coefficients, at, part_dofs_, out);
    };
    build_brightness(*q, &rows);
    build_region(*q, &region_rows);
    equations_at(&equations);
    double cost = equations.cost + prior_cost(*q);
    double lambda = options_.damping;
    const int iterations = level <= 1 ? options_.fine_iterations : options_.iterations_per_level;
    for (int iteration = 0; iteration < iterations; ++iteration) {
      DofMatrix A = equations.hessian;
      A.diagonal() += prior_precision;
      const DofVector gradient = equations.gradient + prior_precision.cwiseProduct(*q - predicted);
      // 4. The damped step, accepted unless it raises the cost (at the same scales) by more than
      // the noise of the cost itself.
      DofVector step;
      if (!DampedStep(A, gradient, lambda, frozen, &step)) {
        summary->message = "the solve failed: a non-finite step at pyramid level " +
                           std::to_string(level) + " (" + std::to_string(equations.rows) + " rows)";
        return false;
      }
      const DofVector trial = ClampToLimits(model_, *q + step);
      build_brightness(trial, &trial_rows);
      build_region(trial, &trial_region_rows);
      double trial_cost = RobustCost(trial_rows, scales, options_.huber_k) + prior_cost(trial);
      if (region) trial_cost += RobustCost(trial_region_rows, region_scales, options_.huber_k);
      const double largest = step.cwiseAbs().maxCoeff();
      if (trial_cost <= cost * (1 + options_.cost_tolerance)) {
        *q = trial;
        std::swap(rows, trial_rows);
        std::swap(region_rows, trial_region_rows);
        equations_at(&equations);
        cost = equations.cost + prior_cost(*q);
        lambda = std::max(options_.damping, lambda / kDampingDecrease);
      } else {
        ++summary->rejected_steps;
        lambda = std::max(lambda * kDampingIncrease, kMinRejectedDamping);
      }
      if (largest < 1e-4 && iteration > 0) break;
    }
  }
  // The shared light, pooled: fitted at the solved pose, with the earlier frames' as its prior.
  if (options_.compensate_shading && !refining_) {
    std::array<bool, kNumParts> all_parts;
    all_parts.fill(true);
    BuildRowsAt(points, set_weight, first_anchor, next, 0, 1, all_parts, *q, &rows);
    ShadingFit prior = light_;
    prior.information *= 1 - 1 / options_.shading.memory_frames;
    ShadingFit updated;
    if (FitShading(options_.shading, rows, &prior, &updated)) light_ = updated;
  }
  // 5. The summary, of the accepted pose's normal equations at level 0, and of how far each part's
  // brightness moved from its anchors': on the level-0 rows at the solved pose, rebuilt
  // uncompensated (every part) where a compensation changed them.
  if (options_.compensate_brightness || (options_.compensate_shading && refining_)) {
    std::array<bool, kNumParts> all_parts;
    all_parts.fill(true);
    BuildRowsAt(points, set_weight, first_anchor, next, 0, 1, all_parts, *q, &rows);
  }
  const std::array<double, kNumParts> brightness = PartBrightnessChanges(options_.brightness, rows);
  summary->brightness_change_part = -1;
  summary->brightness_change = 0;
  for (int part = 0; part < kNumParts; ++part) {
    if (brightness[part] != 0 &&
        std::abs(brightness[part]) >= std::abs(summary->brightness_change)) {
      summary->brightness_change_part = part;
      summary->brightness_change = brightness[part];
    }
  }
  summary->residual_rms =
      equations.inliers ? std::sqrt(equations.inlier_square_sum / equations.inliers) : 0.0;
  DofMatrix A = equations.hessian;
  A.diagonal() += prior_precision;
  if (!Uncertainty(A, &summary->standard_error, &summary->condition_number)) {
    summary->message =
        "the solve failed: the normal matrix at the final pose is not positive "
        "definite";
    return false;
  }
  return true;
}

double Tracker::LostResidual(double residual) {
  // The residual of a good track is the sensor noise: a loss is a residual far above that floor.
  if (early_residuals_.size() < kNoiseFloorFrames) early_residuals_.push_back(residual);
  std::vector<double> early = early_residuals_;
  return std::max(options_.lost_residual_grey, options_.lost_residual_factor * Median(&early));
}

FrameSummary Tracker::Track(const cv::Mat& grey) {
  FrameSummary summary;
  summary.frame = ++frame_;
  summary.t_s = frame_ / camera_.fps;
  Pyramid next;
  BuildPyramid(grey, camera_, options_.pyramid_levels, &next.image, &next.image_and_gradient,
               &next.camera);
  const DofVector predicted = ClampToLimits(model_, pose_ + (pose_ - previous_pose_));
  DofVector q = predicted;
  const auto solve_start = std::chrono::steady_clock::now();
  const std::unique_ptr<Pyramid> region = RegionPyramid(grey);
  const ShadingFit light_before = light_;
  bool solved = Solve(next, region.get(), predicted, &q, &summary);
  bool rendered_at_q = false;  // visibility_ is of q already
  if (solved && options_.recheck_occlusion) {
    // The points were chosen where the previous pose showed them: those the solved pose hides
    // behind another part are dropped, and the frame solved again from the solved pose.
    RenderVisibility(q, visibility_.get());
    summary.occluded_points = DropOccludedPoints(*visibility_);
    rendered_at_q = summary.occluded_points == 0;
    if (!rendered_at_q) {
      light_ = light_before;
      const int rejected = summary.rejected_steps;
      solved = Solve(next, region.get(), predicted, &q, &summary);
      summary.rejected_steps += rejected;
    }
  }
  summary.solve_ms = MsSince(solve_start);
  summary.anchor_points = static_cast<int>(visible_anchors_.size());
  summary.points_used = static_cast<int>(frame_points_.size());
  previous_pose_ = pose_;
  pose_ = q;
  *current_ = std::move(next);

  const auto render_start = std::chrono::steady_clock::now();
  if (!rendered_at_q) RenderVisibility(pose_, visibility_.get());
  CollectPoints(*visibility_, *current_, &frame_points_);
  CollectContour(*visibility_, false, &contour_points_);
  SelectVisibleAnchors(*visibility_);
  summary.render_ms = MsSince(render_start);
  const DofVector solved_pose = pose_;
  bool limb_searched = false;
  if (solved && options_.search_limbs_each_frame && !visibility_->empty && SearchLimbs(grey)) {
    limb_searched = true;
    // The search corrects where the limb is, not how fast it moves: the previous pose moves with
    // it, so that the next prediction does not carry the correction on as a velocity.
    previous_pose_ += pose_ - solved_pose;
    CollectPoints(*visibility_, *current_, &frame_points_);
    CollectContour(*visibility_, false, &contour_points_);
    SelectVisibleAnchors(*visibility_);
    summary.message = "a limb off the silhouette was searched back onto it";
  }

  bool reacquirable = false;  // lost where the silhouette may find the skier again
  if (!solved) {
    summary.status = TrackStatus::kLost;  // summary.message says why
  } else if (!pose_.allFinite()) {
    summary.status = TrackStatus::kLost;
    summary.message = "the solve diverged (non-finite pose)";
  } else if (visibility_->empty) {
    summary.status = TrackStatus::kLost;
    summary.message = "the model left the image";
  } else if (static_cast<int>(frame_points_.size()) < options_.min_points) {
    summary.status = TrackStatus::kLost;
    summary.message = "too few visible points (" + std::to_string(frame_points_.size()) + ")";
  } else if (summary.residual_rms > LostResidual(summary.residual_rms)) {
    summary.status = TrackStatus::kLost;
    reacquirable = true;
    summary.message =
        "the residual blew up (" + std::to_string(summary.residual_rms) + " grey levels RMS)";
  } else if (summary.condition_number > 1e10 ||
             static_cast<int>(frame_points_.size()) < 3 * options_.min_points) {
    summary.status = TrackStatus::kWeak;
    summary.message = "poorly constrained (condition " + std::to_string(summary.condition_number) +
                      ", " + std::to_string(frame_points_.size()) + " points)";
  }
  if (summary.status != TrackStatus::kLost) {
    JudgeSilhouette(grey, &summary);
    reacquirable = summary.status == TrackStatus::kLost;
  }
  if (limb_searched && summary.status == TrackStatus::kOk) {
    // The solve had left a limb off the silhouette, and the search placed it by its outline
    // alone, which does not show how it bends toward the camera: agreeing with the silhouette
    // after the search is no evidence that the limb's angles are right. (The weak run that loses
    // a track counts frames that disagree with the silhouette, so this does not lose it.)
    summary.status = TrackStatus::kWeak;
    summary.message += " (weak: placed by its outline, its bend toward the camera unchecked)";
  }
  if (reacquirable) Reacquire(grey, &summary);
  return summary;
}

cv::Mat Tracker::Overlay(const cv::Mat& grey) {
  cv::Mat ids = cv::Mat::zeros(grey.size(), CV_8U);
  if (!visibility_->empty) {
    const int w = std::min(visibility_->part_id.cols, grey.cols - visibility_->x0);
    const int h = std::min(visibility_->part_id.rows, grey.rows - visibility_->y0);
    visibility_->part_id(cv::Rect(0, 0, w, h))
        .copyTo(ids(cv::Rect(visibility_->x0, visibility_->y0, w, h)));
  }
  return DrawModelOutline(grey, ids);
}

}  // namespace skiskill
