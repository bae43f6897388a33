#include "tracker/smoother.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace skiskill {

namespace {

// The constant-velocity model's transition and process noise for a step of dt and an accel sigma.
void Model(double dt, double accel, Eigen::Matrix2d* F, Eigen::Matrix2d* Q) {
  *F << 1, dt, 0, 1;
  *Q << dt * dt * dt / 3, dt * dt / 2, dt * dt / 2, dt;
  *Q *= accel * accel;
}

// The floor on a DOF's measurement standard error.
double FloorOf(const SmootherOptions& options, bool translation) {
  return translation ? options.min_sigma_m : options.min_sigma_rad;
}

// The measurement variance of frame i (frame 0: the given pose, known to the floor).
double MeasurementVariance(int i, double sigma, double floor, double strength,
                           const DofNoise& noise) {
  if (i == 0) return floor * floor;
  const double s = std::max(sigma, floor);
  return s * s * strength * noise.measurement_scale;
}

// Golden-section search for the maximum of f on [a, b] (log space), 30 steps.
template <typename F>
double GoldenMaximum(const F& f, double a, double b) {
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < 30; ++i) {
    if (fc > fd) {
      b = d, d = c, fd = fc;
      c = b - ratio * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + ratio * (b - a), fd = f(d);
    }
  }
  return fc > fd ? c : d;
}

// The maximum of the likelihood over log accel for a fixed measurement scale: the best of a log
// grid, refined by golden section between its neighbours. Returns {log accel, likelihood}.
template <typename F>
std::pair<double, double> BestLogAccel(const F& likelihood, double low, double high) {
  constexpr int kGrid = 41;
  std::vector<double> values(kGrid);
  int best = 0;
  for (int g = 0; g < kGrid; ++g) {
    values[g] = likelihood(low + (high - low) * g / (kGrid - 1));
    if (values[g] > values[best]) best = g;
  }
  const double step = (high - low) / (kGrid - 1);
  const double a = low + step * std::max(0, best - 1),
               b = low + step * std::min(kGrid - 1, best + 1);
  const double x = GoldenMaximum(likelihood, a, b);
  const double value = likelihood(x);
  if (value >= values[best]) return {x, value};
  return {low + step * best, values[best]};
}

}  // namespace

bool SmootherOptions::Check(std::string* why) const {
  // Beyond these the filter's variances overflow (a sigma of 1e100 made every value NaN).
  if (!(accel_sigma_rad >= 1e-3 && accel_sigma_rad <= 1e4 && accel_sigma_m >= 1e-3 &&
        accel_sigma_m <= 1e4))
    return *why = "accel sigmas must be in [0.001, 10000] (rad/s², m/s² per sqrt(Hz))", false;
  if (!(strength >= 1e-3 && strength <= 1e3))
    return *why = "smoothing strength must be in [0.001, 1000]", false;
  if (!(min_sigma_rad > 0 && min_sigma_m > 0))
    return *why = "minimum sigmas must be positive", false;
  if (!(min_accel_factor > 0 && min_accel_factor < max_accel_factor &&
        std::isfinite(max_accel_factor)))
    return *why = "the accel search range must satisfy 0 < min_accel_factor < max_accel_factor",
           false;
  if (!(max_measurement_scale >= 1 && std::isfinite(max_measurement_scale)))
    return *why = "max_measurement_scale must be >= 1", false;
  return true;
}

double InnovationLogLikelihood(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& sigma,
                               double floor, double strength, const DofNoise& noise) {
  const int n = static_cast<int>(q.size());
  Eigen::Matrix2d F, Q;
  Model(dt, noise.accel_sigma, &F, &Q);
  Eigen::Vector2d x(q[0], 0);
  Eigen::Matrix2d P;
  P << floor * floor, 0, 0, 1e4;
  double log_likelihood = 0;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      x = F * x;
      P = F * P * F.transpose() + Q;
    }
    const double innovation_variance =
        P(0, 0) + MeasurementVariance(i, sigma[i], floor, strength, noise);
    const double innovation = q[i] - x[0];
    if (i >= 2) {
      log_likelihood -= 0.5 * (std::log(2 * M_PI * innovation_variance) +
                               innovation * innovation / innovation_variance);
    }
    const Eigen::Vector2d gain = P.col(0) / innovation_variance;
    x += gain * innovation;
    P -= gain * P.row(0);
  }
  return log_likelihood;
}

std::vector<DofNoise> EstimateSmootherNoise(double dt, const Eigen::MatrixXd& q,
                                            const Eigen::MatrixXd& sigma,
                                            const std::vector<bool>& translation,
                                            const SmootherOptions& options) {
  const int dofs = static_cast<int>(q.cols());
  std::vector<DofNoise> noise(dofs);
  for (int d = 0; d < dofs; ++d) {
    noise[d].accel_sigma = translation[d] ? options.accel_sigma_m : options.accel_sigma_rad;
  }
  if (options.noise == SmootherNoise::kFixed || q.rows() < 8) return noise;
  for (int d = 0; d < dofs; ++d) {
    const double fixed = noise[d].accel_sigma, floor = FloorOf(options, translation[d]);
    const Eigen::VectorXd column = q.col(d), se = sigma.col(d);
    const double low = std::log(fixed * options.min_accel_factor),
                 high = std::log(fixed * options.max_accel_factor);
    auto best_for_scale = [&](double scale) {
      return BestLogAccel(
          [&](double log_accel) {
            return InnovationLogLikelihood(dt, column, se, floor, options.strength,
                                           {std::exp(log_accel), scale});
          },
          low, high);
    };
    if (!options.estimate_measurement_scale) {
      noise[d].accel_sigma = std::exp(best_for_scale(1.0).first);
      continue;
    }
    // A log grid of scales, then golden section on the scale between the best's neighbours (the
    // accel profiled out at each).
    constexpr int kScales = 13;
    const double scale_low = -std::log(options.max_measurement_scale),
                 scale_high = std::log(options.max_measurement_scale);
    const double step = (scale_high - scale_low) / (kScales - 1);
    int best = 0;
    std::vector<double> values(kScales);
    for (int g = 0; g < kScales; ++g) {
      values[g] = best_for_scale(std::exp(scale_low + step * g)).second;
      if (values[g] > values[best]) best = g;
    }
    const double log_scale =
        GoldenMaximum([&](double s) { return best_for_scale(std::exp(s)).second; },
                      scale_low + step * std::max(0, best - 1),
                      scale_low + step * std::min(kScales - 1, best + 1));
    const double chosen = best_for_scale(std::exp(log_scale)).second >= values[best]
                              ? log_scale
                              : scale_low + step * best;
    noise[d].measurement_scale = std::exp(chosen);
    noise[d].accel_sigma = std::exp(best_for_scale(noise[d].measurement_scale).first);
  }
  return noise;
}

void SmoothTrajectory(double dt, const Eigen::MatrixXd& q, const Eigen::MatrixXd& sigma,
                      const std::vector<bool>& translation, const SmootherOptions& options,
                      Eigen::MatrixXd* q_smooth, Eigen::MatrixXd* q_dot_smooth) {
  SmoothTrajectoryWith(dt, q, sigma, translation, options,
                       EstimateSmootherNoise(dt, q, sigma, translation, options), q_smooth,
                       q_dot_smooth);
}

void SmoothTrajectoryWith(double dt, const Eigen::MatrixXd& q, const Eigen::MatrixXd& sigma,
                          const std::vector<bool>& translation, const SmootherOptions& options,
                          const std::vector<DofNoise>& noise, Eigen::MatrixXd* q_smooth,
                          Eigen::MatrixXd* q_dot_smooth) {
  const int n = static_cast<int>(q.rows()), dofs = static_cast<int>(q.cols());
  q_smooth->resize(n, dofs);
  q_dot_smooth->resize(n, dofs);
  for (int d = 0; d < dofs; ++d) {
    const double floor = FloorOf(options, translation[d]);
    Eigen::Matrix2d F, Q;
    Model(dt, noise[d].accel_sigma, &F, &Q);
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
      const double innovation_variance =
          P(0, 0) + MeasurementVariance(i, sigma(i, d), floor, options.strength, noise[d]);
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
  // Above 100 the draws would be of a noise 100 x the solve's own: scores leave [0, 1].
  if (!(se_scale > 0 && se_scale <= 100)) return *why = "se_scale must be in (0, 100]", false;
  if (!(error_correlation >= 0 && error_correlation < 1))
    return *why = "error_correlation must be in [0, 1)", false;
  return true;
}

Eigen::MatrixXd SmoothedVelocityGain(double dt_s, const Eigen::MatrixXd& sigma,
                                     const std::vector<bool>& translation,
                                     const SmootherOptions& options,
                                     const std::vector<DofNoise>& noise,
                                     const std::vector<double>& frequencies_hz) {
  const int n = static_cast<int>(sigma.rows()), dofs = static_cast<int>(sigma.cols());
  if (n < 8) return {};
  Eigen::MatrixXd gain(static_cast<Eigen::Index>(frequencies_hz.size()), dofs);
  const int first = n / 4, last = n - n / 4;  // the middle half, [first, last)
  for (size_t j = 0; j < frequencies_hz.size(); ++j) {
    const double omega = 2 * M_PI * frequencies_hz[j];
    Eigen::MatrixXd q_cos(n, dofs), q_sin(n, dofs), smooth, v_cos, v_sin;
    for (int i = 0; i < n; ++i) {
      q_cos.row(i).setConstant(std::cos(omega * i * dt_s));
      q_sin.row(i).setConstant(std::sin(omega * i * dt_s));
    }
    SmoothTrajectoryWith(dt_s, q_cos, sigma, translation, options, noise, &smooth, &v_cos);
    SmoothTrajectoryWith(dt_s, q_sin, sigma, translation, options, noise, &smooth, &v_sin);
    for (int d = 0; d < dofs; ++d) {
      // The true derivative of cos + i sin is i omega (cos + i sin) = omega (-sin + i cos).
      std::complex<double> projection = 0;
      double norm = 0;
      for (int i = first; i < last; ++i) {
        const std::complex<double> truth(-omega * q_sin(i, d), omega * q_cos(i, d));
        projection += std::conj(truth) * std::complex<double>(v_cos(i, d), v_sin(i, d));
        norm += std::norm(truth);
      }
      gain(static_cast<Eigen::Index>(j), d) = norm > 0 ? std::abs(projection) / norm : 1.0;
    }
  }
  return gain;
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
                                               const std::vector<DofNoise>& noise,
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
  // A stationary unit-variance AR(1) per DOF, c_i = phi c_(i-1) + sqrt(1 - phi^2) xi_i, scaled by
  // se_scale x sigma / sqrt(1 - phi): its frame-to-frame change then has the standard deviation
  // se_scale x sigma x sqrt(2) whatever phi is. phi = 0 is white noise, draw for draw.
  const double phi = draw_options.error_correlation;
  const double innovation = std::sqrt(1 - phi * phi), stationary_scale = 1 / std::sqrt(1 - phi);
  for (int b = 0; b < draw_options.draws; ++b) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, dofs), e_smooth, e_dot;
    Eigen::VectorXd ar_state = Eigen::VectorXd::Zero(dofs);
    for (int i = 1; i < n; ++i) {
      for (int d = 0; d < dofs; ++d) {
        ar_state[d] = i == 1 ? normal() : phi * ar_state[d] + innovation * normal();
        e(i, d) = ar_state[d] * stationary_scale * draw_options.se_scale * sigma(i, d);
      }
    }
    SmoothTrajectoryWith(dt_s, e, sigma, translation, options, noise, &e_smooth, &e_dot);
    draws.push_back(std::move(e_dot));
  }
  return draws;
}

}  // namespace skiskill
