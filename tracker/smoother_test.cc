#include "tracker/smoother.h"

#include <catch2/catch.hpp>
#include <random>

using namespace skiskill;

TEST_CASE("the RTS smoother recovers the velocity of a noisy sinusoid", "[tracker]") {
  const int n = 90;
  const double dt = 1 / 30.0, omega = 2 * M_PI / 1.6;
  Eigen::MatrixXd q(n, 1), sigma = Eigen::MatrixXd::Constant(n, 1, 0.01);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.01);
  Eigen::VectorXd truth_velocity(n);
  for (int i = 0; i < n; ++i) {
    q(i, 0) = 0.3 * std::sin(omega * i * dt) + (i > 0 ? noise(rng) : 0);
    truth_velocity[i] = 0.3 * omega * std::cos(omega * i * dt);
  }
  Eigen::MatrixXd smooth, velocity;
  SmootherOptions options;
  SmoothTrajectory(dt, q, sigma, {false}, options, &smooth, &velocity);
  const double rms = std::sqrt((velocity.col(0) - truth_velocity).squaredNorm() / n);
  // Against central differences of the same data (noise alone: 0.01 / dt / sqrt(2) = 0.21 rad/s).
  double central_square_sum = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const double central = (q(i + 1, 0) - q(i - 1, 0)) / (2 * dt);
    central_square_sum += (central - truth_velocity[i]) * (central - truth_velocity[i]);
  }
  const double central_rms = std::sqrt(central_square_sum / (n - 2));
  INFO("smoothed " << rms << " rad/s, central differences " << central_rms << " rad/s");
  CHECK(rms < 0.75 * central_rms);
  // More smoothing, less noise but never more than the signal: the velocity keeps its amplitude.
  options.strength = 10;
  Eigen::MatrixXd smoother_velocity;
  SmoothTrajectory(dt, q, sigma, {false}, options, &smooth, &smoother_velocity);
  CHECK(smoother_velocity.col(0).cwiseAbs().maxCoeff() >
        0.8 * truth_velocity.cwiseAbs().maxCoeff());
}

TEST_CASE("with exact measurements the smoother returns them", "[tracker]") {
  const int n = 40;
  Eigen::MatrixXd q(n, 1), sigma = Eigen::MatrixXd::Constant(n, 1, 1e-9);
  for (int i = 0; i < n; ++i) q(i, 0) = 0.5 * i / 30.0;
  Eigen::MatrixXd smooth, velocity;
  SmootherOptions options;
  options.min_sigma_rad = 1e-9;
  SmoothTrajectory(1 / 30.0, q, sigma, {false}, options, &smooth, &velocity);
  CHECK((smooth - q).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(velocity(n / 2, 0) == Approx(0.5).margin(1e-3));
}
