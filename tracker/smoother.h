// Kalman filter with Rauch-Tung-Striebel smoothing on (q, dq/dt) per DOF: a constant-velocity
// model driven by white acceleration noise, measuring each frame's tracked q with the standard
// error the solve gave it.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace skiskill {

struct SmootherOptions {
  double accel_sigma_rad = 3;    // process noise: white acceleration, rad/s² per sqrt(Hz)
  double accel_sigma_m = 1;      // the same for translations, m/s² per sqrt(Hz)
  double strength = 1.0;         // measurement variance x this: > 1 smooths more, < 1 less
  double min_sigma_rad = 0.002;  // floor on a measurement's standard error, rad
  double min_sigma_m = 0.001;    // m

  bool Check(std::string* why) const;
};

// q and sigma: frames x DOFs; translation[d] says which DOFs are in metres. Frame 0 is taken as
// known (its q is the hand-fitted pose). Fills smoothed q and dq/dt (frames x DOFs).
void SmoothTrajectory(double dt_s, const Eigen::MatrixXd& q, const Eigen::MatrixXd& sigma,
                      const std::vector<bool>& translation, const SmootherOptions& options,
                      Eigen::MatrixXd* q_smooth, Eigen::MatrixXd* q_dot_smooth);

}  // namespace skiskill
