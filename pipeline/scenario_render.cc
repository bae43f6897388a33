#include "pipeline/scenario_render.h"

#include <filesystem>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "common/output_folder.h"
#include "scenarios/degrade.h"
#include "scenarios/generator.h"

namespace fs = std::filesystem;

namespace skiskill {

Camera ScenarioCamera(const Scenario& s) {
  Camera camera = DefaultCamera();
  camera.width = s.render.width;
  camera.height = s.render.height;
  camera.fx = camera.fy =
      s.render.focal_px > 0 ? s.render.focal_px : DefaultFocalPx(s.render.width);
  camera.cx = (s.render.width - 1) / 2.0;
  camera.cy = (s.render.height - 1) / 2.0;
  const auto& p = s.render.camera_position_m;
  const auto& a = s.render.camera_look_at_m;
  camera.cam_from_world = CamFromWorldLookAt({p[0], p[1], p[2]}, {a[0], a[1], a[2]});
  camera.fps = s.EffectiveFps();
  return camera;
}

RenderOptions ScenarioRenderOptions(const Scenario& s, GlBackend backend) {
  RenderOptions options;
  options.backend = backend;
  options.lighting = s.render.lighting;
  options.background = s.render.background == "snow" ? Background::kSnow : Background::kUniform;
  options.background_grey = s.render.background_grey;
  options.body_texture.mean_grey = s.render.texture_mean_grey;
  options.body_texture.contrast_grey = s.render.texture_contrast_grey;
  options.body_texture.feature_size_m = s.render.texture_feature_size_m;
  options.body_texture.seed = static_cast<unsigned>(s.render.texture_seed);
  options.body_texture.image_path = s.render.texture_image;
  return options;
}

RenderResult RenderScenarioInto(const Scenario& scenario, const GeneratedMotion& motion,
                                const BodyModel& model, GlBackend backend, bool ground_truth,
                                int overlay_every, const std::string& dir, const std::string& label,
                                ProgressReporter* progress) {
  const MotionModel motion_model(scenario);
  SequenceOptions options;
  options.ground_truth = ground_truth;
  options.overlay_every = overlay_every;
  options.motion_blur_samples = scenario.degrade.motion_blur_samples;
  options.shutter_fraction = scenario.degrade.shutter_fraction;
  const DegradeOptions degrade = scenario.degrade;
  const SequenceSummary summary = RenderSequence(
      model, ScenarioCamera(scenario), ScenarioRenderOptions(scenario, backend), motion.position,
      [&](double t) { return GroundedPosition(motion_model, motion, t); }, options,
      [&](int frame, cv::Mat* grey) { DegradeFrame(degrade, frame, grey); }, dir,
      [&](int done, int total) {
        if (progress) progress->Update(label, "render", done, total);
      });
  WriteTrajectoryCsv(fs::path(dir) / "velocity.csv", motion.velocity);
  WriteFileAtomically(fs::path(dir) / "scenario.resolved.yaml", ScenarioToYaml(scenario));
  Trajectory init;
  init.t_s = {0.0};
  init.values = motion.initial_pose.transpose();
  WriteTrajectoryCsv(fs::path(dir) / "init.csv", init);
  return {summary.frames, summary.render_ms, summary.write_ms};
}

namespace {

// The first n frames of a trajectory (all of it when n is 0 or at least its length).
Trajectory FirstFrames(Trajectory trajectory, int n) {
  if (n <= 0 || n >= trajectory.num_frames()) return trajectory;
  trajectory.t_s.resize(n);
  trajectory.values.conservativeResize(n, Eigen::NoChange);
  return trajectory;
}

}  // namespace

RenderResult RunRender(const RenderRequest& request, ProgressReporter* progress) {
  if (request.max_frames < 0) {
    throw InputError("", "--max-frames", "must be 0 (every frame) or a positive frame count");
  }
  if (request.scenario_path.empty() == request.trajectory_path.empty()) {
    throw InputError("", "arguments", "give a SCENARIO.yaml or --trajectory T.csv (one of them)");
  }
  if (request.out_dir.empty()) throw InputError("", "--out", "an output folder is required");
  const BodyModel model = LoadBodyModel(request.body_model_path);
  if (!request.scenario_path.empty()) {
    const Scenario scenario = LoadScenario(request.scenario_path, request.force);
    // Bad input (a joint limit) fails here, before any folder is made.
    GeneratedMotion motion = Generate(scenario, model);
    motion.position = FirstFrames(motion.position, request.max_frames);
    motion.velocity = FirstFrames(motion.velocity, request.max_frames);
    StagedDirectory out(request.out_dir, {"render",
                                          {request.scenario_path, request.body_model_path,
                                           scenario.render.texture_image},
                                          request.force});
    const RenderResult result = RenderScenarioInto(
        scenario, motion, model, request.backend, request.ground_truth, request.overlay_every,
        out.path().string(), request.label.empty() ? scenario.name : request.label, progress);
    out.Commit();
    return result;
  }
  const Trajectory whole = ReadTrajectoryCsv(request.trajectory_path);
  const Trajectory truth = FirstFrames(whole, request.max_frames);
  const int outside = [&] {
    for (int i = 0; i < truth.num_frames(); ++i) {
      if (FirstDofOutsideLimits(model, truth.values.row(i).transpose()) >= 0) return i;
    }
    return -1;
  }();
  if (outside >= 0) {
    const int dof = FirstDofOutsideLimits(model, truth.values.row(outside).transpose());
    throw InputError(
        request.trajectory_path,
        "line " + std::to_string(outside + 2) + ", column " + std::string(kDofNames[dof]),
        "outside the body model's joint limits");
  }
  Camera camera =
      request.camera_path.empty() ? DefaultCamera() : ReadCameraJson(request.camera_path);
  if (camera.HasDistortion()) {
    throw InputError(request.camera_path, "field distortion",
                     "the renderer draws pinhole frames: a camera with lens distortion cannot be "
                     "rendered (set \"model\": \"pinhole\" and drop \"distortion\")");
  }
  camera.fps = FpsOfUniformTrajectory(whole, request.trajectory_path);
  // The same work budget as a scenario's: frames x pixels (a 10^6-row file would be ~50 GB).
  const double work = static_cast<double>(truth.num_frames()) * camera.width * camera.height;
  if (work > kMaxScenarioWork && !request.force) {
    std::ostringstream what;
    what << truth.num_frames() << " frames of " << camera.width << "x" << camera.height
         << " px = " << work << " pixel samples, past the limit of " << kMaxScenarioWork
         << " (hours of rendering and tens of GB of frames): pass --force to render it anyway";
    throw InputError(request.trajectory_path, "", what.str());
  }
  RenderOptions render_options;
  render_options.backend = request.backend;
  SequenceOptions options;
  options.ground_truth = request.ground_truth;
  options.overlay_every = request.overlay_every;
  StagedDirectory out(request.out_dir,
                      {"render",
                       {request.trajectory_path, request.camera_path, request.body_model_path},
                       request.force});
  const std::string label =
      request.label.empty() ? fs::path(request.trajectory_path).stem().string() : request.label;
  const SequenceSummary summary = RenderSequence(model, camera, render_options, truth, {}, options,
                                                 {}, out.path(), [&](int done, int total) {
                                                   if (progress)
                                                     progress->Update(label, "render", done, total);
                                                 });
  out.Commit();
  return {summary.frames, summary.render_ms, summary.write_ms};
}

}  // namespace skiskill
