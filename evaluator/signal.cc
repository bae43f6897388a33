#include "evaluator/signal.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace skiskill {
namespace {

// Correlation of a[i] with b[i + lag] over their overlap.
std::optional<double> OverlapCorrelation(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                         int lag) {
  const int n = static_cast<int>(std::min(a.size(), b.size()));
  const int begin = std::max(0, -lag), end = std::min(n, n - lag);
  if (end - begin < 3) return std::nullopt;
  return PearsonCorrelation(a.segment(begin, end - begin), b.segment(begin + lag, end - begin));
}

// Offset of the vertex of the parabola through (-1, y0), (0, y1), (1, y2).
double ParabolaVertex(double y0, double y1, double y2) {
  const double denominator = y0 - 2 * y1 + y2;
  return std::abs(denominator) < 1e-15 ? 0.0 : std::clamp(0.5 * (y0 - y2) / denominator, -0.5, 0.5);
}

// Catmull-Rom interpolation of x at fractional index s (clamped at the ends).
double Cubic(const Eigen::VectorXd& x, double s) {
  const int n = static_cast<int>(x.size());
  const int i = std::clamp(static_cast<int>(std::floor(s)), 0, n - 2);
  const double u = s - i;
  auto at = [&](int k) { return x[std::clamp(k, 0, n - 1)]; };
  const double p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
  return 0.5 * (2 * p1 + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u * u +
                (-p0 + 3 * p1 - 3 * p2 + p3) * u * u * u);
}

// In-place radix-2 FFT (size a power of two), forward: X_k = sum_j x_j exp(-2 pi i j k / n), on
// separate real and imaginary arrays (std::complex multiplication pays for NaN-safe semantics).
void Fft(std::vector<double>* re, std::vector<double>* im) {
  double* a = re->data();
  double* b = im->data();
  const int n = static_cast<int>(re->size());
  for (int i = 1, j = 0; i < n; ++i) {
    int bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(a[i], a[j]);
      std::swap(b[i], b[j]);
    }
  }
  // Twiddle factors, kept per thread for the last size used (the evaluator uses one size a run).
  thread_local std::vector<double> cos_table, sin_table;
  if (static_cast<int>(cos_table.size()) != n / 2) {
    cos_table.resize(n / 2);
    sin_table.resize(n / 2);
    for (int k = 0; k < n / 2; ++k) {
      cos_table[k] = std::cos(2 * std::numbers::pi * k / n);
      sin_table[k] = -std::sin(2 * std::numbers::pi * k / n);
    }
  }
  for (int length = 2; length <= n; length <<= 1) {
    const int half = length / 2, table_step = n / length;
    for (int start = 0; start < n; start += length) {
      for (int k = 0; k < half; ++k) {
        const double wr = cos_table[k * table_step], wi = sin_table[k * table_step];
        const int top = start + k, bottom = top + half;
        const double odd_re = a[bottom] * wr - b[bottom] * wi,
                     odd_im = a[bottom] * wi + b[bottom] * wr;
        a[bottom] = a[top] - odd_re;
        b[bottom] = b[top] - odd_im;
        a[top] += odd_re;
        b[top] += odd_im;
      }
    }
  }
}

}  // namespace

std::optional<double> PearsonCorrelation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size() || a.size() < 2) return std::nullopt;
  const Eigen::ArrayXd da = a.array() - a.mean(), db = b.array() - b.mean();
  const double saa = (da * da).sum(), sbb = (db * db).sum();
  // Constant within rounding: relative to the magnitude of the values.
  const double scale_a = std::max(1e-300, a.cwiseAbs().maxCoeff()),
               scale_b = std::max(1e-300, b.cwiseAbs().maxCoeff());
  if (saa <= 1e-24 * scale_a * scale_a * a.size() || sbb <= 1e-24 * scale_b * scale_b * b.size())
    return std::nullopt;
  return std::clamp((da * db).sum() / std::sqrt(saa * sbb), -1.0, 1.0);
}

std::optional<LaggedCorrelation> MaxCrossCorrelation(const Eigen::VectorXd& a,
                                                     const Eigen::VectorXd& b,
                                                     int max_lag_samples) {
  std::optional<LaggedCorrelation> best;
  std::vector<double> values(2 * max_lag_samples + 1, -2.0);
  for (int lag = -max_lag_samples; lag <= max_lag_samples; ++lag) {
    const std::optional<double> r = OverlapCorrelation(a, b, lag);
    if (!r) continue;
    values[lag + max_lag_samples] = *r;
    if (!best || *r > best->correlation) best = LaggedCorrelation{*r, double(lag)};
  }
  if (!best) return best;
  const int k = static_cast<int>(best->lag_samples) + max_lag_samples;
  if (k > 0 && k + 1 < static_cast<int>(values.size()) && values[k - 1] > -2 &&
      values[k + 1] > -2) {
    best->lag_samples += ParabolaVertex(values[k - 1], values[k], values[k + 1]);
  }
  return best;
}

std::optional<double> PeriodogramPeriodSamples(const Eigen::VectorXd& x) {
  const int n = static_cast<int>(x.size());
  if (n < 8) return std::nullopt;
  int nfft = 1;
  while (nfft < n) nfft <<= 1;
  nfft *= 8;
  std::vector<double> re(nfft, 0.0), im(nfft, 0.0);
  const double mean = x.mean();
  for (int j = 0; j < n; ++j)
    re[j] = (x[j] - mean) * 0.5 * (1 - std::cos(2 * std::numbers::pi * j / (n - 1)));
  Fft(&re, &im);
  const int k_min = std::max(1, static_cast<int>(std::ceil(double(nfft) / n))),
            k_max = std::min(nfft / 2 - 1, static_cast<int>(std::floor(nfft / 2.5)));
  std::vector<double> power(nfft / 2 + 1);
  for (int k = 0; k <= nfft / 2; ++k) power[k] = re[k] * re[k] + im[k] * im[k];
  int best = -1;
  for (int k = k_min; k <= k_max; ++k) {
    if (best < 0 || power[k] > power[best]) best = k;
  }
  if (best < 0 || power[best] <= 0) return std::nullopt;
  double k = best;
  if (best > 0 && power[best - 1] > 0 && power[best + 1] > 0) {
    k +=
        ParabolaVertex(std::log(power[best - 1]), std::log(power[best]), std::log(power[best + 1]));
  }
  return nfft / k;
}

std::optional<PeriodEstimate> EstimatePeriod(const Eigen::VectorXd& x,
                                             const PeriodOptions& options) {
  const int n = static_cast<int>(x.size());
  if (n < 8) return std::nullopt;
  const int max_lag = n - std::max(6, n / 8);  // keep some overlap to correlate
  std::vector<double> r(max_lag + 2, 0.0);
  for (int lag = 0; lag <= max_lag + 1 && lag < n - 2; ++lag)
    r[lag] = OverlapCorrelation(x, x, lag).value_or(0.0);
  int lag = 1;
  while (lag <= max_lag && r[lag] >= 0) ++lag;  // past the first zero crossing
  // Every local maximum beyond it: harmonics and hesitations raise small early peaks, multiples
  // of the period raise peaks as high as the period's.
  std::vector<int> peaks;
  for (; lag <= max_lag; ++lag) {
    if (r[lag] > r[lag - 1] && r[lag] >= r[lag + 1]) peaks.push_back(lag);
  }
  if (peaks.empty()) return std::nullopt;
  const int highest =
      *std::max_element(peaks.begin(), peaks.end(), [&](int a, int b) { return r[a] < r[b]; });
  if (r[highest] < options.min_peak_correlation) return std::nullopt;
  const double floor =
      std::max(options.min_peak_correlation, r[highest] - options.near_peak_tolerance);
  int chosen = highest;
  for (int peak : peaks) {
    if (r[peak] >= floor) {
      chosen = peak;
      break;
    }
  }
  PeriodEstimate estimate;
  const std::optional<double> spectral = PeriodogramPeriodSamples(x);
  if (spectral) {
    estimate.spectral_samples = *spectral;
    // The periodogram's period, if the autocorrelation has a peak there (a lower one than the
    // tolerance admits) and the chosen lag is a multiple of it, is the fundamental.
    for (int peak : peaks) {
      if (peak >= chosen) break;
      const double multiple = double(chosen) / peak;
      if (std::abs(peak - *spectral) <= options.spectral_agreement * *spectral &&
          r[peak] >= options.min_peak_correlation && multiple >= 1.5 &&
          std::abs(multiple - std::round(multiple)) < 0.15) {
        chosen = peak;
        break;
      }
    }
  }
  estimate.highest_peak = chosen == highest;
  const double offset = ParabolaVertex(r[chosen - 1], r[chosen], r[chosen + 1]);
  estimate.samples = chosen + offset;
  estimate.confidence = std::min(1.0, r[chosen] - 0.25 * (r[chosen - 1] - r[chosen + 1]) * offset);
  estimate.spectral_agrees = spectral && std::abs(*spectral - estimate.samples) <=
                                             options.spectral_agreement * estimate.samples;
  return estimate;
}

std::optional<double> EstimatePeriodSamples(const Eigen::VectorXd& x, double min_peak_correlation) {
  PeriodOptions options;
  options.min_peak_correlation = min_peak_correlation;
  const std::optional<PeriodEstimate> estimate = EstimatePeriod(x, options);
  return estimate ? std::optional<double>(estimate->samples) : std::nullopt;
}

std::vector<PeriodSegment> SegmentPeriods(const Eigen::VectorXd& x, double period_samples,
                                          double hysteresis, double min_share, double max_share) {
  const int n = static_cast<int>(x.size());
  std::vector<PeriodSegment> segments;
  if (n < 3 || period_samples <= 0) return segments;
  // A zero-phase Gaussian low-pass (sigma P/8: harmonic k kept by exp(-(pi k / 4)^2 / 2), the
  // fundamental 0.73, the 3rd 0.06, the 5th 4e-4) so that harmonics add no crossings and do not
  // move them; weights renormalised where the kernel passes an end.
  const double sigma = period_samples / 8;
  const int half_width = static_cast<int>(std::ceil(3 * sigma));
  Eigen::ArrayXd smooth(n);
  for (int i = 0; i < n; ++i) {
    double sum = 0, weight = 0;
    for (int j = std::max(0, i - half_width); j <= std::min(n - 1, i + half_width); ++j) {
      const double w = std::exp(-0.5 * (j - i) * (j - i) / (sigma * sigma));
      sum += w * x[j];
      weight += w;
    }
    smooth[i] = sum / weight;
  }
  const Eigen::ArrayXd centred = smooth - smooth.mean();
  const double rms = std::sqrt(centred.square().mean());
  if (!(rms > 0) || !std::isfinite(rms)) return segments;
  const double threshold = hysteresis * rms;
  std::vector<double> crossings;
  int state = 0;  // -1 below -threshold last, +1 above +threshold last, 0 neither yet
  int last_nonpositive = -1;
  for (int i = 0; i < n; ++i) {
    if (centred[i] <= 0) last_nonpositive = i;
    if (centred[i] < -threshold) {
      state = -1;
    } else if (centred[i] > threshold) {
      if (state == -1 && last_nonpositive >= 0 && last_nonpositive + 1 < n) {
        const double a = centred[last_nonpositive], b = centred[last_nonpositive + 1];
        crossings.push_back(last_nonpositive + (b > a ? -a / (b - a) : 0.0));
      }
      state = 1;
    }
  }
  // Where the series itself crosses zero just once within P/8 of a crossing of the low-passed
  // one (a smooth series), its own crossing is taken: the low-pass, renormalised near the ends,
  // moves crossings there by a fraction of a sample, and eq. 11 is sensitive to that.
  const Eigen::ArrayXd raw = x.array() - x.mean();
  for (double& crossing : crossings) {
    int found = 0;
    double at = crossing;
    for (int i = std::max(0, static_cast<int>(std::floor(crossing - period_samples / 8)));
         i + 1 < n && i <= crossing + period_samples / 8; ++i) {
      if (raw[i] <= 0 && raw[i + 1] > 0) {
        const double position = i - raw[i] / (raw[i + 1] - raw[i]);
        if (std::abs(position - crossing) <= period_samples / 8) {
          ++found;
          at = position;
        }
      }
    }
    if (found == 1) crossing = at;
  }
  for (size_t i = 0; i + 1 < crossings.size(); ++i) {
    const double length = crossings[i + 1] - crossings[i];
    if (length >= min_share * period_samples && length <= max_share * period_samples)
      segments.push_back({crossings[i], length});
  }
  return segments;
}

Eigen::VectorXcd HalfComplexSpectrum(const Eigen::VectorXd& x, int k_max) {
  const int n = static_cast<int>(x.size());
  Eigen::VectorXcd s(k_max + 1);
  for (int k = 0; k <= k_max; ++k) {
    // sum_j x_j exp(i 2 pi k j / n) by rotating a unit phasor: a_k its real part, b_k its
    // imaginary.
    const double step_re = std::cos(2 * std::numbers::pi * k / n),
                 step_im = std::sin(2 * std::numbers::pi * k / n);
    double phasor_re = 1, phasor_im = 0, sum_re = 0, sum_im = 0;
    for (int j = 0; j < n; ++j) {
      sum_re += x[j] * phasor_re;
      sum_im += x[j] * phasor_im;
      const double next_re = phasor_re * step_re - phasor_im * step_im;
      phasor_im = phasor_re * step_im + phasor_im * step_re;
      phasor_re = next_re;
    }
    s[k] = std::complex<double>(sum_re, sum_im) * (1.0 / n);
  }
  return s;
}

Eigen::VectorXd HalfAmplitudeSpectrum(const Eigen::VectorXd& x, int k_max) {
  return HalfComplexSpectrum(x, k_max).cwiseAbs();
}

std::optional<double> MainComponentRatio(const Eigen::VectorXd& period, int threshold) {
  const int k_max = static_cast<int>(period.size()) / 2;
  if (k_max < threshold) return std::nullopt;
  // The mean only moves S_0, which is excluded; removing it first makes a constant exactly zero.
  const Eigen::VectorXd centred = period.array() - period.mean();
  const Eigen::VectorXd s = HalfAmplitudeSpectrum(centred, k_max);
  const double total = s.tail(k_max).sum();
  if (total <= 1e-12 * std::max(1e-300, period.cwiseAbs().maxCoeff())) return std::nullopt;
  return s.segment(1, threshold).sum() / total;
}

std::optional<double> ResampledMainComponentRatio(const Eigen::VectorXd& x, double start,
                                                  double period_samples, int resampled,
                                                  int max_order, int threshold) {
  const double last =
      start + period_samples * (resampled - 1) / resampled;  // last resampled position
  if (start < 0 || last > x.size() - 1 + 1e-9 || max_order < threshold ||
      resampled < 2 * max_order + 1) {
    return std::nullopt;
  }
  Eigen::VectorXd y(resampled);
  for (int j = 0; j < resampled; ++j) y[j] = Cubic(x, start + period_samples * j / resampled);
  const Eigen::VectorXd s = HalfAmplitudeSpectrum((y.array() - y.mean()).matrix(), max_order);
  const double total = s.tail(max_order).sum();
  if (total <= 1e-12 * std::max(1e-300, y.cwiseAbs().maxCoeff())) return std::nullopt;
  return s.segment(1, threshold).sum() / total;
}

std::optional<double> Sparc(const Eigen::VectorXd& velocity, double fs_hz, double fc_hz,
                            double amp_threshold, int pad_level) {
  const int n = static_cast<int>(velocity.size());
  if (n < 2 || velocity.cwiseAbs().maxCoeff() <= 0) return std::nullopt;
  const int nfft = 1 << (static_cast<int>(std::ceil(std::log2(n))) + pad_level);
  // Magnitude spectrum on [0, fs/2] (a real series' spectrum is symmetric, so its maximum is here).
  const int half = nfft / 2;
  std::vector<double> re(nfft, 0.0), im(nfft, 0.0);
  for (int j = 0; j < n; ++j) re[j] = velocity[j];
  Fft(&re, &im);
  std::vector<double> magnitude(half + 1);
  for (int k = 0; k <= half; ++k) magnitude[k] = std::sqrt(re[k] * re[k] + im[k] * im[k]);
  const double peak = *std::max_element(magnitude.begin(), magnitude.end());
  if (peak <= 0) return std::nullopt;
  const double df = fs_hz / nfft;
  int last_below_cut = 0;
  while (last_below_cut + 1 <= half && (last_below_cut + 1) * df <= fc_hz) ++last_below_cut;
  int first = -1, last = -1;
  for (int k = 0; k <= last_below_cut; ++k) {
    if (magnitude[k] / peak >= amp_threshold) {
      if (first < 0) first = k;
      last = k;
    }
  }
  if (first < 0 || last <= first) return std::nullopt;
  const double span = (last - first) * df;
  double length = 0;
  for (int k = first; k < last; ++k) {
    const double d_f = df / span, d_m = (magnitude[k + 1] - magnitude[k]) / peak;
    length += std::sqrt(d_f * d_f + d_m * d_m);
  }
  return -length;
}

std::optional<double> LogDimensionlessJerk(const Eigen::VectorXd& v, double fs_hz) {
  const int n = static_cast<int>(v.size());
  const double peak = n > 0 ? v.cwiseAbs().maxCoeff() : 0.0;
  if (n < 3 || peak <= 0) return std::nullopt;
  const double dt = 1.0 / fs_hz, duration = n * dt;
  double sum = 0;
  for (int i = 0; i + 2 < n; ++i) {
    const double jerk = (v[i + 2] - 2 * v[i + 1] + v[i]) / (dt * dt);
    sum += jerk * jerk;
  }
  const double dimensionless = std::pow(duration, 3) / (peak * peak) * sum * dt;
  if (dimensionless <= 0) return std::nullopt;
  return -std::log(dimensionless);
}

}  // namespace skiskill
