#include "pipeline/fit.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "body/image_io.h"
#include "common/error.h"
#include "common/files.h"
#include "common/output_folder.h"
#include "common/trajectory.h"
#include "pipeline/parse_number.h"
#include "pipeline/track.h"
#include "render/overlay.h"
#include "scenarios/scenario.h"
#include "tracker/foreground.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

constexpr int kMaxCachedFrames = 2000;  // frames kept in memory (640x480 grey: 600 MB)

nlohmann::ordered_json PerDof(const DofVector& q) {
  nlohmann::ordered_json json;
  for (int d = 0; d < kNumDofs; ++d) json[std::string(kDofNames[d])] = q[d];
  return json;
}

// The silhouette IoU, or null when it was not measured.
nlohmann::json Iou(const FrameSummary& summary) {
  return summary.silhouette_measured ? nlohmann::json(summary.silhouette_iou) : nlohmann::json();
}

}  // namespace

FitSession::FitSession(const BodyModel& model, std::unique_ptr<FrameSource> source,
                       GlBackend backend, const ForegroundOptions& foreground)
    : model_(model), source_(std::move(source)), backend_(backend), foreground_(foreground) {}

FitSession::~FitSession() = default;

int FitSession::frame_count() const {
  return source_->size() >= 0 ? source_->size() : static_cast<int>(frames_.size());
}

const cv::Mat& FitSession::Frame(int index) {
  if (index < 0) throw InputError(source_->origin(), "frame", "a frame index is >= 0");
  while (static_cast<int>(frames_.size()) <= index && !source_done_) {
    if (frames_.size() >= kMaxCachedFrames) {
      throw InputError(
          source_->origin(), "frame",
          "fit reads at most the first " + std::to_string(kMaxCachedFrames) + " frames of a clip");
    }
    cv::Mat grey;
    if (!source_->Next(&grey)) {
      source_done_ = true;
      break;
    }
    frames_.push_back(grey.clone());
  }
  if (index >= static_cast<int>(frames_.size())) {
    throw InputError(source_->origin(), "frame",
                     "frame " + std::to_string(index) + " is past the clip's end (" +
                         std::to_string(frames_.size()) + " frames)");
  }
  return frames_[index];
}

std::vector<unsigned char> FitSession::OverlayPng(int index, const DofVector& pose) {
  const cv::Mat& grey = Frame(index);
  if (!renderer_) {
    RenderOptions options;
    options.backend = backend_;
    options.background = Background::kUniform;
    renderer_ = std::make_unique<Renderer>(model_, options);
  }
  BodyData data;
  ForwardKinematics(model_, pose, &data);
  RenderedFrame frame;
  renderer_->Render(camera(), data, nullptr, true, &frame);
  std::vector<unsigned char> png;
  EncodeImage(".png", DrawModelOutline(grey, frame.part_id), &png,
              {cv::IMWRITE_PNG_COMPRESSION, 1});
  return png;
}

PoseRefinement FitSession::Refine(int index, const DofVector& pose) {
  const cv::Mat& grey = Frame(index);
  if (!tracker_) {
    TrackerOptions options;
    options.foreground = foreground_;
    const std::unique_ptr<FrameSource> pass = source_->ReopenWholeClip();
    BackgroundModel background = EstimateBackground(pass.get(), options.foreground);
    if (background.frames_used < options.foreground.min_background_frames) {
      throw InputError(source_->origin(), "refine",
                       "the clip's " + std::to_string(background.frames_used) +
                           " frames are too few for a background (at least " +
                           std::to_string(options.foreground.min_background_frames) +
                           "): the silhouette is unknown; fit by hand (--serve) or write the start "
                           "as given (--no-refine)");
    }
    auto tracker = std::make_unique<Tracker>(model_, camera(), options);
    tracker->SetBackground(std::move(background));
    tracker_ = std::move(tracker);
  }
  return tracker_->RefinePose(grey, pose);
}

DofVector FitSession::MovePelvis(const DofVector& pose, double dx_px, double dy_px,
                                 double depth_m) const {
  const Camera& cam = camera();
  const Eigen::Vector3d pelvis_in_world = pose.head<3>();
  Eigen::Vector3d pelvis_in_cam = cam.cam_from_world * pelvis_in_world;
  if (pelvis_in_cam.z() <= 0.1) {
    throw InputError("", "pose", "the pelvis is behind the camera: move it in front first");
  }
  // Across the image at the pelvis's depth, then along the line of sight through it.
  pelvis_in_cam.x() += dx_px * pelvis_in_cam.z() / cam.fx;
  pelvis_in_cam.y() += dy_px * pelvis_in_cam.z() / cam.fy;
  const double distance = pelvis_in_cam.norm();
  pelvis_in_cam *= std::max(0.5, distance + depth_m) / distance;
  DofVector moved = pose;
  moved.head<3>() = cam.cam_from_world.inverse() * pelvis_in_cam;
  return ClampToLimits(model_, moved);
}

DofVector RoughPose(const BodyModel& model, double x_m, double y_m, double heading_rad,
                    std::string_view stance) {
  DofVector q = DofVector::Zero();
  if (stance == "ski") {
    const Scenario basic = DefaultScenario();
    for (int d = 6; d < kNumDofs; ++d) q[d] = basic.dofs[d].mean;
    q[4] = basic.dofs[4].mean;  // trunk.ry: leaning forward
  } else if (stance != "upright") {
    throw InputError("", "--stance",
                     "expected ski or upright, not \"" + std::string(stance) + "\"");
  }
  q[5] = heading_rad;
  BodyData data;
  ForwardKinematics(model, q, &data);
  q[0] = x_m;
  q[1] = y_m;
  q[2] = -LowestSurfaceHeight(model, data);  // the lowest point of the standing model on the snow
  return ClampToLimits(model, q);
}

DofVector ParsePose(const std::string& text, const BodyModel& model) {
  std::vector<std::string> fields;
  std::istringstream in(text);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (fields.size() != kNumDofs || (!text.empty() && text.back() == ',')) {
    throw InputError("", "pose", "expected 22 comma-separated numbers in docs/contracts.md order");
  }
  DofVector q;
  for (int d = 0; d < kNumDofs; ++d) {
    const std::optional<double> value = ParseFiniteNumber(fields[d]);
    if (!value) {
      throw InputError(
          "", "pose", std::string(kDofNames[d]) + ": \"" + fields[d] + "\" is not a finite number");
    }
    q[d] = *value;
  }
  const int outside = FirstDofOutsideLimits(model, q, 1e-9);
  if (outside >= 0) {
    throw InputError("", "pose",
                     std::string(kDofNames[outside]) + " is outside its limits [" +
                         std::to_string(model.limits[outside].lower) + ", " +
                         std::to_string(model.limits[outside].upper) + "]");
  }
  return q;
}

nlohmann::ordered_json RefinementJson(const PoseRefinement& refinement) {
  nlohmann::ordered_json json = {{"silhouette_iou_before", Iou(refinement.before)},
                                 {"silhouette_iou_after", Iou(refinement.after)},
                                 {"moved", PerDof(refinement.moved)}};
  const FrameSummary& after = refinement.after;
  if (after.silhouette_se_measured) {
    json["silhouette_standard_error"] =
        PerDof(Eigen::Map<const DofVector>(after.silhouette_standard_error.data()));
    nlohmann::ordered_json undetermined = nlohmann::ordered_json::array();
    for (int d : after.undetermined_dofs) undetermined.push_back(kDofNames[d]);
    json["undetermined_by_silhouette"] = undetermined;
  } else {
    json["silhouette_standard_error"] = nullptr;
    json["undetermined_by_silhouette"] = nullptr;
  }
  // What the refinement moved the angles the silhouette checks: the start's error there, and
  // the estimate of its error where the silhouette cannot check (Tracker's JudgeHandFit).
  json["hand_fit_error_rms_deg"] =
      after.hand_fit_error_measured
          ? nlohmann::ordered_json(after.hand_fit_error_rms_rad * 180 / M_PI)
          : nlohmann::ordered_json(nullptr);
  json["unchecked_likely_off"] = after.hand_fit_far_off;
  json["hand_fit_unverified"] = after.hand_fit_unverified;
  // The DOFs the silhouette cannot check that the refinement moved by more than it can tell
  // apart: their refined values are guesses (Tracker's JudgeHandFit; `track` makes frame 0 weak).
  nlohmann::ordered_json guessed = nlohmann::ordered_json::array();
  for (int d : after.moved_unchecked_dofs) guessed.push_back(kDofNames[d]);
  json["moved_unchecked"] = guessed;
  // The suit's texture at the refined pose (Tracker's JudgeTexture): too plain, and `track`
  // makes frame 0 weak.
  json["texture_std_grey"] = after.texture_measured ? nlohmann::ordered_json(after.texture_std_grey)
                                                    : nlohmann::ordered_json(nullptr);
  json["texture_plain"] = after.texture_plain;
  return json;
}

std::string SaveFit(const FitRequest& request, const DofVector& start, const DofVector& pose,
                    const PoseRefinement* refinement) {
  OutputPolicy policy{"fit", {request.clip, request.camera_path, request.init_path}, request.force};
  StagedDirectory out(request.out_dir, policy);
  Trajectory init;
  init.t_s = {0.0};
  init.values = pose.transpose();
  WriteTrajectoryCsv((out.path() / "init.csv").string(), init);
  nlohmann::ordered_json fit;
  fit["clip"] = request.clip;
  fit["frame"] = request.frame;
  fit["start"] = PerDof(start);
  fit["pose"] = PerDof(pose);
  fit["moved_from_start"] = PerDof(pose - start);
  if (refinement) fit["refinement"] = RefinementJson(*refinement);
  WriteFileAtomically(out.path() / "fit.json", fit.dump(2) + "\n");
  out.Commit();
  return (fs::path(request.out_dir) / "init.csv").string();
}

DofVector FitStartPose(const FitRequest& request, const BodyModel& model) {
  if (!request.init_path.empty() && request.rough) {
    throw InputError("", "--init", "give --init or --rough, not both");
  }
  if (request.rough) {
    const Eigen::Vector3d& r = *request.rough;
    if (!r.allFinite()) throw InputError("", "--rough", "expected X,Y,HEADING as finite numbers");
    return RoughPose(model, r.x(), r.y(), r.z() * std::numbers::pi / 180, request.stance);
  }
  if (!request.init_path.empty()) {
    TrackRequest track;  // the same reading of a first pose as `track --init`
    track.input = request.clip;
    track.init_path = request.init_path;
    return InitialPose(track, model);
  }
  throw InputError("", "--rough", "a start is needed: --rough X,Y,HEADING or --init POSE.csv");
}

}  // namespace skiskill
