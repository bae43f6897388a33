#include "pipeline/run.h"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>

#include "common/data_dir.h"
#include "common/error.h"
#include "common/files.h"
#include "common/output_folder.h"
#include "common/parallel.h"
#include "pipeline/ladder.h"
#include "pipeline/scenario_render.h"
#include "pipeline/track.h"
#include "render/sequence.h"
#include "scenarios/generator.h"
#include "tracker/frame_source.h"
#include "tracker/track_sequence.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One skier, read and checked before any work: its scenario (adjusted) and generated motion, or
// its trajectory file's positions.
struct SkierInput {
  LadderSkier skier;
  const BodyModel* model = nullptr;  // its body (the ladder's `body:`, --body or the default)
  std::optional<Scenario> scenario;
  GeneratedMotion motion;     // scenario skiers
  Trajectory truth_position;  // trajectory skiers
};

// What one skier's run leaves for the evaluation.
struct SkierOutcome {
  SkierRun run;
  SkierMotion tracked, truth;
};

SkierOutcome RunSkier(const SkierInput& input, const BodyModel& model, const RunRequest& request,
                      const fs::path& skier_dir, ProgressReporter* progress) {
  const LadderSkier& skier = input.skier;
  SkierOutcome outcome;
  outcome.run.name = skier.name;
  CreateDirectories(skier_dir / "overlay");
  const fs::path frames_dir = skier_dir / "frames_folder";
  CreateDirectories(frames_dir);

  // 1. The true motion and the frames.
  auto start = std::chrono::steady_clock::now();
  Trajectory truth_position, truth_velocity;
  DofVector initial_pose;
  if (input.scenario) {
    RenderScenarioInto(*input.scenario, input.motion, model, request.backend, false, 0,
                       frames_dir.string(), skier.name, progress);
    truth_position = input.motion.position;
    truth_velocity = input.motion.velocity;
    initial_pose = input.motion.initial_pose;
  } else {
    truth_position = input.truth_position;
    Camera camera = DefaultCamera();
    camera.fps = FpsOfUniformTrajectory(truth_position, skier.trajectory_path);
    RenderOptions render_options;
    render_options.backend = request.backend;
    SequenceOptions sequence;
    sequence.ground_truth = false;
    RenderSequence(model, camera, render_options, truth_position, {}, sequence, {}, frames_dir,
                   [&](int done, int total) {
                     if (progress) progress->Update(skier.name, "render", done, total);
                   });
    const SkierMotion differentiated = MotionFromTrajectory(
        truth_position.t_s, truth_position.values, skier.name, skier.trajectory_path);
    truth_velocity.t_s = truth_position.t_s;
    truth_velocity.values = differentiated.velocity;
    initial_pose = truth_position.values.row(0).transpose();
  }
  outcome.run.times.render_s = SecondsSince(start);

  // 2. Track from the pixels: the frames folder, camera.json and the first pose, nothing else.
  start = std::chrono::steady_clock::now();
  TrackerOptions options = request.tracker;
  options.backend = request.backend;
  auto source = OpenFramesFolder(frames_dir.string());
  const int n = source->size();
  const std::vector<int> overlay_frames = {0, n / 3, 2 * n / 3, n - 1};
  // The same stage as `skiskill track`; a lost skier keeps what was tracked (diagnostics.csv marks
  // where it was lost) and the ladder goes on without it.
  const TrackResult result = TrackIntoFolder(
      model, source.get(), initial_pose, options, skier_dir,
      [&](int frame) {
        return std::find(overlay_frames.begin(), overlay_frames.end(), frame) !=
               overlay_frames.end();
      },
      skier.name, progress);
  outcome.run.times.track_s = SecondsSince(start);
  outcome.run.frames = result.position.num_frames();
  outcome.run.frames_total = n;
  for (const FrameSummary& frame : result.frames) {
    outcome.run.frames_weak += frame.status == TrackStatus::kWeak;
  }
  outcome.run.status = result.lost ? "lost" : outcome.run.frames_weak > 0 ? "weak" : "ok";
  if (!result.frames.empty() && result.frames.front().silhouette_se_measured) {
    outcome.run.undetermined_by_silhouette.emplace();
    for (int d : result.frames.front().undetermined_dofs)
      outcome.run.undetermined_by_silhouette->emplace_back(kDofNames[d]);
  }
  outcome.run.lost = result.lost;
  outcome.run.message = result.message;
  outcome.run.reacquired_frames = result.reacquired_frames;
  outcome.run.brightness = SummarizeBrightnessChange(result.frames);
  WriteTrajectoryCsv(skier_dir / "truth.csv", truth_position);
  WriteTrajectoryCsv(skier_dir / "truth_velocity.csv", truth_velocity);
  if (!result.lost) {
    outcome.run.accuracy =
        CompareToTruth(truth_position, truth_velocity, result.position, result.velocity);
    WriteFileAtomically(skier_dir / "accuracy.csv", AccuracyCsv(outcome.run.accuracy));
  }
  if (!request.keep_frames) fs::remove_all(frames_dir);

  outcome.tracked.name = outcome.truth.name = skier.name;
  outcome.tracked.source = (skier_dir / "velocity.csv").string();
  outcome.truth.source = skier.scenario_path.empty() ? skier.trajectory_path : skier.scenario_path;
  outcome.tracked.t_s = result.position.t_s;
  outcome.tracked.velocity = result.velocity.values;
  outcome.tracked.position = result.position.values;
  outcome.tracked.weak_track = outcome.run.status == "weak";
  outcome.tracked.tracker_not_as_calibrated = JoinedOptions(OptionsNotAsCalibrated(options));
  outcome.tracked.frames_not_as_calibrated = FramesNotAsCalibrated(outcome.run.brightness);
  // Draws of the tracking noise in the smoothed velocity: the scores' de-biased values, intervals
  // and order probabilities (evaluator/README.md), reproducible per skier name.
  if (!result.lost && options.smooth) {
    AttachTrackingNoise(result.raw, StandardErrors(result.frames, result.raw.num_frames()),
                        options.smoother, NoiseDrawOptions(), &outcome.tracked);
  }
  outcome.truth.t_s = truth_position.t_s;
  outcome.truth.velocity = truth_velocity.values;
  outcome.truth.position = truth_position.values;
  return outcome;
}

// `names` without those in `removed`, in order.
std::vector<std::string> Without(const std::vector<std::string>& names,
                                 const std::vector<std::string>& removed) {
  std::vector<std::string> kept;
  for (const std::string& name : names) {
    if (std::find(removed.begin(), removed.end(), name) == removed.end()) kept.push_back(name);
  }
  return kept;
}

}  // namespace

RunReport RunPipeline(const RunRequest& request, ProgressReporter* progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::string ladder_path =
      request.ladder_path.empty() ? DefaultLadderPath() : request.ladder_path;
  const Ladder ladder = LoadLadder(ladder_path);
  // Each body model file once (a map keeps references stable), shared by its skiers.
  std::map<std::string, BodyModel> models;
  // Bad input is found before any work: every body model and scenario loads, every scenario stays
  // within its body's joint limits, and the output folder may be written.
  std::vector<SkierInput> inputs;
  std::vector<fs::path> input_paths = {ladder_path};
  for (const LadderSkier& skier : ladder.skiers) {
    SkierInput input;
    input.skier = skier;
    const std::string body_path = SkierBodyPath(skier, request.body_path);
    auto found = models.find(body_path);
    if (found == models.end()) {
      found = models.emplace(body_path, LoadBodyModel(body_path)).first;
      input_paths.push_back(body_path);
    }
    input.model = &found->second;
    const BodyModel& model = *input.model;
    if (!skier.scenario_path.empty()) {
      input.scenario = LoadScenario(skier.scenario_path, request.force);
      if (request.adjust_scenario) {
        // A sweep's factors change the scenario: it is checked again as a whole.
        request.adjust_scenario(&*input.scenario);
        CheckScenario(*input.scenario);
        CheckBudget(*input.scenario, request.force);
      }
      input.motion = Generate(*input.scenario, model);
      input_paths.push_back(skier.scenario_path);
    } else {
      input.truth_position = ReadTrajectoryCsv(skier.trajectory_path, 3);
      input_paths.push_back(skier.trajectory_path);
    }
    inputs.push_back(std::move(input));
  }
  // The tracker as the ladder asks, then as the caller adjusts it.
  RunRequest tracked_as = request;
  if (ladder.refine_hand_fit) tracked_as.tracker.refine_initial_pose = *ladder.refine_hand_fit;
  if (ladder.brightness) tracked_as.tracker.compensate_brightness = *ladder.brightness;
  if (ladder.shading) tracked_as.tracker.SetShadingOrderOrOff(*ladder.shading);
  if (request.adjust_tracker) request.adjust_tracker(&tracked_as.tracker);
  StagedDirectory out(request.out_dir, {"run", input_paths, request.force});
  const int n = static_cast<int>(ladder.skiers.size());
  std::vector<SkierOutcome> outcomes(n);
  ParallelFor(n, request.jobs, [&](int i) {
    outcomes[i] = RunSkier(inputs[i], *inputs[i].model, tracked_as,
                           out.path() / "skiers" / ladder.skiers[i].name, progress);
  });

  RunReport report;
  report.check_presets = ladder.check_presets;
  report.hand_fit_refined = tracked_as.tracker.refine_initial_pose;
  report.brightness = tracked_as.tracker.compensate_brightness;
  report.shading = tracked_as.tracker.ShadingOrderOrOff();
  std::vector<SkierMotion> tracked, truth;
  for (SkierOutcome& outcome : outcomes) {
    if (outcome.run.lost) {
      report.lost.push_back(outcome.run.name);
      if (progress) {
        progress->Message("skier '" + outcome.run.name + "': track lost after " +
                          std::to_string(outcome.run.frames) + " of " +
                          std::to_string(outcome.run.frames_total) +
                          " frames: " + outcome.run.message + "; ranked without it");
      }
    } else {
      if (outcome.run.status == "weak") report.weak.push_back(outcome.run.name);
      if (!outcome.tracked.frames_not_as_calibrated.empty())
        report.frames_unlike_calibration.push_back(outcome.run.name);
      tracked.push_back(std::move(outcome.tracked));
    }
    truth.push_back(std::move(outcome.truth));
    report.skiers.push_back(outcome.run);
  }
  const auto evaluate_start = std::chrono::steady_clock::now();
  const std::vector<std::string> expected_tracked = Without(ladder.expected_order, report.lost);
  if (!tracked.empty()) {
    report.tracked = Evaluate(tracked, EvaluationOptions(), expected_tracked);
  }
  report.truth = Evaluate(truth, EvaluationOptions(), ladder.expected_order);
  const double evaluate_s = SecondsSince(evaluate_start);
  for (SkierRun& run : report.skiers) run.times.evaluate_s = evaluate_s / n;
  // With no expected order there is nothing to disagree with: the run only ranks. A lost skier is
  // left out of both sides of each comparison; the run still fails (exit 1).
  report.agrees = !tracked.empty();
  report.matches_truth = !tracked.empty();
  for (const std::string& preset : ladder.check_presets) {
    if (tracked.empty()) break;
    const std::vector<std::string>& found = *FindRanking(report.tracked, preset);
    report.agrees = report.agrees && (expected_tracked.empty() || found == expected_tracked);
    report.matches_truth =
        report.matches_truth && found == Without(*FindRanking(report.truth, preset), report.lost);
  }
  if (!tracked.empty()) {
    WriteFileAtomically(out.path() / "scores.csv", ReportToCsv(report.tracked));
  }
  WriteFileAtomically(out.path() / "scores_truth.csv", ReportToCsv(report.truth));
  report.wall_s = SecondsSince(start);
  WriteFileAtomically(out.path() / "report.json", RunReportToJson(report).dump(2) + "\n");

  if (request.figures && !tracked.empty()) {
    const auto figures_start = std::chrono::steady_clock::now();
    if (progress) progress->Message("drawing figures and report.html");
    const std::string command = "/usr/bin/python3 '" +
                                (DataDir() / "tools" / "plot_report.py").string() + "' '" +
                                out.path().string() + "'";
    const int status = std::system(command.c_str());
    if (status != 0) {
      if (progress) {
        progress->Message(
            "warning: the figures could not be drawn (tools/plot_report.py needs /usr/bin/python3 "
            "with "
            "matplotlib: apt-get install python3-matplotlib); report.json and scores.csv are "
            "complete");
      }
    }
    report.figures_s = SecondsSince(figures_start);
  }
  report.wall_s = SecondsSince(start);
  WriteFileAtomically(out.path() / "report.json", RunReportToJson(report).dump(2) + "\n");
  out.Commit();
  return report;
}

nlohmann::ordered_json RunReportToJson(const RunReport& report) {
  using Json = nlohmann::ordered_json;
  Json json = ReportToJson(report.tracked);
  json["source"] = "tracked";
  json["check_presets"] = report.check_presets;
  json["agrees_with_expected_order"] = report.agrees;
  json["matches_truth_ranking"] = report.matches_truth;
  // Whether every skier was tracked to the end, and which rankings rest on what.
  json["complete"] = report.lost.empty();
  json["lost"] = report.lost;
  json["rests_on_weak_tracks"] = report.weak;
  json["frames_unlike_calibration"] = report.frames_unlike_calibration;
  json["tracker"] = {{"refine_hand_fit", report.hand_fit_refined},
                     {"brightness", report.brightness},
                     {"shading", report.shading}};
  Json truth = ReportToJson(report.truth);
  json["truth"] = {{"skiers", truth["skiers"]},
                   {"ranking", truth["ranking"]},
                   {"agreement", truth["agreement"]}};
  Json tracking = Json::array();
  for (const SkierRun& run : report.skiers) {
    const TrackAccuracy& a = run.accuracy;
    Json correlation;
    for (std::string_view dof : kSmoothnessMotions) {
      const auto& value = a.velocity_correlation[DofIndexOrDie(dof)];
      correlation[std::string(dof)] = value ? Json(*value) : Json(nullptr);
    }
    tracking.push_back(
        {{"name", run.name},
         {"status", run.status},
         {"message", run.message},
         {"frames", run.frames},
         {"frames_total", run.frames_total},
         {"frames_weak", run.frames_weak},
         {"reacquired_frames", run.reacquired_frames},
         {"undetermined_by_silhouette",
          run.undetermined_by_silhouette ? Json(*run.undetermined_by_silhouette) : Json(nullptr)},
         {"brightness_change", run.brightness.frames_measured > 0
                                   ? Json({{"p90_abs", run.brightness.p90_abs},
                                           {"largest", run.brightness.largest},
                                           {"largest_part", run.brightness.largest_part},
                                           {"largest_frame", run.brightness.largest_frame}})
                                   : Json(nullptr)},
         {"min_velocity_correlation", a.min_evaluated_correlation},
         {"mean_joint_rmse_deg", a.mean_joint_rmse_rad * 180 / M_PI},
         {"max_joint_rmse_deg", a.max_joint_rmse_rad * 180 / M_PI},
         {"pelvis_rmse_m", a.pelvis_rmse_m},
         {"velocity_correlation", correlation},
         {"joints_off_10deg_over_10_frames", JointsOffLong(a)},
         {"seconds",
          {{"render", run.times.render_s},
           {"track", run.times.track_s},
           {"evaluate", run.times.evaluate_s}}}});
    if (run.lost) {  // no accuracy for a track that did not reach the end
      for (const char* key :
           {"min_velocity_correlation", "mean_joint_rmse_deg", "max_joint_rmse_deg",
            "pelvis_rmse_m", "velocity_correlation", "joints_off_10deg_over_10_frames"})
        tracking.back()[key] = nullptr;
    }
  }
  json["tracking"] = tracking;
  json["wall_s"] = report.wall_s;
  json["figures_s"] = report.figures_s;
  return json;
}

}  // namespace skiskill
