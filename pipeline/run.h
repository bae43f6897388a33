// `skiskill run`: the whole pipeline for every skier of a ladder (make or load the trajectory,
// render, track, evaluate), then the ranking from tracked data against the ladder's expected order
// and against the ranking from the ground truth; a report people want to read.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "evaluator/evaluator.h"
#include "pipeline/accuracy.h"
#include "pipeline/progress.h"
#include "render/gl_context.h"
#include "scenarios/scenario.h"
#include "tracker/track_sequence.h"
#include "tracker/tracker.h"

namespace skiskill {

struct RunRequest {
  std::string ladder_path;  // empty: the built-in paper ladder
  // --body: the body model of every skier without its own `body:` in the ladder; empty: the
  // default skier.yaml.
  std::string body_path;
  std::string out_dir = "out";
  int jobs = 0;  // skiers in parallel; 0: the number of cores
  GlBackend backend = DefaultGlBackend();
  TrackerOptions tracker;    // (its backend is set from `backend`)
  bool keep_frames = false;  // keep each skier's rendered frames in the output
  bool figures = true;       // draw the PNG figures and report.html (tools/plot_report.py)
  // Applied to every scenario skier before rendering (a sweep's degradations); identity if empty.
  std::function<void(Scenario*)> adjust_scenario;
  // Applied to `tracker` after the ladder's own `tracker:` settings (a sweep's tracker factors,
  // which therefore win); identity if empty.
  std::function<void(TrackerOptions*)> adjust_tracker;
  bool force = false;  // --force: write into a folder holding other files (keeping them)
};

struct StageTimes {
  double render_s = 0, track_s = 0, evaluate_s = 0;
};

struct SkierRun {
  std::string name;
  int frames = 0;             // frames tracked (up to the lost one)
  int frames_total = 0;       // frames rendered
  int frames_weak = 0;        // frames the tracker marked weak
  // DOFs whose absolute value frame 0's silhouette does not determine (FrameSummary): the hand
  // fit's values, which no check of the track can confirm. Unset when it was not measured (no
  // background: a clip too short, or the silhouette check off).
  std::optional<std::vector<std::string>> undetermined_by_silhouette;
  std::vector<int> reacquired_frames;  // where the track was lost and re-acquired (weak frames)
  // How far the parts' brightness moved from frame 0's (shading, exposure, or a part off its
  // place).
  BrightnessChangeSummary brightness;
  std::string status = "ok";  // "ok", "weak" (some frames weak), "lost" (left out of the ranking)
  bool lost = false;
  std::string message;  // why the track was lost
  TrackAccuracy accuracy;
  StageTimes times;
};

struct RunReport {
  std::vector<SkierRun> skiers;
  EvaluationReport tracked;  // from the tracked velocities and positions
  EvaluationReport truth;    // from the true ones
  std::vector<std::string> check_presets;
  std::vector<std::string> lost;  // skiers whose track was lost: not ranked from tracked data
  std::vector<std::string> weak;  // skiers ranked on a track with weak frames
  // Skiers ranked on a track whose frames it measured to be unlike the calibration's
  // (SkierMotion::frames_not_as_calibrated): their intervals claim no measured coverage.
  std::vector<std::string> frames_unlike_calibration;
  bool agrees = false;            // every checked preset's tracked ranking equals expected_order
  bool matches_truth = false;     // ... and equals the ranking from the truth
  bool hand_fit_refined = false;  // the tracker refined each first pose (the ladder's tracker:)
  bool brightness = false;        // ... and compensated brightness per part
  int shading = 0;                // ... and the shared light's order (0: none)
  double wall_s = 0;
  double figures_s = 0;
};

// Runs the ladder into request.out_dir (whole or nothing). Throws InputError for a bad ladder or
// output folder, RunError when a stage fails for a reason other than a lost track. A skier whose
// track is lost is reported (report.lost, its status), left out of the ranking from tracked data,
// and the others are ranked; the CLI then exits 1.
RunReport RunPipeline(const RunRequest& request, ProgressReporter* progress);

// report.json: docs/contracts.md's shape from the tracked data, with the truth's scores and
// rankings, per-skier tracking accuracy and the time each stage took.
nlohmann::ordered_json RunReportToJson(const RunReport& report);

}  // namespace skiskill
