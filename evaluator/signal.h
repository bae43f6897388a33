// The numerical kernels behind the skill scores: correlation, period estimation, the paper's
// main-component ratio, and the published smoothness measures SPARC and LDLJ. Each is a plain
// function of sampled series; the evaluator composes them.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace skiskill {

// Pearson correlation (eq. 7). nullopt when either series is constant (correlation undefined).
std::optional<double> PearsonCorrelation(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

// The largest normalised cross-correlation corr(a(t), b(t + lag)) over |lag| <= max_lag_samples,
// and that lag refined below a sample by a parabola (positive: b lags a).
struct LaggedCorrelation {
  double correlation = 0;
  double lag_samples = 0;
};
std::optional<LaggedCorrelation> MaxCrossCorrelation(const Eigen::VectorXd& a,
                                                     const Eigen::VectorXd& b, int max_lag_samples);

// The period of a roughly periodic series, in samples: the highest autocorrelation peak after the
// autocorrelation first falls below zero, refined by a parabola through the peak and its
// neighbours. nullopt when there is no such peak (less than one period, or no periodic motion),
// or its correlation is under min_peak_correlation.
std::optional<double> EstimatePeriodSamples(const Eigen::VectorXd& x,
                                            double min_peak_correlation = 0.3);

// S_k = sqrt(a_k² + b_k²) / 2 of eqs. 8-10 for k = 0 .. k_max over the n samples given.
Eigen::VectorXd HalfAmplitudeSpectrum(const Eigen::VectorXd& period, int k_max);

// The paper's main-component ratio (eq. 11) over one period of n samples:
// (S_1 + ... + S_threshold) / (S_1 + ... + S_floor(n/2)). The DC term S_0 is excluded; the sum runs
// to the Nyquist frequency. nullopt for a constant period (no motion).
std::optional<double> MainComponentRatio(const Eigen::VectorXd& period, int threshold = 3);

// Frame-rate-independent variant: the period (of period_samples, not necessarily whole, starting at
// `start`) is resampled by cubic interpolation to `resampled` points, and harmonics are counted to
// `max_order`: (S_1 + ... + S_threshold) / (S_1 + ... + S_max_order).
std::optional<double> ResampledMainComponentRatio(const Eigen::VectorXd& x, double start,
                                                  double period_samples, int resampled = 64,
                                                  int max_order = 10, int threshold = 3);

// SPARC (Balasubramanian et al. 2015) of a velocity profile sampled at fs Hz: the arc length of the
// normalised, zero-padded magnitude spectrum up to fc Hz, cut where it falls below amp_threshold.
std::optional<double> Sparc(const Eigen::VectorXd& velocity, double fs_hz, double fc_hz = 10.0,
                            double amp_threshold = 0.05, int pad_level = 4);

// Log dimensionless jerk of a velocity profile: -ln(|dur³ / peak² · Σ jerk² · dt|).
std::optional<double> LogDimensionlessJerk(const Eigen::VectorXd& velocity, double fs_hz);

}  // namespace skiskill
