#include "tools/commands.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "common/dof.h"
#include "common/error.h"
#include "pipeline/camera.h"
#include "pipeline/evaluate.h"
#include "pipeline/ladder.h"
#include "pipeline/run.h"
#include "pipeline/scenario_render.h"
#include "pipeline/sweep.h"
#include "pipeline/track.h"

namespace skiskill {
namespace {

constexpr const char* kForceHelp =
    "go on despite a refusal that is about size or place, not correctness: run a scenario past the "
    "work budget (scenarios/README.md), or write into an --out folder holding files skiskill did "
    "not write (they are kept; only skiskill's own files are replaced)";

// --smoother-noise's values (tracker/smoother.h).
const std::map<std::string, SmootherNoise> kSmootherNoiseNames = {
    {"fixed", SmootherNoise::kFixed}, {"likelihood", SmootherNoise::kLikelihood}};

constexpr const char* kSmootherNoiseHelp =
    "Kalman process noise per DOF: fixed (--accel-sigma, --accel-sigma-m) or likelihood (estimated "
    "from the track: the innovation likelihood's maximum per DOF; tracker/smoother.h)";

// run's summary lists the neighbours in a ranking whose order is less likely to be right than this.
constexpr double kConfidentOrder = 0.9;

constexpr const char* kRunBodyHelp =
    "body model file for every skier without its own body: in the ladder (default: the installed "
    "body/model/skier.yaml; docs/contracts.md)";

}  // namespace

std::function<int()> DefineRunCommand(CLI::App* app) {
  auto request = std::make_shared<RunRequest>();
  auto backend = std::make_shared<std::string>(std::string(GlBackendName(DefaultGlBackend())));
  auto quiet = std::make_shared<bool>(false);
  auto no_figures = std::make_shared<bool>(false);
  app->add_option("ladder", request->ladder_path,
                  "ladder file (default: the built-in paper ladder)");
  app->add_option("--body", request->body_path, kRunBodyHelp);
  app->add_option("--out", request->out_dir, "output folder")->capture_default_str();
  app->add_option("--jobs", request->jobs, "skiers in parallel (default: the number of cores)")
      ->check(CLI::Range(0, 256));
  app->add_option("--backend", *backend, "GL backend: egl or osmesa")->capture_default_str();
  app->add_flag("--keep-frames", request->keep_frames, "keep each skier's rendered frames");
  app->add_flag("--no-figures", *no_figures, "skip the PNG figures and report.html");
  app->add_flag("--force", request->force, kForceHelp);
  app->add_flag("--quiet", *quiet, "no progress lines");
  return [=] {
    request->backend = ParseGlBackend(*backend);
    request->figures = !*no_figures;
    ProgressReporter progress(*quiet);
    const RunReport report = RunPipeline(*request, &progress);
    std::string summary = "ranking from tracked data (best first):";
    for (const std::string& preset : report.check_presets) {
      const std::vector<std::string>* ranking = FindRanking(report.tracked, preset);
      if (ranking == nullptr) continue;  // every skier lost
      summary += "\n  " + preset + ":";
      for (const std::string& name : *ranking) summary += " " + name;
      if (report.tracked.expected_order.empty()) continue;  // a ladder that only ranks
      summary +=
          *ranking == report.tracked.expected_order ? "  (as expected)" : "  (NOT as expected)";
    }
    if (!report.weak.empty()) {
      std::string names;
      for (const std::string& name : report.weak) names += " " + name;
      summary += "\n  these rankings rest on tracks with weak frames:" + names +
                 " (tracking.frames_weak in report.json)";
    }
    if (!report.frames_unlike_calibration.empty()) {
      std::string names;
      for (const std::string& name : report.frames_unlike_calibration) names += " " + name;
      summary +=
          "\n  these tracks' frames are unlike those the intervals were calibrated on (a "
          "part's brightness moved from frame 0's: shading or exposure), so their "
          "intervals claim no measured coverage:" +
          names + " (tracking.brightness_change in report.json)";
    }
    // Neighbours whose order the tracking noise and model error leave in doubt, and those whose
    // probability is not a calibrated one (a weak track). When every order rests on a weak track,
    // one line says so instead of naming each.
    bool all_weak = true, any_order = false;
    for (const auto& [preset, orders] : report.tracked.order_probability) {
      for (const EvaluationReport::NeighbourOrder& order : orders) {
        all_weak = all_weak && order.rests_on_weak_track;
        any_order = true;
      }
    }
    std::string doubtful;
    for (const auto& [preset, orders] : report.tracked.order_probability) {
      for (const EvaluationReport::NeighbourOrder& order : orders) {
        const bool weak = order.rests_on_weak_track;
        if (order.probability >= kConfidentOrder && (!weak || all_weak)) continue;
        char probability[16];
        std::snprintf(probability, sizeof probability, "%.2f", order.probability);
        doubtful += "\n    " + preset + ": " + order.better + " before " + order.worse + " (" +
                    probability +
                    (weak && !all_weak ? "; on a weak track, where this probability is not "
                                         "calibrated"
                                       : "") +
                    ")";
      }
    }
    if (any_order && all_weak) {
      summary +=
          "\n  every order rests on weak tracks, where its probability is not calibrated: any of "
          "them may be wrong, however likely it is stated (order_probability in report.json)";
    }
    if (!doubtful.empty()) {
      summary +=
          "\n  orders that may be wrong (the probability that each is right, from the "
          "tracking noise and the scores' model error; order_probability in report.json):" +
          doubtful;
    }
    progress.Message(summary + "\nreport: " + request->out_dir + "/report.html, " +
                     request->out_dir + "/report.json (" + std::to_string(report.wall_s) + " s)");
    if (!report.lost.empty()) {
      std::string names;
      for (const std::string& name : report.lost) names += " " + name;
      std::cerr << "skiskill run: failed: the track was lost for" << names
                << "; they are marked lost in report.json and the others ranked without them\n";
      return 1;
    }
    return report.agrees ? 0 : 3;
  };
}

std::function<int()> DefineSweepCommand(CLI::App* app) {
  auto request = std::make_shared<SweepRequest>();
  auto shard = std::make_shared<std::string>("0/1");
  auto quiet = std::make_shared<bool>(false);
  auto no_figures = std::make_shared<bool>(false);
  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto merge_sweep = std::make_shared<std::string>();
  auto merge_out = std::make_shared<std::string>();
  app->add_option("sweep", request->sweep_path, "sweep file (YAML)");
  app->add_option("--body", request->body_path, kRunBodyHelp);
  app->add_option("--out", request->out_dir,
                  "output folder (a finished cell there is not run again)");
  app->add_option("--jobs", request->jobs, "cells in parallel (default: the number of cores)")
      ->check(CLI::Range(0, 256));
  app->add_option("--shard", *shard, "i/N: run every N-th cell from cell i (for a job array)")
      ->capture_default_str();
  app->add_flag("--no-figures", *no_figures, "skip the PNG figures");
  app->add_flag("--force", request->force, kForceHelp);
  app->add_flag("--quiet", *quiet, "no progress lines");
  CLI::App* merge = app->add_subcommand("merge", "join the output folders of a sharded sweep");
  merge->add_option("sweep", *merge_sweep, "sweep file (YAML)")->required();
  merge->add_option("shards", *merge_dirs, "the shards' output folders")->required();
  merge->add_option("--out", *merge_out, "merged output folder")->required();
  merge->add_option("--body", request->body_path, "the --body the shards ran with");
  return [=] {
    ProgressReporter progress(*quiet);
    if (merge->parsed()) {
      MergeSweep(*merge_sweep, *merge_dirs, *merge_out, !*no_figures, request->force, &progress,
                 request->body_path);
      progress.Message("merged " + std::to_string(merge_dirs->size()) + " shards into " +
                       *merge_out);
      return 0;
    }
    if (request->sweep_path.empty() || request->out_dir.empty()) {
      throw InputError(
          "", "arguments",
          "usage: skiskill sweep SWEEP.yaml --out DIR  (or: skiskill sweep merge ...)");
    }
    // i/N, two whole numbers and nothing else ("1x/2" is refused).
    const size_t slash = shard->find('/');
    auto whole_number = [&](const std::string& text, int* value) {
      if (text.empty() || text.size() > 6 ||
          !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
        throw InputError("", "--shard", "expected i/N with 0 <= i < N, found '" + *shard + "'");
      *value = std::stoi(text);
    };
    if (slash == std::string::npos)
      throw InputError("", "--shard", "expected i/N with 0 <= i < N, found '" + *shard + "'");
    whole_number(shard->substr(0, slash), &request->shard_index);
    whole_number(shard->substr(slash + 1), &request->shard_count);
    request->figures = !*no_figures;
    const SweepSummary summary = RunSweep(*request, &progress);
    progress.Message("sweep: " + std::to_string(summary.cells_run) + " cells run, " +
                     std::to_string(summary.cells_skipped) + " already done, " +
                     std::to_string(summary.cells_failed) + " failed, " +
                     std::to_string(summary.cells_with_lost_tracks) + " with a lost track; " +
                     request->out_dir + "/sweep.csv, summary.json (" +
                     std::to_string(summary.wall_s) + " s)");
    if (!summary.failed.empty()) {
      // Not cached: the next run into the same folder computes them again.
      std::cerr << "skiskill sweep: failed: " << summary.failed.size() << " cell(s) could not be "
                << "computed (rerun to retry them):\n";
      for (const FailedCell& cell : summary.failed)
        std::cerr << "  " << cell.id << ": " << cell.message << "\n";
      return 1;
    }
    return 0;
  };
}

std::function<int()> DefineRenderCommand(CLI::App* app) {
  auto request = std::make_shared<RenderRequest>();
  auto backend = std::make_shared<std::string>(std::string(GlBackendName(DefaultGlBackend())));
  auto no_truth = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  app->add_option("scenario", request->scenario_path, "scenario file (YAML)");
  app->add_option("--trajectory", request->trajectory_path,
                  "trajectory CSV to render instead of a scenario");
  app->add_option("--out", request->out_dir, "output frames folder")->required();
  app->add_option("--camera", request->camera_path,
                  "camera.json for --trajectory (default: docs/contracts.md's camera)");
  app->add_option("--body", request->body_model_path, "body model file")->capture_default_str();
  app->add_option("--backend", *backend, "GL backend: egl or osmesa")->capture_default_str();
  app->add_option("--overlay-every", request->overlay_every,
                  "write overlay/ (model outline) every N frames")
      ->check(CLI::Range(0, 1000000));
  app->add_option("--max-frames", request->max_frames,
                  "render only the clip's first N frames, truth.csv and velocity.csv cut to them "
                  "(a preview; 0: every frame)")
      ->check(CLI::Range(0, 100000000))
      ->capture_default_str();
  app->add_flag("--no-ground-truth", *no_truth, "skip parts/, depth/ and flow/");
  app->add_flag("--force", request->force, kForceHelp);
  app->add_flag("--quiet", *quiet, "no progress lines");
  return [=] {
    request->backend = ParseGlBackend(*backend);
    request->ground_truth = !*no_truth;
    ProgressReporter progress(*quiet);
    const RenderResult result = RunRender(*request, &progress);
    progress.Message(
        "rendered " + std::to_string(result.frames) + " frames into " + request->out_dir + " (" +
        std::to_string(result.render_ms / std::max(1, result.frames)) + " ms/frame rendering)");
    return 0;
  };
}

std::function<int()> DefineTrackCommand(CLI::App* app) {
  auto request = std::make_shared<TrackRequest>();
  auto backend = std::make_shared<std::string>(std::string(GlBackendName(DefaultGlBackend())));
  auto quiet = std::make_shared<bool>(false);
  auto no_smooth = std::make_shared<bool>(false);
  TrackerOptions& o = request->options;
  app->add_option("input", request->input, "frames folder (docs/contracts.md) or video file")
      ->required();
  app->add_option("--out", request->out_dir, "output folder")->required();
  CLI::Option* init =
      app->add_option("--init", request->init_path,
                      "first pose: a trajectory CSV with one row (default: truth.csv's first row)");
  app->add_option("--init-perturb", request->init_perturb_rad,
                  "without --init: every angle of truth's first row off by this, rad")
      ->excludes(init);
  app->add_option("--camera", request->camera_path, "camera.json for a video file");
  app->add_option("--first-frame", request->first_frame,
                  "track from this frame of the clip (--init is the pose there); outputs number "
                  "frames from it")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--frame-count", request->frame_count,
                  "track this many frames (-1: to the end)")
      ->capture_default_str();
  app->add_option("--background", o.foreground.background_image,
                  "the scene without the skier (8-bit grey, the frames' size) instead of one "
                  "learnt from the clip");
  app->add_option("--body", request->body_model_path, "body model file")->capture_default_str();
  app->add_option("--shadow-ratio", o.foreground.shadow_ratio, kShadowRatioHelp)
      ->capture_default_str();
  app->add_option("--backend", *backend, "GL backend: egl or osmesa")->capture_default_str();
  app->add_option("--overlay-every", request->overlay_every, "write overlay/ every N frames")
      ->check(CLI::Range(0, 1000000));
  app->add_option("--levels", o.pyramid_levels, "pyramid levels")->capture_default_str();
  app->add_option("--iterations", o.iterations_per_level,
                  "Gauss-Newton iterations per coarse level")
      ->capture_default_str();
  app->add_option("--fine-iterations", o.fine_iterations,
                  "Gauss-Newton iterations at the two finest levels")
      ->capture_default_str();
  app->add_option("--step", o.sample_step_px, "surface point grid step, pixels")
      ->capture_default_str();
  app->add_option("--anchor-weight", o.anchor_weight, "weight of the first-frame appearance")
      ->capture_default_str();
  app->add_option("--edge-margin", o.edge_margin_px,
                  "drop points this close to a silhouette, pixels")
      ->capture_default_str();
  app->add_option("--huber", o.huber_k, "Huber threshold in robust scales")->capture_default_str();
  app->add_option("--smoothing", o.smoother.strength,
                  "Kalman smoothing strength (measurement variance x this)")
      ->capture_default_str();
  app->add_option("--accel-sigma", o.smoother.accel_sigma_rad,
                  "Kalman process noise on rotations, rad/s^2/sqrt(Hz)")
      ->capture_default_str();
  app->add_option("--accel-sigma-m", o.smoother.accel_sigma_m,
                  "Kalman process noise on translations, m/s^2/sqrt(Hz)")
      ->capture_default_str();
  app->add_option("--smoother-noise", o.smoother.noise,
                  std::string(kSmootherNoiseHelp) +
                      ". Give evaluate --track the same, or it warns that its intervals do not "
                      "apply")
      ->transform(CLI::CheckedTransformer(kSmootherNoiseNames));
  app->add_flag("--smoother-estimate-scale", o.smoother.estimate_measurement_scale,
                "with --smoother-noise likelihood: estimate a scale on the measurement variance "
                "per DOF too");
  app->add_option("--prior", o.prior_accel_rad, "constant-velocity prior on rotations, rad/s^2")
      ->capture_default_str();
  app->add_option("--prior-m", o.prior_accel_m, "constant-velocity prior on translations, m/s^2")
      ->capture_default_str();
  app->add_flag("--no-smooth", *no_smooth,
                "no Kalman / RTS smoothing: central differences of the raw track");
  app->add_option("--region-weight", o.region_weight,
                  "weight of the silhouette (region) term beside the brightness rows (0: the "
                  "silhouette only judges; docs/tracker.md)")
      ->capture_default_str();
  auto no_foreground = std::make_shared<bool>(false);
  app->add_flag("--no-foreground", *no_foreground,
                "no background model: no silhouette check and no region term");
  app->add_flag("--brightness", o.compensate_brightness,
                "a gain and offset per part against the first frame's appearance, for shading "
                "(off: brightness constancy exactly, as the paper; docs/tracker.md)");
  auto shading = std::make_shared<int>(0);
  app->add_option("--shading", *shading,
                  "one distant light shared by every part, fitted with the pose from the "
                  "surface's normals: spherical harmonics of order 1 or 2 (0: off; "
                  "docs/tracker.md)")
      ->check(CLI::IsMember({0, 1, 2}))
      ->capture_default_str();
  app->add_flag("--refine-hand-fit", o.refine_initial_pose,
                "refine the first pose against frame 0's silhouette before tracking (off: it "
                "moves a perfect fit; docs/tracker.md)");
  app->add_option("--max-reacquisitions", o.max_reacquisitions,
                  "a track lost by its silhouette or residual is refined against that frame's "
                  "silhouette and goes on when it agrees again (the frame is weak), at most this "
                  "many times (0: stop at the first loss; docs/tracker.md)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  auto fix_dofs = std::make_shared<std::vector<std::string>>();
  app->add_option("--fix-dofs", *fix_dofs,
                  "DOF names held at the first pose's value throughout (comma-separated; for what "
                  "the clip cannot show, e.g. arms inside a coat; docs/tracker.md)")
      ->delimiter(',');
  app->add_flag("--limb-search", o.search_limbs_each_frame,
                "after each frame's solve, search a limb left off the silhouette on a grid, as the "
                "hand-fit refinement does (off; docs/tracker.md)");
  app->add_flag("--occlusion-recheck", o.recheck_occlusion,
                "drop the points that a frame's solved pose hides behind another part and solve "
                "the frame again (off: one solve a frame; docs/tracker.md)");
  app->add_flag("--force", request->force, kForceHelp);
  app->add_flag("--quiet", *quiet, "no progress lines");
  return [=] {
    for (const std::string& name : *fix_dofs) {
      const std::optional<int> dof = DofIndex(name);
      if (!dof) throw InputError("", "--fix-dofs", "unknown DOF '" + name + "'");
      request->options.fixed_dofs[*dof] = true;
    }
    request->options.backend = ParseGlBackend(*backend);
    request->options.smooth = !*no_smooth;
    request->options.use_foreground = !*no_foreground;
    request->options.SetShadingOrderOrOff(*shading);
    ProgressReporter progress(*quiet);
    const std::string poor_camera = PoorCalibrationWarning(request->input, request->camera_path);
    if (!poor_camera.empty()) std::cerr << "skiskill track: warning: " << poor_camera << "\n";
    const TrackResult result = RunTrack(*request, &progress);
    if (result.lost) {
      std::cerr << "skiskill track: failed: " << result.message << " (frames so far written to "
                << request->out_dir << ", marked in diagnostics.csv)\n";
      return 1;
    }
    progress.Message(
        "tracked " + std::to_string(result.frames.size()) + " frames into " + request->out_dir +
        " (" + std::to_string(result.track_ms / std::max<size_t>(1, result.frames.size() - 1)) +
        " ms/frame)");
    if (!result.reacquired_frames.empty()) {
      std::string frames;
      for (int frame : result.reacquired_frames) frames += " " + std::to_string(frame);
      progress.Message("lost and re-acquired against the silhouette at frame(s)" + frames +
                       " (weak; diagnostics.csv says what moved): the frames before each were "
                       "off the skier");
    }
    if (!result.frames.empty() && !result.frames.front().undetermined_dofs.empty()) {
      progress.Message(
          "not determined by frame 0's silhouette (± its standard error), so no check can see an "
          "error of the first pose in them (diagnostics.csv, frame 0):" +
          UndeterminedDofsText(result.frames.front()));
    }
    if (!result.frames.empty() && result.frames.front().texture_plain) {
      char texture[32];
      std::snprintf(texture, sizeof texture, "%.1f", result.frames.front().texture_std_grey);
      progress.Message("the suit is too plain (its texture " + std::string(texture) +
                       " grey SD at frame 0): what the silhouette does not determine may drift "
                       "with every frame ok, so frame 0 is weak (docs/tracker.md)");
    }
    return 0;
  };
}

std::function<int()> DefineEvaluateCommand(CLI::App* app) {
  auto request = std::make_shared<EvaluateRequest>();
  auto csv = std::make_shared<bool>(false);
  auto preset = std::make_shared<std::string>();
  auto velocities = std::make_shared<std::vector<std::string>>();
  auto trajectories = std::make_shared<std::vector<std::string>>();
  auto names = std::make_shared<std::vector<std::string>>();
  CLI::Option* velocity =
      app->add_option("--velocity", *velocities, "a skier's velocity CSV (repeatable)");
  CLI::Option* trajectory =
      app->add_option("--trajectory", *trajectories, "a skier's trajectory CSV (repeatable)");
  auto tracks = std::make_shared<std::vector<std::string>>();
  CLI::Option* track = app->add_option(
      "--track", *tracks,
      "a track folder: its velocity.csv, with intervals from its tracking noise (repeatable)");
  CLI::Option* name =
      app->add_option("--name", *names, "the name of the skier given just before (repeatable)");
  app->add_option("--ladder", request->ladder_path,
                  "a ladder: its skiers' true motion and expected order");
  app->add_option("--expected-order", request->expected_order, "skier names, best first");
  app->add_option("--weights", request->weights_path, "custom eq. 12 weights (YAML: alpha, beta)");
  app->add_option("--period", request->options.period_s,
                  "slalom period in seconds (default: found in the data)");
  app->add_option("--noise-gate", request->options.uncertainty.noise_gate,
                  "de-biased eq. 11 (--track): a harmonic above the 3rd counts only when its power "
                  "exceeds this x the noise's (>= 1; evaluator/README.md)");
  app->add_option("--noise-band", request->options.uncertainty.noise_band_half_width,
                  "de-biased eq. 11 (--track): a harmonic counts only when the harmonics within "
                  "this many of it exceed their noise power by --noise-band-z standard deviations "
                  "(-1: no such test; evaluator/README.md)");
  app->add_option("--noise-band-z", request->options.uncertainty.noise_band_z,
                  "de-biased eq. 11 (--track): the standard deviations of --noise-band's test");
  app->add_option("--pool-periods", request->options.uncertainty.pool_min_periods,
                  "de-biased eq. 11 (--track): a clip of at least this many periods decides each "
                  "harmonic once, by --noise-band's test on the periods' pooled power (default 0: "
                  "each period on its own; 2 is the pooling whose coverage was measured: better "
                  "on clean frames, worse under shading; evaluator/README.md)");
  app->add_option("--min-velocity-gain", request->options.uncertainty.min_velocity_gain,
                  "de-biased eq. 11 (--track): the smoother's attenuation is undone down to this "
                  "gain, in (0, 1] (1: not undone; evaluator/README.md)");
  app->add_option("--noise-se-scale", request->noise.se_scale,
                  "--track: the tracking noise's frame-to-frame change / (sqrt 2 x the solve's "
                  "standard error) (tracker/smoother.h)");
  app->add_option("--noise-correlation", request->noise.error_correlation,
                  "--track: phi, the tracking noise's AR(1) coefficient per frame, fitted to its "
                  "frame-to-frame changes, in [0, 1) (0: white; tracker/smoother.h)");
  app->add_option("--smoother-noise", request->smoother.noise,
                  std::string("--track: the smoother the track was made with, for its noise "
                              "draws. ") +
                      kSmootherNoiseHelp)
      ->transform(CLI::CheckedTransformer(kSmootherNoiseNames));
  app->add_flag("--smoother-estimate-scale", request->smoother.estimate_measurement_scale,
                "--track, with --smoother-noise likelihood: the scale on the measurement variance "
                "was estimated too");
  app->add_option("--accel-sigma", request->smoother.accel_sigma_rad,
                  "--track: the Kalman process noise on rotations the track was made with "
                  "(with --smoother-noise likelihood, the centre of its search), rad/s^2/sqrt(Hz)")
      ->capture_default_str();
  app->add_option("--accel-sigma-m", request->smoother.accel_sigma_m,
                  "--track: the same on translations, m/s^2/sqrt(Hz)")
      ->capture_default_str();
  app->add_flag("--resmooth", request->resmooth,
                "--track: score track_raw.csv smoothed again with --smoother-noise instead of "
                "velocity.csv (to compare smoothers on one track)");
  app->add_option(
      "--preset", *preset,
      "print only this preset's ranking to stderr (similarity, smoothness, combined, ...)");
  app->add_flag("--csv", *csv, "a CSV table instead of JSON");
  return [=] {
    // Inputs in command-line order; each --name names the input just before it.
    size_t next_velocity = 0, next_trajectory = 0, next_track = 0, next_name = 0;
    for (const CLI::Option* option : app->parse_order()) {
      if (option == velocity) {
        request->inputs.push_back({(*velocities)[next_velocity++], false, ""});
      } else if (option == trajectory) {
        request->inputs.push_back({(*trajectories)[next_trajectory++], true, ""});
      } else if (option == track) {
        request->inputs.push_back({(*tracks)[next_track++], false, "", true});
      } else if (option == name) {
        if (request->inputs.empty() || !request->inputs.back().name.empty()) {
          throw InputError("", "--name",
                           "each --name must follow its own --velocity, --trajectory or --track");
        }
        request->inputs.back().name = (*names)[next_name++];
      }
    }
    const EvaluationReport report = RunEvaluate(*request);
    if (!preset->empty()) {
      const std::vector<std::string>* ranking = FindRanking(report, *preset);
      if (ranking == nullptr) throw InputError("", "--preset", "unknown preset '" + *preset + "'");
      std::string line = *preset + ":";
      for (const std::string& skier : *ranking) line += " " + skier;
      std::cerr << line << "\n";
    }
    std::cout << (*csv ? ReportToCsv(report) : ReportToJson(report).dump(2) + "\n");
    return 0;
  };
}

}  // namespace skiskill
