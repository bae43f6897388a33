// `skiskill fit`'s work: the paper's hand fit of the first pose, as a local web page that skiskill
// serves itself (127.0.0.1 only), or headless from a rough start. The page shows a frame with the
// model's outline drawn by skiskill's own renderer; the pelvis is dragged in the image and scrolled
// in depth, each joint has a slider within its limits, and Save writes OUT/init.csv (a one-row
// trajectory CSV, docs/contracts.md), which `skiskill track --init` reads.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "body/body_model.h"
#include "render/renderer.h"
#include "tracker/frame_source.h"
#include "tracker/tracker.h"

namespace skiskill {

struct FitRequest {
  std::string clip;         // a frames folder or a video file
  std::string camera_path;  // for a video: camera.json (default: beside the video)
  std::string body_model_path = DefaultBodyModelPath();
  std::string out_dir;    // OUT/init.csv and OUT/fit.json
  std::string init_path;  // a starting pose (a trajectory CSV; its first row)
  // Or a rough start: pelvis at (x, y) on the snow in W, metres, facing heading_deg from +x toward
  // +y, its joints in `stance`.
  std::optional<Eigen::Vector3d> rough;
  std::string stance = "ski";  // the rough start's joints: "ski" or "upright" (RoughPose)
  int frame = 0;               // the frame the pose is fitted on
  bool serve = false;          // the web page; else headless: the start pose, refined, is written
  bool refine = true;          // headless: refine the start against the frame's silhouette first
  int port = 0;                // 0: any free port
  bool force = false;          // write into an --out folder holding other files (keeping them)
  GlBackend backend = DefaultGlBackend();
  ForegroundOptions foreground;  // the silhouette's foreground (shadow_ratio: cast shadows)
};

// What the page works on: the clip's frames (read once, on demand), the camera and the model.
// Rendering happens on whichever thread first draws (the GL context stays there): the server uses
// a single worker thread.
class FitSession {
 public:
  // Throws InputError for a clip that cannot be opened (naming it).
  FitSession(const BodyModel& model, std::unique_ptr<FrameSource> source, GlBackend backend,
             const ForegroundOptions& foreground = ForegroundOptions());
  ~FitSession();

  const Camera& camera() const { return source_->camera(); }
  const BodyModel& model() const { return model_; }
  // Frames known so far, or the clip's length when the source knows it (a folder).
  int frame_count() const;
  // Frame `index` (8-bit grey); InputError when the clip is shorter.
  const cv::Mat& Frame(int index);
  // Frame `index` with the model's outline at `pose` over it, as PNG bytes.
  std::vector<unsigned char> OverlayPng(int index, const DofVector& pose);
  // `pose` with the pelvis moved dx_px, dy_px in the image at its own depth, and depth_m along
  // the camera's line of sight through it (positive: away from the camera).
  DofVector MovePelvis(const DofVector& pose, double dx_px, double dy_px, double depth_m) const;
  // `pose` refined against frame `index`'s silhouette (the tracker's hand-fit refinement; the
  // clip's background is estimated on the first call). InputError when the clip is too short for
  // a background or the camera does not see the model.
  PoseRefinement Refine(int index, const DofVector& pose);
  // Drops the renderer and the tracker (and their GL contexts): call on the thread that drew.
  void ReleaseRenderer() {
    renderer_.reset();
    tracker_.reset();
  }

 private:
  const BodyModel& model_;
  std::unique_ptr<FrameSource> source_;
  GlBackend backend_;
  ForegroundOptions foreground_;
  std::vector<cv::Mat> frames_;
  bool source_done_ = false;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<Tracker> tracker_;  // made, with the background, by the first Refine
};

// The rough start: the pelvis at (x, y) with the model's lowest point on the snow, facing
// heading_rad, its joints in a stance: "ski", the basic slalom stance every scenario starts from
// (the default scenario's mean of each joint: knees 0.75 rad, hips -0.55 rad, trunk forward
// 0.25 rad, arms out); "upright", every joint 0 (standing, walking). InputError for another name.
DofVector RoughPose(const BodyModel& model, double x_m, double y_m, double heading_rad,
                    std::string_view stance = "ski");

// A pose as the page sends it: 22 comma-separated numbers in docs/contracts.md order, finite and
// within the model's limits. Throws InputError("pose", ...) saying which is wrong.
DofVector ParsePose(const std::string& text, const BodyModel& model);

// Writes OUT/init.csv and OUT/fit.json (the frame, the start and the fitted pose, and the last
// refinement when there was one) whole, under the output contract (docs/output.md). Returns
// OUT/init.csv.
std::string SaveFit(const FitRequest& request, const DofVector& start, const DofVector& pose,
                    const PoseRefinement* refinement = nullptr);

// fit.json's record of a refinement: the silhouette IoU before and after (null when not
// measured) and how far each DOF moved.
nlohmann::ordered_json RefinementJson(const PoseRefinement& refinement);

// The pose the fit starts from: --rough's pose in --stance, or --init's first row read as `track
// --init` reads it. InputError when neither or both are given, or a rough start is not finite.
DofVector FitStartPose(const FitRequest& request, const BodyModel& model);

}  // namespace skiskill
