// The tracker: the 22 motion parameters from pixels, by the paper's spatio-temporal gradient
// method (eqs. 1-5) made to work on real motion. Per frame it renders the model at the current
// pose to find each part's visible surface points, and solves for the pose of the next frame by
// robust, damped Gauss-Newton on brightness constancy, coarse to fine over an image pyramid: each
// linearised step is eq. 3 with the point's Jacobian of eq. 5. Two templates constrain it: the
// previous frame (what is visible now) and the first frame (the appearance taken at the hand fit,
// which anchors the drift of frame-to-frame integration).
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "body/body_model.h"
#include "body/camera.h"
#include "render/renderer.h"
#include "tracker/foreground.h"
#include "tracker/smoother.h"
#include "tracker/solve_steps.h"

namespace skiskill {

struct TrackerOptions {
  int pyramid_levels = 5;        // coarsest level sees motions of ~2^levels px/frame
  int iterations_per_level = 4;  // Gauss-Newton steps at each coarse level
  int fine_iterations = 10;  // Gauss-Newton steps at the two finest levels (where limbs are solved)
  int sample_step_px = 1;    // grid step of the surface points, level-0 pixels
  int edge_margin_px = 1;    // points this close to a silhouette or occlusion edge are dropped
  double min_part_width_px = 4;  // a level solves a part's joint only where the part is this wide
  double huber_k = 0.7;          // in units of each part's robust residual scale
  double min_scale_grey = 0.5;   // floor on a part's robust residual scale, grey levels
  // Constant-velocity prior: the prediction misses by acceleration x dt², so its sigma is an
  // acceleration (0.03 rad and 0.01 m a frame at 30 fps).
  double prior_accel_rad = 27;  // rad/s²
  double prior_accel_m = 9;     // m/s²
  double damping = 1e-3;        // Levenberg-Marquardt damping, relative to the diagonal
  // A step is rejected (and the damping raised) when it raises the robust cost by more than this
  // fraction: near the minimum the cost moves by ~0.1% from sampling alone, and rejecting those
  // steps stops the solve short of it.
  double cost_tolerance = 1e-2;
  double anchor_weight = 3.0;  // weight of the first-frame appearance against the previous frame
  double lost_residual_grey = 35;  // a frame is lost when its inlier residual RMS exceeds this ...
  double lost_residual_factor =
      3;                 // ... and this many times the median of the first frames' (noise)
  int min_points = 150;  // fewer usable points than this: lost
  // Silhouette agreement (needs a background: TrackFrames estimates one unless use_foreground is
  // false). A frame is weak when the rendered model's IoU with the foreground falls below
  // weak_iou, or when the part that agrees least has less than weak_part_foreground of its
  // rendered pixels on foreground; this many weak frames in a row are lost (0: never).
  bool use_foreground = true;
  ForegroundOptions foreground;
  double weak_iou = 0.6;              // silhouette IoU, 0-1
  double weak_part_foreground = 0.6;  // share of a part's rendered pixels on foreground, 0-1
  int min_part_pixels = 40;           // parts with fewer rendered pixels are not judged, px
  int lost_after_weak_frames = 15;    // frames
  double refuse_initial_iou = 0.5;  // a hand fit below this IoU at frame 0 is refused, 0-1
  // Re-acquisition: a frame lost by its silhouette (the weak run above) or by its residual is
  // refined against its own silhouette, as the hand fit is (the region term alone, a prior at the
  // lost pose); when the refined model agrees with the silhouette (not weak by the rules above)
  // the track goes on from there with a new appearance anchor, and that frame is weak, its message
  // saying so. At most this many times per clip (0: a lost track stops at once).
  int max_reacquisitions = 3;
  // A DOF whose absolute value frame 0's silhouette pins no better than this standard error is
  // "not determined by the silhouette" (frame 0's message, report.json, fit.json): an error of
  // the hand fit there is invisible to every check. The defaults are a third of the errors the
  // tracker must not hide (10 deg, 10 cm), so that such an error would stand 3 standard errors
  // out where the DOF is determined. docs/tracker.md has the measurement.
  double undetermined_se_rad = 0.0582;  // rad (10/3 deg)
  double undetermined_se_m = 0.0333;    // m (10/3 cm)
  // A suit plainer than this makes frame 0 weak: the median over the parts of the standard
  // deviation of their first-frame templates, grey levels (FrameSummary::texture_std_grey). On
  // the paper ladder from a perfect first pose, suits measured at 4 grey (texture contrast 5) drift
  // in the knees by up to 39 deg and at 8 grey (contrast 10) rank wrong, with every frame "ok" and
  // standard errors of 0.1 deg; at 15 grey and above (contrast 12, 20, and 40 with lighting,
  // noise, JPEG or a smaller image) they track within 2 deg. docs/tracker.md. 0: never.
  double plain_texture_std_grey = 10;
  // Region term: weight of each outline point's foreground-probability residual (target one half,
  // in probability x 255, robustly scaled like the brightness rows) beside a brightness row's
  // weight of 1. 0: the silhouette only judges, it does not pull.
  double region_weight = 1.0;
  // Refine the hand fit against frame 0's silhouette (region term alone, outline and interior)
  // before the appearance anchor is taken; frame 0's message in diagnostics.csv says how far each
  // DOF moved. Off by default: from a perfect hand fit it moves the pose off the truth (the
  // foreground's holes and closing bias the silhouette's optimum), and the paper ladder's joint
  // RMSE goes from 0.2 to 1.6 deg (docs/tracker.md).
  bool refine_initial_pose = false;
  // The refinement's prior, centred on the pose it starts from, per DOF: the constant-velocity
  // prior's one-frame sigma at 30 fps (prior_accel x dt^2), where the refinement was measured,
  // now the same at every frame rate (it was 9x looser at 10 fps). Looser is worse: at 3 deg and
  // 2 cm, refining the perfect first pose left a joint > 10 deg off for > 10 frames in 2 of the
  // 4 paper skiers (tools/hand_fit_study.py, docs/tracker.md).
  double refine_prior_sigma_rad = 0.03;  // rad
  double refine_prior_sigma_m = 0.01;    // m
  // Shading: each part's brightness may change against its first-frame templates by a gain and
  // an offset, estimated with the pose and taken out of its residuals (CompensateBrightness).
  // Without it a part turning to or from the light breaks brightness constancy
  // (render.lighting). Off by default: on a plain suit it makes the track worse, since a part's
  // mean brightness is then much of what places it (docs/tracker.md has the figures).
  bool compensate_brightness = false;
  BrightnessOptions brightness;
  // Shading by one distant light shared by every part and fixed in the world, fitted from the
  // surface's normals after each frame's solve and held in the next (FitShading, ApplyShading):
  // a part's brightness changes only as its normals turn against that light, so that its mean
  // brightness against the background stays a cue. Off by default (docs/tracker.md has the
  // figures).
  bool compensate_shading = false;
  ShadingOptions shading;
  // The shared light as one number, as `track --shading`, a ladder's `tracker.shading` and the
  // sweep factor `shading` give it: 0 off, 1 or 2 on with that order of spherical harmonics.
  int ShadingOrderOrOff() const { return compensate_shading ? shading.order : 0; }
  void SetShadingOrderOrOff(int order) {
    compensate_shading = order > 0;
    if (order > 0) shading.order = order;
  }
  // DOFs held at the first pose's value in every solve, refinement and limb search (true: held).
  // For a subject too small or too hidden for a DOF to be seen (a walker's arms inside a coat,
  // the hips' twist of a 100-px figure): the solve then cannot use it to absorb other errors.
  // None by default.
  std::array<bool, kNumDofs> fixed_dofs{};
  // After each frame's solve, search the limbs that the solve left off the silhouette (a judged
  // part under weak_part_foreground on foreground) on the refinement's grid (SearchLimbs) before
  // the frame is judged. For limbs that move further in a frame than the region term reaches
  // (a walker's legs at 10 fps). A frame whose limb the search moved is weak: the outline does
  // not show a limb's bend toward the camera. Off by default: the paper's clips need no search,
  // and each searched limb costs up to ~700 renders of the limb (fewer with fixed_dofs).
  bool search_limbs_each_frame = false;
  // After each frame's solve, the frame-to-frame points and anchors that the solved pose puts
  // behind another part (legs crossing in the image, an arm before the trunk) are dropped and the
  // frame is solved again from there: the points were chosen where the previous pose showed them,
  // and once hidden their residuals compare another part's texture with theirs. Off by default:
  // measured, it changes well-tracked clips little (a crossing knee's worst error 0.041 -> 0.029
  // rad on one knob skier), and tracks that fail it changes either way (docs/tracker.md).
  bool recheck_occlusion = false;
  GlBackend backend = DefaultGlBackend();
  SmootherOptions smoother;  // Kalman / RTS on (q, dq/dt)
  bool smooth = true;        // false: velocities by central differences of the raw track

  bool Check(std::string* why) const;
};

// The options of `options` that differ from the defaults (TrackerOptions()) and change a track,
// each as "name value" ("region_weight 4", "fixed_dofs r_upper_arm.rx"): the scores' intervals
// were calibrated on tracks made with the defaults (results/score_intervals), so a track made
// otherwise claims no measured coverage. The GL backend (the same pixels) and
// max_reacquisitions (a re-acquired track is weak anyway) are not counted.
std::vector<std::string> OptionsNotAsCalibrated(const TrackerOptions& options);

enum class TrackStatus { kOk, kWeak, kLost };
const char* TrackStatusName(TrackStatus status);

struct FrameSummary {
  int frame = 0;
  double t_s = 0;
  int points_used = 0;          // frame-to-frame points at level 0
  int anchor_points = 0;        // first-frame points at level 0
  double residual_rms = 0;      // grey levels, inliers at level 0
  double condition_number = 0;  // of the scaled normal matrix at level 0
  int rejected_steps = 0;       // damped steps that did not lower the cost, all levels
  // Points (frame-to-frame and anchors) that the first solve's pose hid behind another part,
  // dropped before the frame was solved again (TrackerOptions::recheck_occlusion); 0: one solve.
  int occluded_points = 0;
  // Silhouette agreement at the solved pose, when a background is known (else not measured).
  bool silhouette_measured = false;
  double silhouette_iou = 0;         // rendered model against thresholded foreground, 0-1
  double worst_part_foreground = 0;  // least share of a judged part's pixels on foreground, 0-1
  int worst_part = -1;               // that part (docs/contracts.md order), -1 when none judged
  // The part whose brightness moved furthest from its first-frame appearance, and by how much
  // (signed share: -0.1 is 10% darker; PartBrightnessChanges), at the solved pose; -1 and 0 when
  // no part had enough anchors in view. Shading or exposure: the tracking noise's draws were
  // calibrated on frames without it (docs/tracker.md, "Brightness change").
  int brightness_change_part = -1;
  double brightness_change = 0;
  std::array<double, kNumDofs> standard_error{};  // rad or m, from the solve's covariance
  // Frame 0 only, when a background is known: how well the silhouette alone pins each DOF's
  // absolute value at the hand fit (rad or m; SilhouetteStandardErrors), and which DOFs it does
  // not determine (above TrackerOptions::undetermined_se_*): their values are the hand fit's,
  // and no later check can see an error in them.
  bool silhouette_se_measured = false;
  std::array<double, kNumDofs> silhouette_standard_error{};
  std::vector<int> undetermined_dofs;
  // Frame 0 refined against the silhouette (refine_initial_pose, RefinePose), with
  // silhouette_se_measured: the RMS of how far the refinement moved the rotations the silhouette
  // determines, rad. A lower bound on the hand fit's error there (the refinement's prior holds
  // the move back), and so on its error in the DOFs no check can see: above undetermined_se_rad
  // frame 0 is weak.
  bool hand_fit_error_measured = false;
  double hand_fit_error_rms_rad = 0;
  // hand_fit_error_rms_rad above undetermined_se_rad, with DOFs the silhouette cannot check: those
  // are likely off as far or further (frame 0 weak).
  bool hand_fit_far_off = false;
  // Refined, but the silhouette checked fewer than 3 joint angles and they barely moved: how far
  // off the hand fit is cannot be told, and nothing vouches for it (frame 0 weak).
  bool hand_fit_unverified = false;
  // Refined: the undetermined DOFs the refinement moved by more than undetermined_se_* (their
  // refined values are guesses; frame 0 weak).
  std::vector<int> moved_unchecked_dofs;
  // Frame 0 (and RefinePose's refined pose): the suit's texture, the median over the parts (with
  // at least 40 anchors) of the standard deviation of their first-frame templates at level 0,
  // grey levels; below TrackerOptions::plain_texture_std_grey the suit is too plain to hold the
  // DOFs the silhouette does not determine, and frame 0 is weak.
  bool texture_measured = false;
  double texture_std_grey = 0;
  bool texture_plain = false;
  // The track was lost at this frame and re-acquired against its silhouette (status weak).
  bool reacquired = false;
  TrackStatus status = TrackStatus::kOk;
  std::string message;  // why, when not kOk
  double render_ms = 0, solve_ms = 0;
};

// What RefinePose did: the pose it reached, how far each DOF moved (rad, m) and the silhouette
// agreement (FrameSummary's silhouette fields) before and after.
struct PoseRefinement {
  DofVector pose = DofVector::Zero();
  DofVector moved = DofVector::Zero();
  FrameSummary before, after;
};

// A DOF's value in the unit people read: "-3.2 deg" for a rotation (given in rad), "4.5 cm" for a
// translation (given in m), one decimal.
std::string DofValueText(int dof, double value);

// frame's undetermined DOFs, each with its silhouette standard error: " trunk.tx ±22.0 cm knee..."
// (one leading space per DOF; empty when none, or when not measured).
std::string UndeterminedDofsText(const FrameSummary& frame);

// frame's moved_unchecked_dofs, each with how far `moved` (rad, m) took it: " l_upper_leg.rz
// 19.3 deg ..." (one leading space per DOF; empty when none).
std::string MovedUncheckedText(const FrameSummary& frame, const DofVector& moved);

class Tracker {
 public:
  // Throws RunError when no GL context can be made, InputError for bad options.
  Tracker(const BodyModel& model, const Camera& camera, const TrackerOptions& options);
  ~Tracker();

  // The first frame and its hand-fitted pose. A camera that does not see the model: InputError.
  FrameSummary Initialize(const cv::Mat& grey, const DofVector& initial_pose);
  // The next frame: its pose, and how the solve went.
  FrameSummary Track(const cv::Mat& grey);
  // The clip's background: from now on each frame's silhouette agreement is measured, and
  // Initialize refuses a hand fit that does not agree. Call before Initialize.
  void SetBackground(BackgroundModel background);
  // The hand-fit refinement alone (what Initialize does with refine_initial_pose), for the fit
  // page: `pose` moved to agree with grey's silhouette. Needs SetBackground (else InputError); a
  // pose the camera does not see: InputError. Initialize must follow before Track.
  PoseRefinement RefinePose(const cv::Mat& grey, const DofVector& pose);

  const DofVector& pose() const { return pose_; }
  // How far Initialize's refinement moved the hand fit (rad, m; zero when not refined).
  const DofVector& refinement() const { return refinement_; }
  // The model's outline at the current pose over `grey` (BGR), as in the paper's Figs. 5-8.
  cv::Mat Overlay(const cv::Mat& grey);

 private:
  struct Pyramid;
  struct SurfacePoint;
  struct Visibility;
  // The model at pose q in a region of interest round it; `parts` (Renderer::Render's) only, and
  // without the interior mask unless asked (the limb search needs only the silhouette).
  void RenderVisibility(const DofVector& q, Visibility* visibility, std::uint32_t parts = kAllParts,
                        bool with_interior = true);
  void CollectPoints(const Visibility& visibility, const Pyramid& pyramid,
                     std::vector<SurfacePoint>* points) const;
  void SelectVisibleAnchors(const Visibility& visibility);
  // Drops the frame points and visible anchors that `visibility`'s pose puts behind another part
  // (its render shows a nearer part there); returns how many.
  int DropOccludedPoints(const Visibility& visibility);
  // The residual rows of `points` at the pose whose kinematics `data` holds, on one pyramid
  // level (every stride-th point, resolved parts only). Points from first_anchor on are
  // first-frame anchors (Row::set 1).
  void BuildRows(const std::vector<const SurfacePoint*>& points,
                 const std::vector<float>& set_weight, size_t first_anchor, const Pyramid& next,
                 int level, int stride, const std::array<bool, kNumParts>& resolved,
                 const BodyData& data, std::vector<Row>* rows) const;
  // BuildRows at pose q.
  void BuildRowsAt(const std::vector<const SurfacePoint*>& points,
                   const std::vector<float>& set_weight, size_t first_anchor, const Pyramid& next,
                   int level, int stride, const std::array<bool, kNumParts>& resolved,
                   const DofVector& q, std::vector<Row>* rows) const;
  // Coarse to fine damped Gauss-Newton from *q (the prediction) to the next frame's pose. False,
  // with summary->message saying why, when the solve failed (a non-finite step, or a normal
  // matrix that is not positive definite at the end): *q is then the last accepted pose.
  bool Solve(const Pyramid& next, const Pyramid* region, const DofVector& predicted, DofVector* q,
             FrameSummary* summary);
  // Frame 0's foreground probability pyramid (x 255) for the region term; null without one.
  // measure_only: also when the region term is off (region_weight 0), for
  // MeasureSilhouetteInformation.
  std::unique_ptr<Pyramid> RegionPyramid(const cv::Mat& grey, bool measure_only = false) const;
  // Moves pose_ to agree with grey's silhouette (current_ must be grey's pyramid):
  // AlignToForegroundBlob, then the region term alone. Returns how far pose_ moved.
  DofVector RefineToSilhouette(const cv::Mat& grey);
  // A frame lost by its silhouette or residual (summary, current_ and pose_ of it): refined
  // against its silhouette and, when that agrees, the track starts again there
  // (max_reacquisitions).
  void Reacquire(const cv::Mat& grey, FrameSummary* summary);
  // A limb (a part hanging from the trunk, with the parts below it) of which some part lies
  // mostly off the foreground (under weak_part_foreground of its pixels; needs a background) is
  // beyond the region term's reach of a few pixels: its joints' DOFs are searched on a grid
  // around pose_ for the model's silhouette IoU against grey's foreground, less a small cost on
  // the move, coarse then fine. Moves pose_ (and visibility_) to the best; true when it moved.
  bool SearchLimbs(const cv::Mat& grey);
  // Moves the pelvis so the rendered silhouette (visibility_ at pose_) lands on the foreground
  // blob it overlaps most, or the nearest one: centroids together, at the pelvis's depth. False
  // when there is no background, no silhouette or no blob.
  bool AlignToForegroundBlob(const cv::Mat& grey);
  // The rendered silhouette's outline pixels (and, with `interior`, a grid of pixels inside it),
  // as surface points for the region term.
  void CollectContour(const Visibility& visibility, bool interior,
                      std::vector<SurfacePoint>* points) const;
  // Fills summary's silhouette_standard_error and undetermined_dofs at pose_ (visibility_): the
  // region term's outline and interior rows at level 0 against `region`, robustly scaled,
  // inverted under a weak prior (1 rad, 1 m) that keeps what the silhouette cannot see finite.
  void MeasureSilhouetteInformation(const Pyramid& region, FrameSummary* summary) const;
  // Fills summary's hand_fit_error_* from `moved` (refined minus hand fit) and its
  // undetermined_dofs; a hand fit off by more than undetermined_se_rad there makes it weak.
  void JudgeHandFit(const DofVector& moved, FrameSummary* summary) const;
  // FrameSummary's texture fields from a pose's surface points (frame 0's anchors, or the
  // refined pose's points); weak when the suit is plain.
  void JudgeTexture(const std::vector<SurfacePoint>& points, FrameSummary* summary) const;
  // The background model's part in `window` (an image rectangle; needs background_).
  BackgroundModel BackgroundIn(const cv::Rect& window) const;
  // Fills summary's silhouette agreement at the current visibility against grey's foreground.
  void MeasureSilhouette(const cv::Mat& grey, FrameSummary* summary) const;
  // The pixels of `visibility` inside `window` (an image rectangle) against `mask` (foreground,
  // 255) where `trusted`: both of the window's size.
  struct SilhouetteCounts;
  // The silhouette of the parts a search does not move, over a window, with what it alone
  // counts against the foreground (integral images, so that a candidate rescans only its own
  // region of interest).
  struct RestSilhouette;
  RestSilhouette MakeRestSilhouette(const Visibility& rest, const cv::Rect& window,
                                    const cv::Mat& mask, const cv::Mat& trusted) const;
  // The IoU of the union of `rest` and `moved`'s silhouette against the foreground mask over the
  // trusted pixels of the window (those of MakeRestSilhouette).
  double UnionIou(const RestSilhouette& rest, const Visibility& moved, const cv::Mat& mask,
                  const cv::Mat& trusted) const;
  SilhouetteCounts CountSilhouette(const Visibility& visibility, const cv::Rect& window,
                                   const cv::Mat& mask, const cv::Mat& trusted) const;
  // Measures the silhouette agreement; a disagreeing frame is weak, the lost_after_weak_frames-th
  // in a row lost.
  void JudgeSilhouette(const cv::Mat& grey, FrameSummary* summary);
  // The residual RMS above which the frame with this residual is lost.
  double LostResidual(double residual);

  const BodyModel& model_;
  Camera camera_;
  TrackerOptions options_;
  std::unique_ptr<Renderer> renderer_;
  std::array<std::vector<int>, kNumParts> part_dofs_;  // DOFs that move each part
  std::array<std::vector<int>, kNumParts> own_dofs_;   // DOFs of each part's own joint
  std::array<double, kNumParts> part_width_m_{};       // thickness of each part's mesh
  std::unique_ptr<Pyramid> current_;
  std::unique_ptr<Visibility> visibility_;
  std::vector<SurfacePoint> frame_points_;    // visible at the current frame, its intensities
  std::vector<SurfacePoint> contour_points_;  // on the outline at the current frame
  std::vector<SurfacePoint> anchors_;         // visible at the first frame, its intensities
  std::vector<int> visible_anchors_;
  DofVector pose_ = DofVector::Zero(), previous_pose_ = DofVector::Zero();
  int frame_ = 0;
  std::vector<double> early_residuals_;          // of the first frames: the noise floor
  ShadingFit light_;  // the shared light, pooled over the frames so far (compensate_shading)
  std::unique_ptr<BackgroundModel> background_;  // null: silhouettes not measured
  bool refining_ = false;  // Solve's prior is the hand fit's error (refine_prior_sigma_*)
  DofVector refinement_ = DofVector::Zero();     // refined minus hand-fitted first pose
  int weak_run_ = 0;                             // consecutive frames weak by their silhouette
  int reacquisitions_ = 0;                       // of this clip
};

}  // namespace skiskill
