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

TEST_CASE("tracker/noise_draws_carry_the_noise_through_the_smoother", "[tracker]") {
  // White noise of 0.006 rad measured with a claimed standard error of 0.002 (3x too small, as
  // issue #14 found) and se_scale 3: the draws' velocity error has the variance of the smoothed
  // velocity's real error within 10%, and repeats for a seed.
  const int n = 180;
  const double dt = 1 / 30.0;
  const Eigen::MatrixXd sigma = Eigen::MatrixXd::Constant(n, 1, 0.002);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.006);
  SmootherOptions options;
  NoiseDrawOptions draws;
  draws.se_scale = 3;
  const std::vector<Eigen::MatrixXd> found = DrawVelocityNoise(dt, sigma, {false}, options, draws);
  REQUIRE(found.size() == 200);
  double real_variance = 0, drawn_variance = 0;
  for (int r = 0; r < 200; ++r) {
    Eigen::MatrixXd e(n, 1), smooth, velocity;
    for (int i = 0; i < n; ++i) e(i, 0) = i > 0 ? noise(rng) : 0;
    SmoothTrajectory(dt, e, sigma, {false}, options, &smooth, &velocity);
    real_variance += velocity.squaredNorm() / n / 200;
  }
  for (const Eigen::MatrixXd& draw : found) drawn_variance += draw.squaredNorm() / n / found.size();
  CHECK(drawn_variance == Approx(real_variance).epsilon(0.1));
  // The smoother, trusting 0.002, follows the noise: its velocity error (0.18 rad/s) lies between
  // that of central differences, 0.006 / dt / sqrt(2) = 0.127, and of frame-to-frame
  // differences, 0.006 sqrt(2) / dt = 0.255.
  CHECK(std::sqrt(drawn_variance) > 0.127);
  CHECK(std::sqrt(drawn_variance) < 0.255);
  CHECK(DrawVelocityNoise(dt, sigma, {false}, options, draws)[17] == found[17]);
  draws.seed = NoiseSeed("expert_a");
  CHECK(DrawVelocityNoise(dt, sigma, {false}, options, draws)[17] != found[17]);
  CHECK(NoiseSeed("expert_a") != NoiseSeed("expert_b"));
}
