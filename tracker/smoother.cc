#include "tracker/smoother.h"

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>

namespace skiskill {

bool SmootherOptions::Check(std::string* why) const {
  if (!(accel_sigma_rad > 0 && accel_sigma_m > 0))
    return *why = "accel sigmas must be positive", false;
  if (!(strength > 0)) return *why = "smoothing strength must be positive", false;
  if (!(min_sigma_rad > 0 && min_sigma_m > 0))
    return *why = "minimum sigmas must be positive", false;
  return true;
}

void SmoothTrajectory(double dt, const Eigen::MatrixXd& q, const Eigen::MatrixXd& sigma,
                      const std::vector<bool>& translation, const SmootherOptions& options,
                      Eigen::MatrixXd* q_smooth, Eigen::MatrixXd* q_dot_smooth) {
  const int n = static_cast<int>(q.rows()), dofs = static_cast<int>(q.cols());
  q_smooth->resize(n, dofs);
  q_dot_smooth->resize(n, dofs);
  Eigen::Matrix2d F;
  F << 1, dt, 0, 1;
  for (int d = 0; d < dofs; ++d) {
    const double accel = translation[d] ? options.accel_sigma_m : options.accel_sigma_rad;
    const double floor = translation[d] ? options.min_sigma_m : options.min_sigma_rad;
    Eigen::Matrix2d Q;
    Q << dt * dt * dt / 3, dt * dt / 2, dt * dt / 2, dt;
    Q *= accel * accel;
    std::vector<Eigen::Vector2d> x_filtered(n), x_predicted(n);
    std::vector<Eigen::Matrix2d> p_filtered(n), p_predicted(n);
    // Frame 0: the pose is given; its velocity is unknown.
    Eigen::Vector2d x(q(0, d), 0);
    Eigen::Matrix2d P;
    P << floor * floor, 0, 0, 1e4;
    for (int i = 0; i < n; ++i) {
      if (i > 0) {
        x = F * x;
        P = F * P * F.transpose() + Q;
      }
      x_predicted[i] = x;
      p_predicted[i] = P;
      const double s = std::max(sigma(i, d), floor);
      const double r = (i == 0 ? floor * floor : s * s * options.strength);
      const double innovation_variance = P(0, 0) + r;
      const Eigen::Vector2d gain = P.col(0) / innovation_variance;
      x += gain * (q(i, d) - x[0]);
      P -= gain * P.row(0);
      x_filtered[i] = x;
      p_filtered[i] = P;
    }
    Eigen::Vector2d x_smooth = x_filtered[n - 1];
    (*q_smooth)(n - 1, d) = x_smooth[0];
    (*q_dot_smooth)(n - 1, d) = x_smooth[1];
    for (int i = n - 2; i >= 0; --i) {
      const Eigen::Matrix2d C = p_filtered[i] * F.transpose() * p_predicted[i + 1].inverse();
      x_smooth = x_filtered[i] + C * (x_smooth - x_predicted[i + 1]);
      (*q_smooth)(i, d) = x_smooth[0];
      (*q_dot_smooth)(i, d) = x_smooth[1];
    }
  }
}

bool NoiseDrawOptions::Check(std::string* why) const {
  if (draws < 2) return *why = "at least 2 noise draws are needed", false;
  if (!(se_scale > 0)) return *why = "se_scale must be positive", false;
  return true;
}

std::uint64_t NoiseSeed(const std::string& name) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (const char c : name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  return hash;
}

std::vector<Eigen::MatrixXd> DrawVelocityNoise(double dt_s, const Eigen::MatrixXd& sigma,
                                               const std::vector<bool>& translation,
                                               const SmootherOptions& options,
                                               const NoiseDrawOptions& draw_options) {
  const int n = static_cast<int>(sigma.rows()), dofs = static_cast<int>(sigma.cols());
  std::vector<Eigen::MatrixXd> draws;
  if (n < 2) return draws;
  // Box-Muller on a 64-bit Mersenne twister: the same draws on every platform.
  std::mt19937_64 random(draw_options.seed);
  auto uniform = [&] { return (static_cast<double>(random() >> 11) + 0.5) * 0x1.0p-53; };
  auto normal = [&] {
    return std::sqrt(-2 * std::log(uniform())) * std::cos(2 * M_PI * uniform());
  };
  for (int b = 0; b < draw_options.draws; ++b) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, dofs), e_smooth, e_dot;
    for (int i = 1; i < n; ++i) {
      for (int d = 0; d < dofs; ++d) e(i, d) = normal() * draw_options.se_scale * sigma(i, d);
    }
    SmoothTrajectory(dt_s, e, sigma, translation, options, &e_smooth, &e_dot);
    draws.push_back(std::move(e_dot));
  }
  return draws;
}

}  // namespace skiskill
