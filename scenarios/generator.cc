#include "scenarios/generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "common/body_geometry.h"
#include "common/error.h"

namespace skiskill {
namespace {

// Hip to sole, for turning foot distance into hip abduction.
constexpr double kLegLength_m = kDefaultLegs.hip_to_sole_m();

bool IsLeftLeg(int dof) {
  return kDofNames[dof].starts_with("l_upper_leg") || kDofNames[dof].starts_with("l_lower_leg");
}
bool IsRightLeg(int dof) {
  return kDofNames[dof].starts_with("r_upper_leg") || kDofNames[dof].starts_with("r_lower_leg");
}
bool IsSmoothnessMotion(int dof) {
  for (std::string_view name : kSmoothnessMotions) {
    if (kDofNames[dof] == name) return true;
  }
  return false;
}

// K sinusoids with frequencies evenly spread over [low, high] (jittered), random phases, and an
// RMS of `rms` in total: K sinusoids of amplitude a have RMS a·sqrt(K/2).
template <typename Out>
void AddBandNoise(double rms, double low_hz, double high_hz, std::uint32_t seed, Out* out) {
  if (rms <= 0) return;
  constexpr int kCount = 24;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double amplitude = rms * std::sqrt(2.0 / kCount);
  for (int k = 0; k < kCount; ++k) {
    const double f = low_hz + (high_hz - low_hz) * (k + unit(rng)) / kCount;
    out->push_back({f, amplitude, 2 * std::numbers::pi * unit(rng)});
  }
}

std::uint32_t Seed(int base, int dof, int kind) {
  return static_cast<std::uint32_t>(base) * 1000003u + static_cast<std::uint32_t>(dof) * 7919u +
         static_cast<std::uint32_t>(kind) * 104729u;
}

}  // namespace

MotionModel::MotionModel(const Scenario& scenario) : scenario_(scenario) {
  for (int d = 0; d < kNumDofs; ++d) {
    for (const Harmonic& h : scenario_.dofs[d].harmonics)
      own_amplitude_[d] = std::max(own_amplitude_[d], std::abs(h.amplitude));
  }
  own_amplitude_[DofIndexOrDie("trunk.ty")] =
      std::max(own_amplitude_[DofIndexOrDie("trunk.ty")], scenario_.slalom.amplitude_m);

  const double fps = scenario_.EffectiveFps();
  for (int d = 0; d < kNumDofs; ++d) {
    const bool translation = IsTranslationDof(d);
    if (IsSmoothnessMotion(d)) {
      const BandNoise& tremor = scenario_.jerkiness.tremor;
      AddBandNoise(translation ? tremor.rms_m : tremor.rms_rad, tremor.low_hz, tremor.high_hz,
                   Seed(scenario_.seed, d, 1), &noise_[d]);
      const BandNoise& jitter = scenario_.jerkiness.jitter;
      AddBandNoise(translation ? jitter.rms_m : jitter.rms_rad, 0.25 * fps, 0.45 * fps,
                   Seed(scenario_.seed, d, 2), &noise_[d]);
    }
  }
  for (const char* name : {"trunk.rx", "trunk.ry", "trunk.rz"}) {
    const int d = DofIndexOrDie(name);
    AddBandNoise(scenario_.trunk.wobble_rms_rad, 0.5, 2.5, Seed(scenario_.seed, d, 3), &noise_[d]);
  }
  AddBandNoise(scenario_.trunk.sway_rms_m, 0.3, 1.5,
               Seed(scenario_.seed, DofIndexOrDie("trunk.ty"), 4),
               &noise_[DofIndexOrDie("trunk.ty")]);
  AddBandNoise(scenario_.stance.variation_rms_m, 0.3, 1.5, Seed(scenario_.seed, 0, 5),
               &stance_noise_);

  // Hesitation k starts when the slalom time reaches k·T/2 - d/4, so that its slowest moment falls
  // on the k-th turn change; each one puts the motion depth·d/2 seconds behind.
  const HesitationOptions& hesitation = scenario_.jerkiness.hesitation;
  if (hesitation.depth > 0) {
    const double half_period = scenario_.slalom.period_s / 2, d = hesitation.duration_s;
    double lag = 0;
    for (int k = 1;; ++k) {
      const double tau_start = k * half_period - d / 4;
      const double t_start = tau_start + lag;
      if (t_start > scenario_.duration_s + 1) break;
      windows_.push_back({t_start, tau_start});
      lag += hesitation.depth * d / 2;
    }
  }
}

void MotionModel::WarpedTime(double t_s, double* tau_s, double* tau_rate) const {
  const HesitationOptions& hesitation = scenario_.jerkiness.hesitation;
  const double d = hesitation.duration_s;
  *tau_s = t_s;
  *tau_rate = 1;
  double lag = 0;
  for (const HesitationWindow& window : windows_) {
    if (t_s < window.t_start_s) break;
    const double u = t_s - window.t_start_s;
    if (u < d) {
      const double s = u / d;
      *tau_s = window.tau_start_s + u -
               hesitation.depth *
                   (u - d / (2 * std::numbers::pi) * std::sin(2 * std::numbers::pi * s)) / 2;
      *tau_rate = 1 - hesitation.depth * (1 - std::cos(2 * std::numbers::pi * s)) / 2;
      return;
    }
    lag += hesitation.depth * d / 2;
  }
  *tau_s = t_s - lag;
}

void MotionModel::Evaluate(double t, DofVector* q, DofVector* q_dot) const {
  const Scenario& s = scenario_;
  double tau = 0, tau_rate = 0;
  WarpedTime(t, &tau, &tau_rate);
  const double omega = 2 * std::numbers::pi / s.slalom.period_s;
  const double theta = omega * tau, theta_rate = omega * tau_rate;
  DofVector value = DofVector::Zero(), rate = DofVector::Zero();

  auto add_harmonic = [&](int d, const Harmonic& h, double amplitude, double phase_shift) {
    const double angle = h.order * (theta - phase_shift) + h.phase_rad;
    value[d] += amplitude * std::sin(angle);
    rate[d] += amplitude * h.order * std::cos(angle) * theta_rate;
  };
  for (int d = 0; d < kNumDofs; ++d) {
    const bool left = IsLeftLeg(d);
    const double scale = left ? 1 + s.asymmetry.amplitude_mismatch : 1.0;
    const double lag = left ? s.asymmetry.phase_lag_rad : 0.0;
    value[d] += s.dofs[d].mean;
    for (const Harmonic& h : s.dofs[d].harmonics) add_harmonic(d, h, scale * h.amplitude, lag);
    if (IsSmoothnessMotion(d)) {
      for (const Harmonic& h : s.jerkiness.extra_harmonics)
        add_harmonic(d, h, scale * h.amplitude * own_amplitude_[d], lag);
    }
    if (IsRightLeg(d)) add_harmonic(d, s.asymmetry.right_only, s.asymmetry.right_only.amplitude, 0);
    for (const Sinusoid& n : noise_[d]) {
      const double angle = 2 * std::numbers::pi * n.frequency_hz * t + n.phase_rad;
      value[d] += n.amplitude * std::sin(angle);
      rate[d] += n.amplitude * 2 * std::numbers::pi * n.frequency_hz * std::cos(angle);
    }
  }
  // The slalom itself: downhill glide (not slowed by hesitations) and the lateral swing.
  const int tx = DofIndexOrDie("trunk.tx"), ty = DofIndexOrDie("trunk.ty");
  value[tx] += s.slalom.start_x_m + s.slalom.speed_mps * t;
  rate[tx] += s.slalom.speed_mps;
  add_harmonic(ty, Harmonic{1, s.slalom.amplitude_m, 0}, s.slalom.amplitude_m, 0);
  // Arms that move swing forward and back in opposition, once per turn.
  if (s.arms == "moving") {
    add_harmonic(DofIndexOrDie("r_upper_arm.ry"), Harmonic{1, 0.3, 0}, 0.3, 0);
    add_harmonic(DofIndexOrDie("l_upper_arm.ry"), Harmonic{1, 0.3, std::numbers::pi}, 0.3, 0);
    add_harmonic(DofIndexOrDie("r_lower_arm.ry"), Harmonic{2, 0.2, 0}, 0.2, 0);
    add_harmonic(DofIndexOrDie("l_lower_arm.ry"), Harmonic{2, 0.2, std::numbers::pi}, 0.2, 0);
  }
  // Stance: feet further apart by w(t) means each hip abducted by asin(w / 2 / leg length).
  double width = s.stance.extra_width_m, width_rate = 0;
  for (const Sinusoid& n : stance_noise_) {
    const double angle = 2 * std::numbers::pi * n.frequency_hz * t + n.phase_rad;
    width += n.amplitude * std::sin(angle);
    width_rate += n.amplitude * 2 * std::numbers::pi * n.frequency_hz * std::cos(angle);
  }
  if (width != 0 || width_rate != 0) {
    const double u = width / 2 / kLegLength_m;
    const double abduction = std::asin(std::clamp(u, -0.99, 0.99));
    const double abduction_rate =
        width_rate / 2 / kLegLength_m / std::sqrt(1 - std::min(u * u, 0.98));
    value[DofIndexOrDie("r_upper_leg.rx")] -= abduction;
    rate[DofIndexOrDie("r_upper_leg.rx")] -= abduction_rate;
    value[DofIndexOrDie("l_upper_leg.rx")] += abduction;
    rate[DofIndexOrDie("l_upper_leg.rx")] += abduction_rate;
  }
  *q = value;
  if (q_dot != nullptr) *q_dot = rate;
}

DofVector MotionModel::Position(double t_s) const {
  DofVector q;
  Evaluate(t_s, &q, nullptr);
  return q;
}

DofVector GroundedPosition(const MotionModel& motion_model, const GeneratedMotion& motion,
                           double t_s) {
  DofVector q = motion_model.Position(t_s);
  q[DofIndexOrDie("trunk.tz")] += motion.ground_lift_m;
  return q;
}

GeneratedMotion Generate(const Scenario& scenario, const BodyModel& model) {
  const MotionModel motion(scenario);
  const int n = scenario.NumFrames();
  const double fps = scenario.EffectiveFps();
  GeneratedMotion out;
  for (Trajectory* trajectory : {&out.position, &out.velocity}) {
    trajectory->t_s.resize(n);
    trajectory->values.resize(n, kNumDofs);
  }
  for (int i = 0; i < n; ++i) {
    const double t = i / fps;
    DofVector q, q_dot;
    motion.Evaluate(t, &q, &q_dot);
    out.position.t_s[i] = out.velocity.t_s[i] = t;
    out.position.values.row(i) = q.transpose();
    out.velocity.values.row(i) = q_dot.transpose();
  }
  // On the snow: trunk.tz is the scenario's without regard to the legs, so lift (or lower) the
  // whole clip by one constant that puts its lowest surface point over all frames on z = 0. A
  // constant changes no velocity, so no score.
  if (n > 0) {
    BodyData data;
    double lowest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      ForwardKinematics(model, out.position.values.row(i).transpose(), &data);
      lowest = std::min(lowest, LowestSurfaceHeight(model, data));
    }
    out.position.values.col(DofIndexOrDie("trunk.tz")).array() -= lowest;
    out.ground_lift_m = -lowest;
  }
  for (int i = 0; i < n; ++i) {
    const DofVector q = out.position.values.row(i).transpose();
    const int outside = FirstDofOutsideLimits(model, q);
    if (outside >= 0) {
      std::ostringstream message;
      message << kDofNames[outside] << " = " << q[outside]
              << " is outside the body model's limits [" << model.limits[outside].lower << ", "
              << model.limits[outside].upper << "]; reduce that DOF's mean, harmonics or noise";
      throw InputError(
          scenario.path.empty() ? scenario.name : scenario.path,
          "frame " + std::to_string(i) + " (t = " + std::to_string(out.position.t_s[i]) + " s)",
          message.str());
    }
  }
  // The tracker's first pose: the truth, off by the scenario's init_error.
  DofVector initial = out.position.values.row(0).transpose();
  std::mt19937 rng(static_cast<std::uint32_t>(scenario.init_error.seed));
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int d = 0; d < kNumDofs; ++d) {
    const double sigma =
        IsTranslationDof(d) ? scenario.init_error.sigma_m : scenario.init_error.sigma_rad;
    const double noise = normal(rng);  // drawn for every DOF, so one sigma does not shift another's
    initial[d] += sigma * noise + scenario.init_error.offsets[d];
  }
  out.initial_pose = ClampToLimits(model, initial);
  return out;
}

}  // namespace skiskill
