#include "tracker/smoother.h"

#include <Eigen/Dense>
#include <algorithm>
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
  draws.error_correlation = 0;  // white, as the noise here
  const std::vector<DofNoise> fixed = {{options.accel_sigma_rad, 1}};
  const std::vector<Eigen::MatrixXd> found =
      DrawVelocityNoise(dt, sigma, {false}, options, fixed, draws);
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
  CHECK(DrawVelocityNoise(dt, sigma, {false}, options, fixed, draws)[17] == found[17]);
  draws.seed = NoiseSeed("expert_a");
  CHECK(DrawVelocityNoise(dt, sigma, {false}, options, fixed, draws)[17] != found[17]);
  CHECK(NoiseSeed("expert_a") != NoiseSeed("expert_b"));
}

TEST_CASE("tracker/noise_draws_follow_an_error_correlated_from_frame_to_frame", "[tracker]") {
  // An AR(1) error, e_i = 0.6 e_(i-1) + w_i, of frame-to-frame change sd 0.003 x sqrt(2) (its own
  // sd 0.003 / sqrt(0.4)), with a claimed standard error of 0.001: draws with se_scale 3 and
  // error_correlation 0.6 have the smoothed velocity's real error variance within 10%; white draws
  // of the same frame-to-frame change do not: they lack the error's power at low frequencies,
  // which the smoother passes whole (0.74 x the real variance here).
  const int n = 180;
  const double dt = 1 / 30.0, phi = 0.6;
  const Eigen::MatrixXd sigma = Eigen::MatrixXd::Constant(n, 1, 0.001);
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0, 1);
  SmootherOptions options;
  const std::vector<DofNoise> fixed = {{options.accel_sigma_rad, 1}};
  double real_variance = 0, frame_to_frame = 0;
  for (int r = 0; r < 400; ++r) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, 1), smooth, velocity;
    double c = normal(rng);
    for (int i = 1; i < n; ++i) {
      c = phi * c + std::sqrt(1 - phi * phi) * normal(rng);
      e(i, 0) = 0.003 / std::sqrt(1 - phi) * c;
      if (i > 1) frame_to_frame += std::pow(e(i, 0) - e(i - 1, 0), 2) / (n - 2) / 400;
    }
    SmoothTrajectory(dt, e, sigma, {false}, options, &smooth, &velocity);
    real_variance += velocity.squaredNorm() / n / 400;
  }
  REQUIRE(std::sqrt(frame_to_frame / 2) == Approx(0.003).epsilon(0.03));
  NoiseDrawOptions draws;
  draws.se_scale = 3;
  draws.error_correlation = phi;
  auto variance_of = [&](const NoiseDrawOptions& o) {
    double v = 0;
    const std::vector<Eigen::MatrixXd> found =
        DrawVelocityNoise(dt, sigma, {false}, options, fixed, o);
    for (const Eigen::MatrixXd& draw : found) v += draw.squaredNorm() / n / found.size();
    return v;
  };
  CHECK(variance_of(draws) == Approx(real_variance).epsilon(0.1));
  draws.error_correlation = 0;
  CHECK(variance_of(draws) < 0.85 * real_variance);
  std::string why;
  draws.error_correlation = 1;
  CHECK_FALSE(draws.Check(&why));
  CHECK(why.find("error_correlation") != std::string::npos);
  draws.error_correlation = -0.1;
  CHECK_FALSE(draws.Check(&why));
}

TEST_CASE("tracker/smoothed_velocity_gain_is_what_the_smoother_keeps_of_a_sinusoid", "[tracker]") {
  // 240 frames at 30 fps, a standard error of 0.001: the gain is 1 for a slow motion, 0 at the
  // Nyquist frequency and falls between; and a sum of sinusoids at 2 and 11 Hz comes out of the
  // smoother with each velocity amplitude its true one x its gain (the smoother is linear and, away
  // from the ends, the same at every frame), within 2%.
  const int n = 240;
  const double dt = 1 / 30.0;
  const Eigen::MatrixXd sigma = Eigen::MatrixXd::Constant(n, 1, 0.001);
  SmootherOptions options;
  const std::vector<DofNoise> fixed = {{options.accel_sigma_rad, 1}};
  const std::vector<double> frequencies_hz = {0.5, 2, 11, 15};
  const Eigen::MatrixXd gain =
      SmoothedVelocityGain(dt, sigma, {false}, options, fixed, frequencies_hz);
  REQUIRE(gain.rows() == 4);
  REQUIRE(gain.cols() == 1);
  INFO("gains " << gain.transpose());
  CHECK(gain(0, 0) == Approx(1).margin(0.02));
  CHECK(gain(3, 0) == Approx(0).margin(1e-3));
  CHECK(gain(2, 0) < gain(1, 0));
  CHECK(gain(2, 0) > 0.05);
  const double w2 = 2 * M_PI * 2, w11 = 2 * M_PI * 11;
  Eigen::MatrixXd q(n, 1), smooth, velocity;
  for (int i = 0; i < n; ++i)
    q(i, 0) = 0.1 * std::sin(w2 * i * dt + 0.3) + 0.02 * std::cos(w11 * i * dt);
  SmoothTrajectoryWith(dt, q, sigma, {false}, options, fixed, &smooth, &velocity);
  const int first = n / 4, rows = n / 2;
  Eigen::MatrixXd basis(rows, 4);
  for (int i = 0; i < rows; ++i) {
    const double t = (first + i) * dt;
    basis.row(i) << std::cos(w2 * t), std::sin(w2 * t), std::cos(w11 * t), std::sin(w11 * t);
  }
  const Eigen::VectorXd fit =
      basis.colPivHouseholderQr().solve(velocity.col(0).segment(first, rows));
  CHECK(std::hypot(fit[0], fit[1]) == Approx(0.1 * w2 * gain(1, 0)).epsilon(0.02));
  CHECK(std::hypot(fit[2], fit[3]) == Approx(0.02 * w11 * gain(2, 0)).epsilon(0.02));
  CHECK(
      SmoothedVelocityGain(dt, sigma.topRows(7), {false}, options, fixed, frequencies_hz).size() ==
      0);
}

namespace {

// A constant-velocity track driven by white acceleration of accel (per sqrt(Hz)), measured with
// white noise of measurement_sd; sigma claims se (a column of frames). Deterministic for a seed.
Eigen::VectorXd RandomWalkTrack(int n, double dt, double accel, double measurement_sd,
                                unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  Eigen::VectorXd q(n);
  double position = 0, velocity = 1;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      // The exact discretisation of the white-acceleration model (Q of tracker/smoother.cc).
      const double a = normal(rng), b = normal(rng);
      const double dv = accel * std::sqrt(dt) * a;
      const double dp = accel * std::sqrt(dt * dt * dt) * (a / 2 + b / std::sqrt(12.0));
      position += velocity * dt + dp;
      velocity += dv;
    }
    q[i] = position + (i > 0 ? measurement_sd * normal(rng) : 0);
  }
  return q;
}

}  // namespace

TEST_CASE("tracker/smoother_estimates_the_process_noise_it_was_driven_by", "[tracker]") {
  // 20 tracks of 600 frames at 30 fps, accel 2 rad/s²/sqrt(Hz), measured with the stated standard
  // error 0.003 rad: the estimated accel sigma is within 15% of 2 for each, and the median within
  // 5%; the fixed option keeps 3.
  const int n = 600, tracks = 20;
  const double dt = 1 / 30.0, accel = 2, se = 0.003;
  SmootherOptions options;
  options.noise = SmootherNoise::kLikelihood;
  options.min_sigma_rad = 1e-4;
  std::vector<double> found;
  for (int t = 0; t < tracks; ++t) {
    Eigen::MatrixXd q(n, 1);
    q.col(0) = RandomWalkTrack(n, dt, accel, se, 100 + t);
    const Eigen::MatrixXd sigma = Eigen::MatrixXd::Constant(n, 1, se);
    const std::vector<DofNoise> noise = EstimateSmootherNoise(dt, q, sigma, {false}, options);
    REQUIRE(noise.size() == 1);
    INFO("track " << t << ": accel " << noise[0].accel_sigma);
    CHECK(noise[0].accel_sigma == Approx(accel).epsilon(0.15));
    CHECK(noise[0].measurement_scale == 1);
    found.push_back(noise[0].accel_sigma);
  }
  std::sort(found.begin(), found.end());
  CHECK((found[9] + found[10]) / 2 == Approx(accel).epsilon(0.05));
  SmootherOptions fixed = options;
  fixed.noise = SmootherNoise::kFixed;
  Eigen::MatrixXd q(n, 1);
  q.col(0) = RandomWalkTrack(n, dt, accel, se, 1);
  CHECK(EstimateSmootherNoise(dt, q, Eigen::MatrixXd::Constant(n, 1, se), {false}, fixed)[0]
            .accel_sigma == 3);
}

TEST_CASE("tracker/smoother_estimates_a_measurement_noise_the_solve_understates", "[tracker]") {
  // The solve claims 0.002 rad; the measurement noise is 0.006 (3x, variance 9x, as issue #14
  // found the solve's standard errors too small). With the scale estimated, the scale comes out
  // 9 within 25% and the accel 2 within 20%, on each of 10 tracks of 900 frames.
  const int n = 900;
  const double dt = 1 / 30.0, accel = 2;
  SmootherOptions options;
  options.noise = SmootherNoise::kLikelihood;
  options.estimate_measurement_scale = true;
  options.min_sigma_rad = 1e-4;
  for (unsigned seed = 0; seed < 10; ++seed) {
    Eigen::MatrixXd q(n, 1);
    q.col(0) = RandomWalkTrack(n, dt, accel, 0.006, 200 + seed);
    const std::vector<DofNoise> noise =
        EstimateSmootherNoise(dt, q, Eigen::MatrixXd::Constant(n, 1, 0.002), {false}, options);
    INFO("seed " << seed << ": accel " << noise[0].accel_sigma << ", scale "
                 << noise[0].measurement_scale);
    CHECK(noise[0].measurement_scale == Approx(9).epsilon(0.25));
    CHECK(noise[0].accel_sigma == Approx(accel).epsilon(0.2));
  }
}

TEST_CASE("tracker/innovation_likelihood_peaks_at_the_estimate", "[tracker]") {
  // The likelihood at the estimate is above that at 0.7x and 1.4x it, and the estimate is a
  // stationary point: the likelihood changes by less than 1e-3 at 1.001x.
  const int n = 600;
  const double dt = 1 / 60.0, se = 0.002;
  Eigen::MatrixXd q(n, 1);
  q.col(0) = RandomWalkTrack(n, dt, 5, se, 9);
  const Eigen::VectorXd sigma = Eigen::VectorXd::Constant(n, se);
  SmootherOptions options;
  options.noise = SmootherNoise::kLikelihood;
  options.min_sigma_rad = 1e-4;
  const double best = EstimateSmootherNoise(dt, q, sigma, {false}, options)[0].accel_sigma;
  auto likelihood = [&](double accel) {
    return InnovationLogLikelihood(dt, q.col(0), sigma, options.min_sigma_rad, 1, {accel, 1});
  };
  INFO("estimate " << best);
  CHECK(best == Approx(5).epsilon(0.2));
  CHECK(likelihood(best) > likelihood(0.7 * best));
  CHECK(likelihood(best) > likelihood(1.4 * best));
  CHECK(std::abs(likelihood(1.001 * best) - likelihood(best)) < 1e-3);
  CHECK(std::abs(likelihood(best / 1.001) - likelihood(best)) < 1e-3);
}

TEST_CASE("tracker/estimated_noise_smooths_as_given_and_draws_follow_it", "[tracker]") {
  // SmoothTrajectory with kLikelihood equals SmoothTrajectoryWith of the estimate; the noise draws
  // of a track are smoothed with its own estimate, not one estimated from the noise.
  const int n = 300;
  const double dt = 1 / 30.0;
  Eigen::MatrixXd q(n, 2), sigma = Eigen::MatrixXd::Constant(n, 2, 0.003);
  q.col(0) = RandomWalkTrack(n, dt, 1, 0.003, 4);
  q.col(1) = RandomWalkTrack(n, dt, 0.2, 0.003, 5);
  SmootherOptions options;
  options.noise = SmootherNoise::kLikelihood;
  const std::vector<bool> translation = {false, true};
  const std::vector<DofNoise> noise = EstimateSmootherNoise(dt, q, sigma, translation, options);
  Eigen::MatrixXd a, a_dot, b, b_dot;
  SmoothTrajectory(dt, q, sigma, translation, options, &a, &a_dot);
  SmoothTrajectoryWith(dt, q, sigma, translation, options, noise, &b, &b_dot);
  CHECK(a == b);
  CHECK(a_dot == b_dot);
  NoiseDrawOptions draws;
  draws.draws = 3;
  const std::vector<Eigen::MatrixXd> found =
      DrawVelocityNoise(dt, sigma, translation, options, noise, draws);
  // Another noise smooths the draws otherwise; the same noise repeats them.
  std::vector<DofNoise> other = noise;
  other[0].accel_sigma *= 4;
  CHECK(DrawVelocityNoise(dt, sigma, translation, options, other, draws)[1] != found[1]);
  CHECK(DrawVelocityNoise(dt, sigma, translation, options, noise, draws)[1] == found[1]);
}
