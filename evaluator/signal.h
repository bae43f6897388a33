// The numerical kernels behind the skill scores: correlation, period estimation, the paper's
// main-component ratio, and the published smoothness measures SPARC and LDLJ. Each is a plain
// function of sampled series; the evaluator composes them.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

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

struct PeriodOptions {
  // An autocorrelation peak lower than this (correlation, unitless) is no period.
  double min_peak_correlation = 0.3;
  // Sub-harmonic check (correlation, unitless): the smallest lag whose autocorrelation peak is
  // within this of the highest peak is the period (a periodic series' peaks at 2T, 3T.. are as
  // high as the one at T, and which is highest is chance).
  double near_peak_tolerance = 0.15;
  // Share of the period (unitless) within which the periodogram's period agrees.
  double spectral_agreement = 0.2;
};

struct PeriodEstimate {
  double samples = 0;        // the period, samples (parabola-refined)
  double confidence = 0;     // the autocorrelation (normalised over the overlap) at that lag, <= 1
  bool highest_peak = true;  // false: a lower, earlier peak was taken over the highest (2T, 3T..)
  double spectral_samples = 0;   // the periodogram's period, samples (0: none found)
  bool spectral_agrees = false;  // within PeriodOptions::spectral_agreement of `samples`
};

// The fundamental period of a roughly periodic series, in samples. The autocorrelation r(lag) is
// the Pearson correlation of x[i] and x[i + lag] over their overlap, for lags that keep at least
// max(6, n/8) samples of overlap (so a clip needs about 1.15 periods). Candidates are its local
// maxima after it first falls below zero; the period is the smallest-lag candidate within
// near_peak_tolerance of the highest one. An earlier candidate still is taken when the periodogram
// puts the period within spectral_agreement of it, its r reaches min_peak_correlation, and the lag
// chosen is a multiple of it (2, 3.. within 0.15). The lag is refined by a parabola. nullopt when
// no candidate reaches min_peak_correlation (less than one period, or no periodic motion).
std::optional<PeriodEstimate> EstimatePeriod(const Eigen::VectorXd& x,
                                             const PeriodOptions& options = {});
// EstimatePeriod(x).samples, with the given peak threshold.
std::optional<double> EstimatePeriodSamples(const Eigen::VectorXd& x,
                                            double min_peak_correlation = 0.3);

// The period of highest power of the periodogram of x (mean removed, Hann window, zero-padded to
// 8x the next power of two), refined by a parabola in log power; periods from 2.5 samples to n.
std::optional<double> PeriodogramPeriodSamples(const Eigen::VectorXd& x);

// One complete period of a series: [start, start + length) in (fractional) samples.
struct PeriodSegment {
  double start = 0;
  double length = 0;
};

// The complete periods of a roughly periodic series whose period is near period_samples: the
// intervals between successive upward zero crossings of x, low-passed (a zero-phase Gaussian of
// sigma period_samples / 8, so that harmonics add or move no crossing) and less its mean. A
// crossing counts only once the low-passed series has risen past +hysteresis x RMS from below
// -hysteresis x RMS (a Schmitt trigger, so tremor near zero adds none); it lies at the last sign
// change before, linearly interpolated, or, where x less its mean crosses zero upward just once
// within period_samples / 8 of that, at x's own crossing (the low-pass, renormalised at the ends,
// moves crossings there). Intervals outside [min_share, max_share] x period_samples (a start-up
// transient, a missed turn) are left out. Periods may differ in length (the speed drifts). Partial
// periods at either end are never returned.
std::vector<PeriodSegment> SegmentPeriods(const Eigen::VectorXd& x, double period_samples,
                                          double hysteresis = 0.25, double min_share = 0.6,
                                          double max_share = 1.5);

// S_k = sqrt(a_k² + b_k²) / 2 of eqs. 8-10 for k = 0 .. k_max over the n samples given.
Eigen::VectorXd HalfAmplitudeSpectrum(const Eigen::VectorXd& period, int k_max);
// (a_k + i b_k) / 2, whose magnitude is S_k: what a sum of series adds harmonic by harmonic.
Eigen::VectorXcd HalfComplexSpectrum(const Eigen::VectorXd& period, int k_max);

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
