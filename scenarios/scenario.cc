#include "scenarios/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <sstream>

#include "body/camera.h"
#include "common/error.h"
#include "common/files.h"
#include "common/world.h"
#include "common/yaml_reader.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

void SetDof(Scenario* scenario, const char* name, double mean,
            std::vector<Harmonic> harmonics = {}) {
  scenario->dofs[DofIndexOrDie(name)] = DofMotion{mean, std::move(harmonics)};
}

Harmonic ReadHarmonic(const YamlMap& map, Harmonic fallback, double max_amplitude) {
  map.AllowOnly({"order", "amplitude", "phase_rad"});
  Harmonic h;
  h.order = map.Integer("order", fallback.order, 1, 20);
  h.amplitude = map.Number("amplitude", fallback.amplitude, -max_amplitude, max_amplitude);
  h.phase_rad = map.Number("phase_rad", fallback.phase_rad, -10, 10);
  return h;
}

std::vector<Harmonic> ReadHarmonics(const YamlMap& map, const char* key,
                                    std::vector<Harmonic> fallback, double max_amplitude) {
  if (!map.Has(key)) return fallback;
  std::vector<Harmonic> harmonics;
  for (const YamlMap& item : map.MapList(key))
    harmonics.push_back(ReadHarmonic(item, Harmonic{}, max_amplitude));
  return harmonics;
}

BandNoise ReadBandNoise(const YamlMap& map, BandNoise fallback, bool with_band) {
  if (with_band) {
    map.AllowOnly({"rms_rad", "rms_m", "low_hz", "high_hz"});
  } else {
    map.AllowOnly({"rms_rad", "rms_m"});
  }
  BandNoise noise = fallback;
  noise.rms_rad = map.Number("rms_rad", fallback.rms_rad, 0, 0.5);
  noise.rms_m = map.Number("rms_m", fallback.rms_m, 0, 0.5);
  if (with_band) {
    noise.low_hz = map.Number("low_hz", fallback.low_hz, 0.05, 100);
    noise.high_hz = map.Number("high_hz", fallback.high_hz, 0.05, 100);
    if (noise.high_hz < noise.low_hz) {
      throw InputError(map.path(), map.Where("high_hz"), "high_hz must be at least low_hz");
    }
  }
  return noise;
}

// The shortest text that reads back to exactly `value` (std::to_chars), e.g. 2.9 rather than
// 2.8999999999999999. The emitter writes it as a plain scalar, which YAML reads as a number.
std::string Num(double value) {
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general);
  return std::string(buffer, result.ptr);
}

YAML::Node HarmonicNode(const Harmonic& h) {
  YAML::Node node;
  node["order"] = h.order;
  node["amplitude"] = Num(h.amplitude);
  node["phase_rad"] = Num(h.phase_rad);
  return node;
}

YAML::Node HarmonicsNode(const std::vector<Harmonic>& harmonics) {
  YAML::Node node(YAML::NodeType::Sequence);
  for (const Harmonic& h : harmonics) node.push_back(HarmonicNode(h));
  return node;
}

YAML::Node NoiseNode(const BandNoise& noise, bool with_band) {
  YAML::Node node;
  node["rms_rad"] = Num(noise.rms_rad);
  node["rms_m"] = Num(noise.rms_m);
  if (with_band) {
    node["low_hz"] = Num(noise.low_hz);
    node["high_hz"] = Num(noise.high_hz);
  }
  return node;
}

YAML::Node Vector(const std::vector<double>& values) {
  YAML::Node node(YAML::NodeType::Sequence);
  for (double v : values) node.push_back(Num(v));
  node.SetStyle(YAML::EmitterStyle::Flow);
  return node;
}

// Where() of a dotted field: "render.camera_look_at_m" is render's camera_look_at_m. (Recursion,
// not assignment: assigning a YAML::Node rebinds the node it refers to, inside the tree.)
std::string WhereDotted(const YamlMap& map, const std::string& field) {
  const size_t dot = field.find('.');
  if (dot == std::string::npos) return map.Where(field.c_str());
  return WhereDotted(map.Map(field.substr(0, dot).c_str()), field.substr(dot + 1));
}

}  // namespace

int Scenario::NumFrames() const {
  // Guarded so that a scenario changed in code (a sweep) cannot overflow: CheckScenario refuses
  // what this clamps.
  if (degrade.frame_step < 1) return INT_MAX;
  const double frames = std::floor(duration_s * EffectiveFps() + 1e-9) + 1;
  if (!(frames >= 0)) return 0;
  return frames < static_cast<double>(INT_MAX) ? static_cast<int>(frames) : INT_MAX;
}

Scenario DefaultScenario() {
  Scenario s;
  s.name = "default";
  // Flexion runs at twice the turn frequency, deepest at the turn changes (theta = 0, pi).
  const double flex_phase = std::numbers::pi / 2;
  SetDof(&s, "trunk.tx", 0);
  SetDof(&s, "trunk.ty", 0);
  SetDof(&s, "trunk.tz", 0.78, {{2, 0.025, flex_phase + std::numbers::pi}});
  SetDof(&s, "trunk.rx", 0, {{1, 0.08, 0}});
  SetDof(&s, "trunk.ry", 0.25, {{2, 0.04, flex_phase}});
  SetDof(&s, "trunk.rz", 0, {{1, 0.12, std::numbers::pi / 2}});
  SetDof(&s, "r_upper_arm.rx", -0.35);
  SetDof(&s, "r_upper_arm.ry", -0.35);
  SetDof(&s, "r_lower_arm.rx", 0);
  SetDof(&s, "r_lower_arm.ry", -0.7);
  SetDof(&s, "l_upper_arm.rx", 0.35);
  SetDof(&s, "l_upper_arm.ry", -0.35);
  SetDof(&s, "l_lower_arm.rx", 0);
  SetDof(&s, "l_lower_arm.ry", -0.7);
  for (const char* side : {"r", "l"}) {
    const std::string p = side;
    SetDof(&s, (p + "_upper_leg.rx").c_str(), 0, {{1, 0.25, std::numbers::pi}});  // edging
    SetDof(&s, (p + "_upper_leg.ry").c_str(), -0.55,
           {{2, 0.10, flex_phase + std::numbers::pi}});                               // hip flexion
    SetDof(&s, (p + "_upper_leg.rz").c_str(), 0, {{1, 0.15, std::numbers::pi / 2}});  // hip twist
    SetDof(&s, (p + "_lower_leg.ry").c_str(), 0.75, {{2, 0.15, flex_phase}});  // knee flexion
  }
  return s;
}

Scenario LoadScenario(const std::string& path, bool force_budget) {
  const YamlMap root(LoadYamlFile(path), path, "");
  root.AllowOnly({"name", "duration_s", "fps", "seed", "slalom", "dofs", "asymmetry", "jerkiness",
                  "trunk", "stance", "arms", "render", "degrade", "init_error"});
  Scenario s = DefaultScenario();
  s.path = path;
  s.name = root.String("name", fs::path(path).stem().string());
  s.duration_s = root.Number("duration_s", s.duration_s, 0.1, 600);
  s.fps = root.Number("fps", s.fps, 1, 1000);
  s.seed = root.Integer("seed", s.seed, 0, 1 << 30);

  const YamlMap slalom = root.Map("slalom");
  slalom.AllowOnly({"period_s", "speed_mps", "amplitude_m", "start_x_m"});
  s.slalom.period_s = slalom.Number("period_s", s.slalom.period_s, 0.2, 20);
  s.slalom.speed_mps = slalom.Number("speed_mps", s.slalom.speed_mps, -20, 20);
  s.slalom.amplitude_m = slalom.Number("amplitude_m", s.slalom.amplitude_m, 0, 5);
  s.slalom.start_x_m = slalom.Number("start_x_m", s.slalom.start_x_m, kSlopeFarX_m, kSlopeNearX_m);

  const YamlMap dofs = root.Map("dofs");
  for (const std::string& name : dofs.Keys()) {
    const std::optional<int> dof = DofIndex(name);
    if (!dof)
      throw InputError(path, dofs.Where(name.c_str()),
                       "unknown DOF '" + name + "' (docs/contracts.md's 22 names)");
    const YamlMap motion = dofs.Map(name.c_str());
    motion.AllowOnly({"mean", "harmonics"});
    const double range = IsTranslationDof(*dof) ? 200.0 : 3.2;
    s.dofs[*dof].mean = motion.Number("mean", s.dofs[*dof].mean, -range, range);
    s.dofs[*dof].harmonics = ReadHarmonics(motion, "harmonics", s.dofs[*dof].harmonics,
                                           IsTranslationDof(*dof) ? 5 : 3.2);
  }

  const YamlMap asymmetry = root.Map("asymmetry");
  asymmetry.AllowOnly({"phase_lag_rad", "amplitude_mismatch", "right_only"});
  s.asymmetry.phase_lag_rad =
      asymmetry.Number("phase_lag_rad", s.asymmetry.phase_lag_rad, -3.2, 3.2);
  s.asymmetry.amplitude_mismatch =
      asymmetry.Number("amplitude_mismatch", s.asymmetry.amplitude_mismatch, -0.9, 2);
  if (asymmetry.Has("right_only"))
    s.asymmetry.right_only = ReadHarmonic(asymmetry.Map("right_only"), s.asymmetry.right_only, 1.0);

  const YamlMap jerk = root.Map("jerkiness");
  jerk.AllowOnly({"extra_harmonics", "tremor", "hesitation", "jitter"});
  s.jerkiness.extra_harmonics =
      ReadHarmonics(jerk, "extra_harmonics", s.jerkiness.extra_harmonics, 1.0);
  s.jerkiness.tremor = ReadBandNoise(jerk.Map("tremor"), s.jerkiness.tremor, true);
  s.jerkiness.jitter = ReadBandNoise(jerk.Map("jitter"), s.jerkiness.jitter, false);
  const YamlMap hesitation = jerk.Map("hesitation");
  hesitation.AllowOnly({"depth", "duration_s"});
  s.jerkiness.hesitation.depth = hesitation.Number("depth", s.jerkiness.hesitation.depth, 0, 1);
  s.jerkiness.hesitation.duration_s =
      hesitation.Number("duration_s", s.jerkiness.hesitation.duration_s, 0.02, 2);
  if (s.jerkiness.hesitation.duration_s > 0.45 * s.slalom.period_s) {
    throw InputError(path, hesitation.Where("duration_s"),
                     "a hesitation must be shorter than 0.45 x slalom.period_s");
  }

  const YamlMap trunk = root.Map("trunk");
  trunk.AllowOnly({"wobble_rms_rad", "sway_rms_m"});
  s.trunk.wobble_rms_rad = trunk.Number("wobble_rms_rad", s.trunk.wobble_rms_rad, 0, 0.5);
  s.trunk.sway_rms_m = trunk.Number("sway_rms_m", s.trunk.sway_rms_m, 0, 0.5);

  const YamlMap stance = root.Map("stance");
  stance.AllowOnly({"extra_width_m", "variation_rms_m"});
  s.stance.extra_width_m = stance.Number("extra_width_m", s.stance.extra_width_m, -0.15, 0.6);
  s.stance.variation_rms_m = stance.Number("variation_rms_m", s.stance.variation_rms_m, 0, 0.3);
  s.arms = root.Choice("arms", s.arms, {"quiet", "moving"});

  const YamlMap render = root.Map("render");
  render.AllowOnly({"width", "height", "focal_px", "camera_position_m", "camera_look_at_m",
                    "texture", "lighting", "background", "background_grey"});
  RenderSettings& r = s.render;
  r.width = render.Integer("width", r.width, 16, 8192);
  r.height = render.Integer("height", r.height, 16, 8192);
  r.focal_px = render.Number("focal_px", r.focal_px, 0, 100000);
  r.camera_position_m = render.Numbers("camera_position_m", r.camera_position_m, 3, -1000, 1000);
  r.camera_look_at_m = render.Numbers("camera_look_at_m", r.camera_look_at_m, 3, -1000, 1000);
  const YamlMap texture = render.Map("texture");
  texture.AllowOnly({"mean_grey", "contrast_grey", "feature_size_m", "seed", "image"});
  r.texture_mean_grey = texture.Number("mean_grey", r.texture_mean_grey, 0, 255);
  r.texture_contrast_grey = texture.Number("contrast_grey", r.texture_contrast_grey, 0, 128);
  r.texture_feature_size_m = texture.Number("feature_size_m", r.texture_feature_size_m, 0.002, 1);
  r.texture_seed = texture.Integer("seed", r.texture_seed, 0, 1 << 30);
  r.texture_image = ResolveRelativeTo(path, texture.String("image", r.texture_image));
  r.lighting = render.Boolean("lighting", r.lighting);
  r.background = render.Choice("background", r.background, {"snow", "uniform"});
  r.background_grey = render.Number("background_grey", r.background_grey, 0, 255);

  const YamlMap degrade = root.Map("degrade");
  degrade.AllowOnly({"noise_sigma_grey", "poisson_gain", "blur_sigma_px", "motion_blur_samples",
                     "shutter_fraction", "frame_step", "jpeg_quality", "seed"});
  DegradeOptions& d = s.degrade;
  d.noise_sigma_grey = degrade.Number("noise_sigma_grey", d.noise_sigma_grey, 0, 100);
  d.poisson_gain = degrade.Number("poisson_gain", d.poisson_gain, 0, 1000);
  d.blur_sigma_px = degrade.Number("blur_sigma_px", d.blur_sigma_px, 0, 20);
  d.motion_blur_samples = degrade.Integer("motion_blur_samples", d.motion_blur_samples, 1, 64);
  d.shutter_fraction = degrade.Number("shutter_fraction", d.shutter_fraction, 0.01, 1);
  d.frame_step = degrade.Integer("frame_step", d.frame_step, 1, 100);
  d.jpeg_quality = degrade.Integer("jpeg_quality", d.jpeg_quality, 0, 100);
  d.seed = degrade.Integer("seed", d.seed, 0, 1 << 30);

  const YamlMap init = root.Map("init_error");
  init.AllowOnly({"sigma_rad", "sigma_m", "seed", "offsets"});
  s.init_error.sigma_rad = init.Number("sigma_rad", s.init_error.sigma_rad, 0, 1);
  s.init_error.sigma_m = init.Number("sigma_m", s.init_error.sigma_m, 0, 1);
  s.init_error.seed = init.Integer("seed", s.init_error.seed, 0, 1 << 30);
  const YamlMap offsets = init.Map("offsets");
  for (const std::string& name : offsets.Keys()) {
    const std::optional<int> dof = DofIndex(name);
    if (!dof) throw InputError(path, offsets.Where(name.c_str()), "unknown DOF '" + name + "'");
    s.init_error.offsets[*dof] = offsets.Number(name.c_str(), 0, -1, 1);
  }
  CheckScenario(s, [&](const std::string& field) { return WhereDotted(root, field); });
  CheckBudget(s, force_budget);
  return s;
}

double Scenario::EstimatedWork() const {
  return static_cast<double>(NumFrames()) * render.width * render.height *
         std::max(1, degrade.motion_blur_samples);
}

void CheckScenario(const Scenario& s, const std::function<std::string(const std::string&)>& where) {
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(s.path, where ? where(field) : "field " + field, what);
  };
  if (s.degrade.frame_step < 1 || s.degrade.frame_step > 100)
    fail("degrade.frame_step", "expected a whole number in [1, 100]");
  if (!(s.fps >= 1 && s.fps <= 1000)) fail("fps", "expected a number in [1, 1000]");
  if (!(s.duration_s >= 0.1 && s.duration_s <= 600))
    fail("duration_s", "expected a number in [0.1, 600]");
  if (s.NumFrames() < 2) fail("duration_s", "the scenario must have at least 2 frames");
  const double focal = s.render.focal_px;
  if (focal != 0 &&
      !(focal >= kMinFocalPerSide * s.render.width && focal <= kMaxFocalPerSide * s.render.width)) {
    fail("render.focal_px", "expected 0 (1600 x width / 640) or a focal length in [" +
                                Num(kMinFocalPerSide * s.render.width) + ", " +
                                Num(kMaxFocalPerSide * s.render.width) +
                                "] px (0.05 to 50 x width, as camera.json allows), found " +
                                Num(focal));
  }
  const std::vector<double>& p = s.render.camera_position_m;
  const std::vector<double>& a = s.render.camera_look_at_m;
  if (p.size() != 3) fail("render.camera_position_m", "expected a list of 3 numbers");
  if (a.size() != 3) fail("render.camera_look_at_m", "expected a list of 3 numbers");
  const double dx = a[0] - p[0], dy = a[1] - p[1], dz = a[2] - p[2];
  const double distance = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(distance >= kMinCameraDistanceM)) {
    fail("render.camera_look_at_m",
         "the camera looks at its own position (render.camera_position_m): at least " +
             Num(kMinCameraDistanceM) + " m apart");
  }
  // Roll is fixed by the vertical: a view direction along it leaves the image axes undefined.
  if (std::sqrt(dx * dx + dy * dy) < kMinViewTiltFromVertical * distance) {
    fail("render.camera_look_at_m",
         "the camera looks straight up or down (along z): its roll is undefined; keep the view "
         "direction at least 0.06 degrees off vertical");
  }
  const BandNoise& tremor = s.jerkiness.tremor;
  const double nyquist_hz = s.EffectiveFps() / 2;
  if ((tremor.rms_rad > 0 || tremor.rms_m > 0) && !(tremor.high_hz < nyquist_hz)) {
    fail("jerkiness.tremor.high_hz",
         "tremor up to " + Num(tremor.high_hz) + " Hz is above the Nyquist frequency " +
             Num(nyquist_hz) + " Hz of the frames (fps / degrade.frame_step / 2): it would alias");
  }
}

void CheckBudget(const Scenario& s, bool force) {
  const double work = s.EstimatedWork();
  if (work <= kMaxScenarioWork || force) return;
  std::ostringstream what;
  what << "the scenario would render " << s.NumFrames() << " frames of " << s.render.width << "x"
       << s.render.height << " px";
  if (s.degrade.motion_blur_samples > 1)
    what << " x " << s.degrade.motion_blur_samples << " samples";
  what << " = " << work << " pixel samples, past the limit of " << kMaxScenarioWork
       << " (hours of rendering and tracking); shorten duration_s, lower fps or "
          "render.width/height, or pass --force to run it anyway";
  throw InputError(s.path, "field duration_s", what.str());
}

std::string ScenarioToYaml(const Scenario& s) {
  YAML::Node root;
  root["name"] = s.name;
  root["duration_s"] = Num(s.duration_s);
  root["fps"] = Num(s.fps);
  root["seed"] = s.seed;
  root["slalom"]["period_s"] = Num(s.slalom.period_s);
  root["slalom"]["speed_mps"] = Num(s.slalom.speed_mps);
  root["slalom"]["amplitude_m"] = Num(s.slalom.amplitude_m);
  root["slalom"]["start_x_m"] = Num(s.slalom.start_x_m);
  for (int d = 0; d < kNumDofs; ++d) {
    YAML::Node motion;
    motion["mean"] = Num(s.dofs[d].mean);
    motion["harmonics"] = HarmonicsNode(s.dofs[d].harmonics);
    root["dofs"][std::string(kDofNames[d])] = motion;
  }
  root["asymmetry"]["phase_lag_rad"] = Num(s.asymmetry.phase_lag_rad);
  root["asymmetry"]["amplitude_mismatch"] = Num(s.asymmetry.amplitude_mismatch);
  root["asymmetry"]["right_only"] = HarmonicNode(s.asymmetry.right_only);
  root["jerkiness"]["extra_harmonics"] = HarmonicsNode(s.jerkiness.extra_harmonics);
  root["jerkiness"]["tremor"] = NoiseNode(s.jerkiness.tremor, true);
  root["jerkiness"]["hesitation"]["depth"] = Num(s.jerkiness.hesitation.depth);
  root["jerkiness"]["hesitation"]["duration_s"] = Num(s.jerkiness.hesitation.duration_s);
  root["jerkiness"]["jitter"] = NoiseNode(s.jerkiness.jitter, false);
  root["trunk"]["wobble_rms_rad"] = Num(s.trunk.wobble_rms_rad);
  root["trunk"]["sway_rms_m"] = Num(s.trunk.sway_rms_m);
  root["stance"]["extra_width_m"] = Num(s.stance.extra_width_m);
  root["stance"]["variation_rms_m"] = Num(s.stance.variation_rms_m);
  root["arms"] = s.arms;
  const RenderSettings& r = s.render;
  root["render"]["width"] = r.width;
  root["render"]["height"] = r.height;
  root["render"]["focal_px"] = Num(r.focal_px);
  root["render"]["camera_position_m"] = Vector(r.camera_position_m);
  root["render"]["camera_look_at_m"] = Vector(r.camera_look_at_m);
  root["render"]["texture"]["mean_grey"] = Num(r.texture_mean_grey);
  root["render"]["texture"]["contrast_grey"] = Num(r.texture_contrast_grey);
  root["render"]["texture"]["feature_size_m"] = Num(r.texture_feature_size_m);
  root["render"]["texture"]["seed"] = r.texture_seed;
  root["render"]["texture"]["image"] = r.texture_image;
  root["render"]["lighting"] = r.lighting;
  root["render"]["background"] = r.background;
  root["render"]["background_grey"] = Num(r.background_grey);
  const DegradeOptions& d = s.degrade;
  root["degrade"]["noise_sigma_grey"] = Num(d.noise_sigma_grey);
  root["degrade"]["poisson_gain"] = Num(d.poisson_gain);
  root["degrade"]["blur_sigma_px"] = Num(d.blur_sigma_px);
  root["degrade"]["motion_blur_samples"] = d.motion_blur_samples;
  root["degrade"]["shutter_fraction"] = Num(d.shutter_fraction);
  root["degrade"]["frame_step"] = d.frame_step;
  root["degrade"]["jpeg_quality"] = d.jpeg_quality;
  root["degrade"]["seed"] = d.seed;
  root["init_error"]["sigma_rad"] = Num(s.init_error.sigma_rad);
  root["init_error"]["sigma_m"] = Num(s.init_error.sigma_m);
  root["init_error"]["seed"] = s.init_error.seed;
  YAML::Node offsets(YAML::NodeType::Map);
  for (int dof = 0; dof < kNumDofs; ++dof) {
    if (s.init_error.offsets[dof] != 0)
      offsets[std::string(kDofNames[dof])] = Num(s.init_error.offsets[dof]);
  }
  root["init_error"]["offsets"] = offsets;
  YAML::Emitter out;
  out << root;
  return "# scenario '" + s.name + "', every default filled in (skiskill render)\n" +
         std::string(out.c_str()) + "\n";
}

}  // namespace skiskill
