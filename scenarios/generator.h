// Turns a scenario into its exact 22-parameter trajectory: positions and analytic velocities at
// every frame, deterministic under the scenario's seeds.
#pragma once

#include <vector>

#include "body/body_model.h"
#include "common/trajectory.h"
#include "scenarios/scenario.h"

namespace skiskill {

struct GeneratedMotion {
  Trajectory position;  // truth.csv: metres, radians
  Trajectory velocity;  // velocity.csv: m/s, rad/s
  DofVector
      initial_pose;  // the first pose with the scenario's init_error: what the tracker is handed
  // Metres added to every frame's trunk.tz so that the clip's lowest surface point (a boot) just
  // touches the snow plane z = 0: the skier stands on the snow, not in it.
  double ground_lift_m = 0;
};

// A scenario's motion as a function of time (seconds).
class MotionModel {
 public:
  explicit MotionModel(const Scenario& scenario);
  // q(t) and, when q_dot is not null, dq/dt.
  void Evaluate(double t_s, DofVector* q, DofVector* q_dot) const;
  DofVector Position(double t_s) const;

 private:
  struct Sinusoid {
    double frequency_hz, amplitude, phase_rad;
  };
  struct HesitationWindow {
    double t_start_s, tau_start_s;
  };
  // Warped slalom time tau(t) and dtau/dt: hesitations slow the motion at each turn change.
  void WarpedTime(double t_s, double* tau_s, double* tau_rate) const;

  Scenario scenario_;
  std::array<std::vector<Sinusoid>, kNumDofs> noise_;  // tremor, jitter, wobble, sway
  std::vector<Sinusoid> stance_noise_;                 // metres of extra foot distance
  std::array<double, kNumDofs> own_amplitude_{};       // largest harmonic amplitude per DOF
  std::vector<HesitationWindow> windows_;
};

// Generates every frame of a scenario (t = i / EffectiveFps()), lifts the clip onto the snow
// (ground_lift_m) and checks each pose against the body model's joint limits: a scenario that would
// exceed them throws InputError naming the file, the frame and the DOF (never a silent clamp). The
// initial pose is clamped into the limits.
GeneratedMotion Generate(const Scenario& scenario, const BodyModel& model);

// The pose at any time t (seconds) of the clip `motion` was generated as: the motion model's,
// lifted onto the snow by motion.ground_lift_m as every frame of motion.position is (for the
// renderer's motion blur, which samples between frames).
DofVector GroundedPosition(const MotionModel& motion_model, const GeneratedMotion& motion,
                           double t_s);

}  // namespace skiskill
