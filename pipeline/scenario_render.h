// Glue between a scenario and the renderer: its camera, its render options, and the whole render
// of a scenario or a trajectory into docs/contracts.md's frames folder (RunRender, `skiskill
// render`).
#pragma once

#include <string>

#include "body/body_model.h"
#include "body/camera.h"
#include "pipeline/progress.h"
#include "render/renderer.h"
#include "render/sequence.h"
#include "scenarios/generator.h"
#include "scenarios/scenario.h"

namespace skiskill {

// The scenario's camera: docs/contracts.md's default scaled to its image size (focal 1600 x
// width/640 unless focal_px), placed and aimed as it says, at its effective frame rate.
Camera ScenarioCamera(const Scenario& scenario);
RenderOptions ScenarioRenderOptions(const Scenario& scenario, GlBackend backend);

struct RenderRequest {
  std::string scenario_path;    // a scenario file, or
  std::string trajectory_path;  // a trajectory CSV (uniform t from 0)
  std::string out_dir;
  std::string camera_path;  // trajectory mode: camera.json to use (default: docs/contracts.md's)
  std::string body_model_path = DefaultBodyModelPath();
  GlBackend backend = DefaultGlBackend();
  bool ground_truth = true;  // parts/, depth/, flow/
  int overlay_every = 0;     // overlay/ every N frames; 0 none
  // Render only the clip's first N frames (truth and velocity cut to them); 0: every frame.
  int max_frames = 0;
  std::string label;         // for progress lines
  bool force = false;        // --force: write into a folder holding other files (keeping them)
};

struct RenderResult {
  int frames = 0;
  double render_ms = 0;
  double write_ms = 0;
};

// Renders into request.out_dir, whole or not at all: written in a hidden sibling folder and moved
// into place at the end, so a failure leaves no output folder. Scenario mode also writes
// velocity.csv, scenario.resolved.yaml and init.csv (the first pose with the scenario's
// init_error). Throws InputError (exit 2) and RunError (exit 1).
RenderResult RunRender(const RenderRequest& request, ProgressReporter* progress);

// Renders a scenario already loaded and generated (`motion` is Generate(scenario, model)) into an
// existing folder (used by RunRender and the pipeline).
RenderResult RenderScenarioInto(const Scenario& scenario, const GeneratedMotion& motion,
                                const BodyModel& model, GlBackend backend, bool ground_truth,
                                int overlay_every, const std::string& dir, const std::string& label,
                                ProgressReporter* progress);

}  // namespace skiskill
