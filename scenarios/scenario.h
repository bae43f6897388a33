// A scenario describes one synthetic skier: the slalom, every DOF's motion, the skill knobs that
// make the skier good or bad on purpose, how the frames are rendered and degraded, and how wrong
// the first pose handed to the tracker is. scenarios/README.md lists every key with its unit,
// default and range.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "body/camera.h"
#include "common/dof.h"

namespace skiskill {

// A term A·sin(order·θ + phase) of a DOF's motion, θ the slalom phase (2π per left + right turn).
struct Harmonic {
  int order = 1;         // multiple of the turn frequency, 1..20
  double amplitude = 0;  // rad (m for trunk translations); relative where a knob says so
  double phase_rad = 0;
};

struct DofMotion {
  double mean = 0;                  // rad or m
  std::vector<Harmonic> harmonics;  // each relative to the slalom phase
};

struct SlalomOptions {
  double period_s = 1.6;      // one left + right turn, seconds
  double speed_mps = 3.0;     // downhill (+x, toward the camera) speed, m/s
  double amplitude_m = 0.45;  // lateral amplitude of the pelvis (trunk.ty), m
  double start_x_m = -5.0;    // trunk.tx at t = 0, m
};

// Band-limited noise: a sum of sinusoids with frequencies spread over [low_hz, high_hz] and random
// phases, scaled to the given RMS. Smooth, so its velocity is exact.
struct BandNoise {
  double rms_rad = 0;  // on rotations
  double rms_m = 0;    // on translations
  double low_hz = 3;
  double high_hz = 8;
};

struct AsymmetryOptions {
  double phase_lag_rad = 0;       // the left leg lags the right by this much slalom phase
  double amplitude_mismatch = 0;  // left amplitudes x (1 + this)
  Harmonic right_only{3, 0, 0};   // a component in the right leg only (amplitude in rad)
};

struct HesitationOptions {
  double depth = 0;         // 0 none .. 1 a full stop, at every turn change
  double duration_s = 0.2;  // of each hesitation
};

struct JerkinessOptions {
  std::vector<Harmonic> extra_harmonics;  // amplitude relative to each motion's own amplitude
  BandNoise tremor;                       // on the 11 evaluated motions
  HesitationOptions hesitation;
  BandNoise jitter{0, 0, 0, 0};  // high-band noise, [0.25, 0.45] x fps (band fields unused)
};

struct TrunkStabilityOptions {
  double wobble_rms_rad = 0;  // trunk rx, ry, rz noise in [0.5, 2.5] Hz, rad RMS
  double sway_rms_m = 0;      // trunk ty noise in [0.3, 1.5] Hz, m RMS
};

struct StanceOptions {
  double extra_width_m = 0;    // feet this much further apart than at zero pose, m
  double variation_rms_m = 0;  // slow variation of that distance in [0.3, 1.5] Hz, m RMS
};

struct RenderSettings {
  int width = kDefaultImageWidth, height = kDefaultImageHeight;  // pixels (body/camera.h)
  double focal_px = 0;  // 0: DefaultFocalPx(width), 1600 x width / 640
  std::vector<double> camera_position_m = {kDefaultCameraCentreInWorld.begin(),
                                           kDefaultCameraCentreInWorld.end()};
  std::vector<double> camera_look_at_m = {kDefaultCameraTargetInWorld.begin(),
                                          kDefaultCameraTargetInWorld.end()};
  double texture_mean_grey = 128;
  double texture_contrast_grey = 40;
  double texture_feature_size_m = 0.03;
  int texture_seed = 1;
  std::string texture_image;  // relative to the scenario file; empty: noise
  bool lighting = false;
  std::string background = "snow";  // snow | uniform
  double background_grey = 90;
};

struct DegradeOptions {
  double noise_sigma_grey = 0;  // Gaussian read noise, grey levels
  double poisson_gain = 0;      // electrons per grey level (shot noise var = grey / gain); 0 off
  double blur_sigma_px = 0;     // Gaussian optical blur, pixels
  int motion_blur_samples = 1;  // temporal supersampling per frame; 1 off
  double shutter_fraction = 0.5;
  int frame_step = 1;    // keep every n-th frame: frame-rate reduction
  int jpeg_quality = 0;  // 1..100 to pass frames through JPEG; 0 off
  int seed = 7;
};

struct InitErrorOptions {
  double sigma_rad = 0;  // Gaussian error on every joint angle and trunk rotation
  double sigma_m = 0;    // on the trunk translations
  int seed = 11;
  std::array<double, kNumDofs> offsets{};  // added on top, per DOF
};

struct Scenario {
  std::string name;
  std::string path;  // the file it was read from ("" when built in code)
  double duration_s = 3.0;
  double fps = 30;
  int seed = 1;
  SlalomOptions slalom;
  std::array<DofMotion, kNumDofs> dofs;  // trunk.tx / trunk.ty add to the slalom's own motion
  AsymmetryOptions asymmetry;
  JerkinessOptions jerkiness;
  TrunkStabilityOptions trunk;
  StanceOptions stance;
  std::string arms = "quiet";  // quiet | moving
  RenderSettings render;
  DegradeOptions degrade;
  InitErrorOptions init_error;

  // Frames after frame_step: floor(duration_s x fps / frame_step) + 1 (INT_MAX for a frame_step
  // below 1, which CheckScenario refuses).
  int NumFrames() const;
  double EffectiveFps() const { return fps / degrade.frame_step; }
  // The rendering work, in pixel samples: NumFrames() x width x height x motion_blur_samples.
  // Rendering and tracking time grow with it (CheckBudget).
  double EstimatedWork() const;
};

// The default skier every scenario starts from (a parallel, smooth, symmetric slalom).
Scenario DefaultScenario();

// Scenarios whose EstimatedWork() exceeds this are refused unless forced: 1e11 pixel samples is
// about 300 000 frames of 640x480 (tens of minutes to hours of rendering and tracking on the CPU);
// 600 s x 1000 fps x 8192^2 (4e13, about 70 h) is far past it.
inline constexpr double kMaxScenarioWork = 1e11;
// The camera must be at least this far from the point it looks at.
inline constexpr double kMinCameraDistanceM = 0.01;
// ... and its view direction off the vertical by at least this much (horizontal / total length,
// about 0.06 degrees): the image's roll is defined by the vertical.
inline constexpr double kMinViewTiltFromVertical = 1e-3;

// Reads a scenario file over DefaultScenario(). Strict: an unknown key, a wrong type or an
// out-of-range value throws InputError naming the file, the line and what is allowed; then
// CheckScenario and CheckBudget(force_budget) run on the result.
Scenario LoadScenario(const std::string& path, bool force_budget = false);

// What ranges on single keys cannot catch, for a scenario read from a file or changed in code (a
// sweep cell): a frame_step, fps or duration out of range, fewer than 2 frames, a camera looking
// at its own position or straight up or down, tremor at or above the Nyquist frequency of the
// frames (fps / frame_step / 2; only when the tremor has a non-zero rms). Throws InputError naming
// scenario.path and `where(field)` (field dotted, e.g. "jerkiness.tremor.high_hz"); without
// `where`, "field <field>".
void CheckScenario(const Scenario& scenario,
                   const std::function<std::string(const std::string& field)>& where = {});

// Throws InputError (naming scenario.path and the work, the limit and --force) when
// scenario.EstimatedWork() > kMaxScenarioWork and `force` is false.
void CheckBudget(const Scenario& scenario, bool force);

// Every field, defaults filled in (scenario.resolved.yaml); LoadScenario reads it back to the same
// scenario.
std::string ScenarioToYaml(const Scenario& scenario);

}  // namespace skiskill
