// Kalman filter with Rauch-Tung-Striebel smoothing on (q, dq/dt) per DOF: a constant-velocity
// model driven by white acceleration noise, measuring each frame's tracked q with the standard
// error the solve gave it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace skiskill {

// How the smoother's noise is set per DOF.
enum class SmootherNoise {
  kFixed,       // accel_sigma_rad / accel_sigma_m for every DOF, measurement = the solve's SE
  kLikelihood,  // estimated from the track itself: EstimateSmootherNoise
};

struct SmootherOptions {
  double accel_sigma_rad = 3;    // process noise: white acceleration, rad/s² per sqrt(Hz)
  double accel_sigma_m = 1;      // the same for translations, m/s² per sqrt(Hz)
  double strength = 1.0;         // measurement variance x this: > 1 smooths more, < 1 less
  double min_sigma_rad = 0.002;  // floor on a measurement's standard error, rad
  double min_sigma_m = 0.001;    // m
  // kFixed: the accel sigmas above (the behaviour before issue #14's item 2, and the default).
  // kLikelihood: per DOF, the accel sigma (and, with estimate_measurement_scale, a scale on the
  // measurement variance) that maximise the Kalman filter's innovation likelihood of that DOF's
  // raw track. Measured on 96 held-out skier-runs (results/score_intervals/README.md): it lowers
  // the paper's eq. 11 error from pixels by a third but raises the de-biased score's (0.039
  // against 0.037 smoothness); with the scale, better on some held-out runs and worse on fresh
  // ones. Hence not the default.
  SmootherNoise noise = SmootherNoise::kFixed;
  bool estimate_measurement_scale = false;  // kLikelihood: estimate the scale too (else 1)
  // kLikelihood's search range, unitless factors of accel_sigma_rad / accel_sigma_m: the accel
  // sigma is searched over [low, high] x the fixed one on a log scale; the measurement scale (a
  // factor on the variance) over [1 / max_measurement_scale, max_measurement_scale].
  double min_accel_factor = 0.01;
  double max_accel_factor = 100;
  double max_measurement_scale = 1024;

  bool Check(std::string* why) const;
};

// The smoother's noise for one DOF.
struct DofNoise {
  double accel_sigma = 0;        // white acceleration, rad/s² (m/s²) per sqrt(Hz)
  double measurement_scale = 1;  // the measurement variance max(se, floor)² x strength x this
};

// The Kalman filter's log-likelihood of one DOF's track q (frames) given per-frame standard errors
// sigma (floored at `floor`) and the noise: sum over frames 2.. of −(log(2π S_i) + v_i² / S_i) / 2,
// v_i the innovation and S_i its variance (frames 0 and 1 are left out: frame 0 is given and the
// velocity's prior is diffuse).
double InnovationLogLikelihood(double dt_s, const Eigen::VectorXd& q, const Eigen::VectorXd& sigma,
                               double floor, double strength, const DofNoise& noise);

// Per DOF (columns of q), the noise `options` asks for: the fixed accel sigmas, or (kLikelihood)
// the maximum of InnovationLogLikelihood over a log grid of 41 accel sigmas (x 13 measurement
// scales when estimated) refined by golden-section search in the best grid cell. Uses the track
// only, never a truth. Under 8 frames, the fixed values.
std::vector<DofNoise> EstimateSmootherNoise(double dt_s, const Eigen::MatrixXd& q,
                                            const Eigen::MatrixXd& sigma,
                                            const std::vector<bool>& translation,
                                            const SmootherOptions& options);

// q and sigma: frames x DOFs; translation[d] says which DOFs are in metres. Frame 0 is taken as
// known (its q is the hand-fitted pose). Fills smoothed q and dq/dt (frames x DOFs), with the noise
// EstimateSmootherNoise gives.
void SmoothTrajectory(double dt_s, const Eigen::MatrixXd& q, const Eigen::MatrixXd& sigma,
                      const std::vector<bool>& translation, const SmootherOptions& options,
                      Eigen::MatrixXd* q_smooth, Eigen::MatrixXd* q_dot_smooth);

// The same with the noise given per DOF (noise.size() == q.cols()): the smoother is linear in q
// for a given noise.
void SmoothTrajectoryWith(double dt_s, const Eigen::MatrixXd& q, const Eigen::MatrixXd& sigma,
                          const std::vector<bool>& translation, const SmootherOptions& options,
                          const std::vector<DofNoise>& noise, Eigen::MatrixXd* q_smooth,
                          Eigen::MatrixXd* q_dot_smooth);

// The tracking noise of one track, as the evaluator's intervals need it (issue #14): per DOF an
// AR(1) sequence in frames, e_i = phi e_(i-1) + w_i, whose frame-to-frame change has the standard
// deviation se_scale x sqrt(2) x the solve's standard error of the frame (its own standard
// deviation is se_scale x that standard error / sqrt(1 - phi)). Both were measured on the
// smoothness knob ladder (seed as committed, 30 fps) against the truth (tools/noise_scale.py: the
// medians over its 5 skiers and 11 evaluated DOFs):
// - se_scale: the raw track's frame-to-frame error, std(diff(q_raw - q_true)) / sqrt(2), over the
//   RMS standard error: 1.09, per skier and DOF 0.83-1.41 (on the tracker since the synthetic
//   skiers stand on the snow; 1.3 on the tracker of d8ffc2e).
// - error_correlation phi: 1 + 2 x the lag-1 autocorrelation of diff(q_raw - q_true) (an AR(1)'s),
//   0.575. The error is not white: a frame's pose error carries into the next through the
//   frame-to-frame rows and the constant-velocity prior, and white draws leave 2-18 times too
//   little of its power at the harmonics just above eq. 11's threshold (results/score_intervals).
// The solve's standard errors alone are too small (results/error_budget). The raw track's residual
// around its smoothing cannot give the level: the smoother passes nearly all of the noise (knee:
// residual 0.0005 rad against a frame-to-frame error of 0.0028), and what it does remove is as much
// true tremor.
struct NoiseDrawOptions {
  int draws = 200;         // noise draws per track
  std::uint64_t seed = 1;  // of the draws (NoiseSeed of the skier's name, for a reproducible run)
  double se_scale = 1.09;  // the noise's frame-to-frame change / (sqrt(2) x the solve's standard
                           // error), unitless
  double error_correlation = 0.575;  // phi, the AR(1) coefficient per frame, in [0, 1) (0: white)

  bool Check(std::string* why) const;
};

// Each frames x DOFs: the smoothed velocity of one draw of the noise (none at frame 0, the given
// pose), a sample of the error the noise leaves in the smoothed velocity (m/s, rad/s). sigma,
// translation, options and noise (the track's, EstimateSmootherNoise of its raw q) as for
// SmoothTrajectoryWith, which is linear in q: the draws are the smoothed noise alone.
// Deterministic for a given seed.
std::vector<Eigen::MatrixXd> DrawVelocityNoise(double dt_s, const Eigen::MatrixXd& sigma,
                                               const std::vector<bool>& translation,
                                               const SmootherOptions& options,
                                               const std::vector<DofNoise>& noise,
                                               const NoiseDrawOptions& draw_options);

// What the smoothed velocity keeps of a motion at each frequency: per DOF (columns) and frequency
// (rows, frequencies_hz), |H(f)|, the amplitude of the smoothed velocity of a sinusoid of
// frequency f over that of its true derivative (1: nothing lost). Measured by smoothing cos and sin
// of 2 pi f t with the track's sigma, options and noise (as SmoothTrajectoryWith; the smoother is
// linear), as the least-squares complex gain against i 2 pi f e^(i 2 pi f t) over the middle half
// of the frames (away from the ends, where the smoother has one side only). A sampled sinusoid at
// the Nyquist frequency has no derivative to find: its gain is 0. Fewer than 8 frames: empty.
Eigen::MatrixXd SmoothedVelocityGain(double dt_s, const Eigen::MatrixXd& sigma,
                                     const std::vector<bool>& translation,
                                     const SmootherOptions& options,
                                     const std::vector<DofNoise>& noise,
                                     const std::vector<double>& frequencies_hz);

// A seed from a name (FNV-1a): each skier's draws differ, and repeat from run to run.
std::uint64_t NoiseSeed(const std::string& name);

}  // namespace skiskill
