#include "evaluator/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <unsupported/Eigen/FFT>

#include "common/dof.h"
#include "evaluator/signal.h"

namespace skiskill {
namespace {

// Linear interpolation between order statistics (type 7) of sorted values, p in [0, 1].
double Quantile(const std::vector<double>& sorted, double p) {
  const double position = p * (static_cast<double>(sorted.size()) - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - below) * (sorted[above] - sorted[below]);
}

// Sample covariance (population normalisation) of two series of equal length.
double Covariance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return ((a.array() - a.mean()) * (b.array() - b.mean())).mean();
}

// What the noise adds to the scores' inputs.
struct NoisePower {
  // [motion][period]: E[S_k²] per harmonic k = 0 .. floor(n/2), the mean over the draws, and each
  // draw's spectrum (a_k + i b_k) / 2.
  std::array<std::vector<Eigen::VectorXd>, 11> power;
  std::array<std::vector<std::vector<Eigen::VectorXcd>>, 11> spectra;
  // Per leg pair: the noise's variance of right, of left, and their covariance.
  std::array<std::array<double, 3>, 4> legs{};
};

// NoisePower::legs: the mean over the draws of each leg pair's (co)variances.
void MeasureLegNoise(const std::vector<Eigen::MatrixXd>& draws, NoisePower* noise) {
  const double share = 1.0 / static_cast<double>(draws.size());
  for (int i = 0; i < 4; ++i) {
    const int right = DofIndexOrDie(kLegPairs[i].right), left = DofIndexOrDie(kLegPairs[i].left);
    noise->legs[i] = {};
    for (const Eigen::MatrixXd& draw : draws) {
      const Eigen::VectorXd r = draw.col(right), l = draw.col(left);
      noise->legs[i][0] += share * Covariance(r, r);
      noise->legs[i][1] += share * Covariance(l, l);
      noise->legs[i][2] += share * Covariance(r, l);
    }
  }
}

NoisePower MeasureNoise(const std::vector<Eigen::MatrixXd>& draws,
                        const std::vector<FramePeriod>& periods) {
  NoisePower noise;
  const double share = 1.0 / static_cast<double>(draws.size());
  for (int m = 0; m < 11; ++m) {
    const int column = DofIndexOrDie(kSmoothnessMotions[m]);
    for (const FramePeriod& period : periods) {
      Eigen::VectorXd power = Eigen::VectorXd::Zero(period.length / 2 + 1);
      std::vector<Eigen::VectorXcd> spectra;
      for (const Eigen::MatrixXd& draw : draws) {
        spectra.push_back(HalfComplexSpectrum(draw.col(column).segment(period.start, period.length),
                                              period.length / 2));
        power += share * spectra.back().cwiseAbs2();
      }
      noise.power[m].push_back(power);
      noise.spectra[m].push_back(std::move(spectra));
    }
  }
  MeasureLegNoise(draws, &noise);
  return noise;
}

std::optional<double> DebiasedLegs(const Eigen::MatrixXd& velocity, const NoisePower& noise,
                                   int pair, double times) {
  const std::array<double, 3>& n = noise.legs[pair];
  return DebiasedCorrelation(velocity.col(DofIndexOrDie(kLegPairs[pair].right)),
                             velocity.col(DofIndexOrDie(kLegPairs[pair].left)), times * n[0],
                             times * n[1], times * n[2]);
}

// Whether harmonic k's neighbourhood holds more than the noise (UncertaintyOptions::
// noise_band_z): the excess power Σ_j excess_j over the harmonics above the threshold within
// band_half_width of k against z standard deviations of that sum under the noise alone,
// sqrt(Σ_j variance_j) (a noise-only harmonic's power is exponential, of variance N²).
bool BandHoldsMoreThanNoise(const Eigen::VectorXd& excess, const Eigen::VectorXd& variance,
                            Eigen::Index k, int threshold, int band_half_width, double band_z) {
  double sum = 0, sum_variance = 0;
  const Eigen::Index from = std::max<Eigen::Index>(threshold + 1, k - band_half_width);
  for (Eigen::Index j = from; j <= std::min(excess.size() - 1, k + band_half_width); ++j) {
    sum += excess[j];
    sum_variance += variance[j];
  }
  return sum > band_z * std::sqrt(sum_variance);
}

// DebiasedMainComponentRatio's amplitudes: S_k at and below the threshold, S'_k above it.
Eigen::VectorXd DebiasedAmplitudes(const Eigen::VectorXd& spectrum,
                                   const Eigen::VectorXd& noise_power, int threshold, double gate,
                                   int band_half_width, double band_z) {
  const Eigen::VectorXd excess = spectrum.cwiseAbs2() - noise_power;
  const Eigen::VectorXd variance = noise_power.cwiseAbs2();
  Eigen::VectorXd kept = spectrum;
  for (Eigen::Index k = threshold + 1; k < spectrum.size(); ++k) {
    const bool band = band_half_width < 0 || BandHoldsMoreThanNoise(excess, variance, k, threshold,
                                                                    band_half_width, band_z);
    kept[k] = spectrum[k] * spectrum[k] > gate * noise_power[k] && band
                  ? std::sqrt(std::max(0.0, excess[k]))
                  : 0.0;
  }
  return kept;
}

// PooledDebiasedMainComponentRatios' amplitudes, per period: harmonic k above the threshold is
// decided once by the neighbourhood test on the excess power and the noise's variance summed over
// the periods (those long enough to hold it), and kept at sqrt(max(0, S_k² − N_k)) in each.
std::vector<Eigen::VectorXd> PooledAmplitudes(const std::vector<Eigen::VectorXd>& spectra,
                                              const std::vector<Eigen::VectorXd>& noise,
                                              int threshold, int band_half_width, double band_z) {
  Eigen::Index longest = 0;
  for (const Eigen::VectorXd& spectrum : spectra) longest = std::max(longest, spectrum.size());
  Eigen::VectorXd excess = Eigen::VectorXd::Zero(longest), variance = excess;
  for (size_t p = 0; p < spectra.size(); ++p) {
    const Eigen::Index n = spectra[p].size();
    excess.head(n) += spectra[p].cwiseAbs2() - noise[p];
    variance.head(n) += noise[p].cwiseAbs2();
  }
  std::vector<Eigen::VectorXd> kept = spectra;
  for (Eigen::Index k = threshold + 1; k < longest; ++k) {
    const bool keep =
        BandHoldsMoreThanNoise(excess, variance, k, threshold, band_half_width, band_z);
    for (size_t p = 0; p < spectra.size(); ++p) {
      if (k >= kept[p].size()) continue;
      const double power = spectra[p][k] * spectra[p][k] - noise[p][k];
      kept[p][k] = keep ? std::sqrt(std::max(0.0, power)) : 0.0;
    }
  }
  return kept;
}

// Eq. 11 of DebiasedAmplitudes' output: Σ_{k≤threshold} / Σ_{k≥1}; nullopt when the main
// components are all zero.
std::optional<double> RatioOfKept(const Eigen::VectorXd& kept, int threshold) {
  double main = 0, rest = 0;
  for (Eigen::Index k = 1; k < kept.size(); ++k) (k <= threshold ? main : rest) += kept[k];
  if (!(main > 0) || !std::isfinite(main + rest)) return std::nullopt;
  return main / (main + rest);
}

// `spectrum` (of amplitudes `amplitude`) with each harmonic above the threshold shrunk to its
// de-biased amplitude `kept` (DebiasedAmplitudes), its phase kept.
Eigen::VectorXcd Shrunk(const Eigen::VectorXcd& spectrum, const Eigen::VectorXd& amplitude,
                        const Eigen::VectorXd& kept, int threshold) {
  Eigen::VectorXcd shrunk = spectrum;
  for (Eigen::Index k = threshold + 1; k < spectrum.size(); ++k)
    shrunk[k] *= amplitude[k] > 0 ? kept[k] / amplitude[k] : 0.0;
  return shrunk;
}

// *value less the median of the errors `of` picks (those not null), clamped to [lowest, 1].
template <typename Pick>
void TakeOffMedianError(std::optional<double>* value, const std::vector<ComponentScores>& errors,
                        const Pick& of, double lowest) {
  std::vector<double> picked;
  for (const ComponentScores& e : errors) {
    if (const std::optional<double> error = of(e)) picked.push_back(*error);
  }
  if (*value && !picked.empty()) *value = std::clamp(**value - MedianOf(picked), lowest, 1.0);
}

// Undoes `gain` in the noise's eq. 11 inputs of one motion (velocity column `column`): for each
// period, of length L, each harmonic k >= 1 of each draw's spectrum is divided by
// max(gain.At(column, k / L), min_gain) and the mean power by its square. Returns those
// reciprocal gains per period (1 at k = 0), for the velocity's own spectrum.
std::vector<Eigen::VectorXd> DeAttenuate(const VelocityGain& gain, double min_gain,
                                         const std::vector<FramePeriod>& periods, int column,
                                         std::vector<Eigen::VectorXd>* power,
                                         std::vector<std::vector<Eigen::VectorXcd>>* spectra) {
  std::vector<Eigen::VectorXd> inverse_gains;
  for (size_t p = 0; p < periods.size(); ++p) {
    Eigen::VectorXd inverse = Eigen::VectorXd::Ones(periods[p].length / 2 + 1);
    for (Eigen::Index k = 1; k < inverse.size(); ++k) {
      inverse[k] =
          1 / std::max(gain.At(column, static_cast<double>(k) / periods[p].length), min_gain);
    }
    (*power)[p].array() *= inverse.array().square();
    for (Eigen::VectorXcd& spectrum : (*spectra)[p]) spectrum.array() *= inverse.array();
    inverse_gains.push_back(std::move(inverse));
  }
  return inverse_gains;
}

// The leg columns of `velocity` with `gain` undone over the whole clip, for eq. 7: each column,
// mirrored to 2n frames so that its ends meet without a jump, has DFT bin k >= 1 divided by
// max(gain.At(column, f_k), min_gain) (f_k = min(k, 2n − k) / 2n cycles per frame), and keeps its
// first n frames. The other columns are left as they are.
Eigen::MatrixXd LegsWithGainUndone(const Eigen::MatrixXd& velocity, const VelocityGain& gain,
                                   double min_gain) {
  Eigen::MatrixXd undone = velocity;
  const Eigen::Index n = velocity.rows();
  if (n < 2) return undone;
  const Eigen::Index n2 = 2 * n;
  Eigen::FFT<double> fft;
  std::vector<double> mirrored(n2), filtered;
  std::vector<std::complex<double>> spectrum;
  for (const LegPair& pair : kLegPairs) {
    for (const std::string_view dof : {pair.right, pair.left}) {
      const int column = DofIndexOrDie(dof);
      for (Eigen::Index t = 0; t < n; ++t) mirrored[t] = mirrored[n2 - 1 - t] = velocity(t, column);
      fft.fwd(spectrum, mirrored);
      for (Eigen::Index k = 1; k < n2; ++k) {
        const double f = static_cast<double>(std::min(k, n2 - k)) / n2;
        spectrum[k] /= std::max(gain.At(column, f), min_gain);
      }
      fft.inv(filtered, spectrum);
      for (Eigen::Index t = 0; t < n; ++t) undone(t, column) = filtered[t];
    }
  }
  return undone;
}

}  // namespace

double VelocityGain::At(int dof, double f) const {
  if (cycles_per_frame.empty()) return 1;
  if (f <= cycles_per_frame.front()) {  // linear from (0, 1): a slow motion loses nothing
    const double share = std::max(f, 0.0) / cycles_per_frame.front();
    return 1 + share * (gain(0, dof) - 1);
  }
  const auto above = std::lower_bound(cycles_per_frame.begin(), cycles_per_frame.end(), f);
  if (above == cycles_per_frame.end()) return gain(gain.rows() - 1, dof);
  const Eigen::Index j = above - cycles_per_frame.begin();
  const double f0 = cycles_per_frame[j - 1], f1 = cycles_per_frame[j];
  return gain(j - 1, dof) + (f - f0) / (f1 - f0) * (gain(j, dof) - gain(j - 1, dof));
}

bool VelocityGain::Check(std::string* why) const {
  if (static_cast<Eigen::Index>(cycles_per_frame.size()) != gain.rows())
    return *why = "the velocity gain needs one row per frequency", false;
  for (size_t j = 0; j < cycles_per_frame.size(); ++j) {
    const double f = cycles_per_frame[j];
    if (!(f > 0 && f <= 0.5) || (j > 0 && !(f > cycles_per_frame[j - 1])))
      return *why = "the velocity gain's frequencies must increase within (0, 0.5] cycles/frame",
             false;
  }
  if (!cycles_per_frame.empty() && gain.cols() != kNumDofs)
    return *why = "the velocity gain needs one column per DOF", false;
  if (gain.size() > 0 && !(gain.array().isFinite().all() && (gain.array() >= 0).all()))
    return *why = "the velocity gain must be finite and >= 0", false;
  return true;
}

bool UncertaintyOptions::MeasuredSettings() const {
  const UncertaintyOptions defaults;
  return level == defaults.level && noise_gate == defaults.noise_gate &&
         noise_band_half_width == defaults.noise_band_half_width &&
         noise_band_z == defaults.noise_band_z &&
         (pool_min_periods == 0 || pool_min_periods == 2) &&
         min_velocity_gain == defaults.min_velocity_gain &&
         model_error_sd == defaults.model_error_sd &&
         model_error_per_correction == defaults.model_error_per_correction;
}

std::vector<MeasuredCoverage> DefaultMeasuredCoverage() {
  // fps, skier-runs, {with the model error}, {the noise alone}; similarity, smoothness, combined.
  // Clips of one period (results/score_intervals/skier_runs.csv) ...
  return {{15, 35, {0.857, 0.943, 0.943}, {0.714, 0.629, 0.543}},
          {30, 38, {1.000, 1.000, 1.000}, {0.737, 0.342, 0.342}},
          {60, 37, {0.946, 0.946, 0.946}, {0.703, 0.568, 0.514}},
          // ... and of 3-12 periods, pooled (results/score_intervals/long/pooled/skier_runs.csv).
          {15, 20, {0.850, 1.000, 0.950}, {0.350, 0.400, 0.400}, true},
          {30, 26, {1.000, 1.000, 1.000}, {0.500, 0.346, 0.385}, true},
          {60, 26, {0.885, 0.962, 0.923}, {0.308, 0.231, 0.231}, true}};
}

const MeasuredCoverage* MeasuredCoverageAt(const std::vector<MeasuredCoverage>& rows, double fps,
                                           bool periods_pooled) {
  if (!(fps > 0 && std::isfinite(fps))) return nullptr;
  const MeasuredCoverage* nearest = nullptr;
  double nearest_log_ratio = std::log(kMeasuredCoverageFpsFactor) + 1e-12;
  for (const MeasuredCoverage& row : rows) {
    if (row.periods_pooled != periods_pooled) continue;
    const double log_ratio = std::abs(std::log(fps / row.fps));
    if (log_ratio <= nearest_log_ratio) {
      nearest = &row;
      nearest_log_ratio = log_ratio;
    }
  }
  return nearest;
}

bool UncertaintyOptions::Check(std::string* why) const {
  if (!(level > 0 && level < 1)) return *why = "interval level must lie in (0, 1)", false;
  if (min_draws < 2) return *why = "at least 2 draws are needed", false;
  if (!(noise_gate >= 1)) return *why = "noise_gate must be >= 1", false;
  if (noise_band_half_width < -1 || noise_band_half_width > 1000)
    return *why = "noise_band_half_width must lie in [-1, 1000] (-1: no neighbourhood test)", false;
  if (!std::isfinite(noise_band_z)) return *why = "noise_band_z must be finite", false;
  if (pool_min_periods < 0 || pool_min_periods > 1000)
    return *why = "pool_min_periods must lie in [0, 1000] (0: each period on its own)", false;
  if (!(min_velocity_gain > 0 && min_velocity_gain <= 1))
    return *why = "min_velocity_gain must lie in (0, 1]", false;
  for (double sd : model_error_sd) {
    if (!(sd >= 0)) return *why = "model_error_sd must be >= 0", false;
  }
  for (double c : model_error_per_correction) {
    if (!(c >= 0 && std::isfinite(c)))
      return *why = "model_error_per_correction must be finite and >= 0", false;
  }
  for (const MeasuredCoverage& row : measured_coverage) {
    if (!(row.fps > 0 && std::isfinite(row.fps)) || row.skier_runs < 1)
      return *why = "a measured coverage needs a positive frame rate and skier-run count", false;
    for (const auto& coverage : {row.with_model_error, row.noise_only}) {
      for (double c : coverage) {
        if (!(c >= 0 && c <= 1)) return *why = "a measured coverage must lie in [0, 1]", false;
      }
    }
  }
  return true;
}

std::optional<double> DebiasedMainComponentRatio(const Eigen::VectorXd& spectrum,
                                                 const Eigen::VectorXd& noise_power, int threshold,
                                                 double gate, int band_half_width, double band_z) {
  return RatioOfKept(
      DebiasedAmplitudes(spectrum, noise_power, threshold, gate, band_half_width, band_z),
      threshold);
}

std::vector<std::optional<double>> PooledDebiasedMainComponentRatios(
    const std::vector<Eigen::VectorXd>& spectra, const std::vector<Eigen::VectorXd>& noise_power,
    int threshold, int band_half_width, double band_z) {
  if (spectra.size() != noise_power.size()) return {};
  for (size_t p = 0; p < spectra.size(); ++p) {
    if (spectra[p].size() != noise_power[p].size()) return {};
  }
  std::vector<std::optional<double>> ratios;
  for (const Eigen::VectorXd& kept :
       PooledAmplitudes(spectra, noise_power, threshold, std::max(band_half_width, 0), band_z))
    ratios.push_back(RatioOfKept(kept, threshold));
  return ratios;
}

std::optional<double> DebiasedCorrelation(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                          double noise_var_a, double noise_var_b,
                                          double noise_cov_ab) {
  if (a.size() != b.size() || a.size() < 2) return std::nullopt;
  const double var_a = Covariance(a, a) - noise_var_a, var_b = Covariance(b, b) - noise_var_b;
  if (!(var_a > 0 && var_b > 0)) return std::nullopt;
  const double r = (Covariance(a, b) - noise_cov_ab) / std::sqrt(var_a * var_b);
  if (!std::isfinite(r)) return std::nullopt;
  return std::clamp(r, -1.0, 1.0);
}

std::optional<DebiasedComponents> DebiasComponents(const Eigen::MatrixXd& velocity,
                                                   const std::vector<Eigen::MatrixXd>& noise_draws,
                                                   const std::vector<FramePeriod>& periods,
                                                   int harmonic_threshold,
                                                   const UncertaintyOptions& options,
                                                   const VelocityGain& gain) {
  if (static_cast<int>(noise_draws.size()) < options.min_draws || periods.empty())
    return std::nullopt;
  if (std::string why; !gain.Check(&why)) return std::nullopt;
  for (const Eigen::MatrixXd& draw : noise_draws) {
    if (draw.rows() != velocity.rows() || draw.cols() != velocity.cols()) return std::nullopt;
  }
  const int draws = static_cast<int>(noise_draws.size());
  NoisePower noise = MeasureNoise(noise_draws, periods);
  // Eq. 11's inputs with the velocity's gain undone, per motion and period (1 at k = 0);
  // min_velocity_gain 1 undoes nothing, whatever the gain.
  const VelocityGain& undone = options.min_velocity_gain < 1 ? gain : VelocityGain();
  std::array<std::vector<Eigen::VectorXd>, 11> inverse_gains;
  for (int m = 0; m < 11; ++m) {
    inverse_gains[m] =
        DeAttenuate(undone, options.min_velocity_gain, periods,
                    DofIndexOrDie(kSmoothnessMotions[m]), &noise.power[m], &noise.spectra[m]);
  }
  // Eq. 7 with the gain undone too, in the velocity and in each draw: a correlation is blind to a
  // gain common to both legs, but not to one that takes more from the leg whose motion holds more
  // high frequencies (a jerky leg), which makes the legs look more alike than they move.
  const bool undo_legs = options.min_velocity_gain < 1 && !gain.empty();
  std::vector<Eigen::MatrixXd> undone_draws;
  if (undo_legs) {
    undone_draws.reserve(draws);
    for (const Eigen::MatrixXd& draw : noise_draws)
      undone_draws.push_back(LegsWithGainUndone(draw, gain, options.min_velocity_gain));
    MeasureLegNoise(undone_draws, &noise);
  }
  const Eigen::MatrixXd leg_velocity =
      undo_legs ? LegsWithGainUndone(velocity, gain, options.min_velocity_gain) : velocity;
  const std::vector<Eigen::MatrixXd>& leg_draws = undo_legs ? undone_draws : noise_draws;
  DebiasedComponents result;
  result.errors.resize(draws);
  for (int i = 0; i < 4; ++i) {
    const std::optional<double> observed = DebiasedLegs(leg_velocity, noise, i, 1);
    result.observed.similarity[i] = observed;
    if (!observed) continue;
    for (int b = 0; b < draws; ++b) {
      // Each draw holds the observed noise and a draw's more: twice the power to remove.
      if (const auto drawn = DebiasedLegs(leg_velocity + leg_draws[b], noise, i, 2))
        result.errors[b].similarity[i] = *drawn - *observed;
    }
  }
  const bool pooled = options.PoolsPeriods(static_cast<int>(periods.size()));
  for (int m = 0; m < 11; ++m) {
    const int column = DofIndexOrDie(kSmoothnessMotions[m]);
    // Each period's amplitudes above the threshold de-biased: on its own, or decided on the
    // periods' pooled power (UncertaintyOptions::pool_min_periods).
    const std::vector<Eigen::VectorXd>& power = noise.power[m];
    auto kept_of = [&](const std::vector<Eigen::VectorXd>& amplitudes) {
      if (pooled) {
        return PooledAmplitudes(amplitudes, power, harmonic_threshold,
                                options.noise_band_half_width, options.noise_band_z);
      }
      std::vector<Eigen::VectorXd> kept;
      for (size_t p = 0; p < amplitudes.size(); ++p) {
        kept.push_back(DebiasedAmplitudes(amplitudes[p], power[p], harmonic_threshold,
                                          options.noise_gate, options.noise_band_half_width,
                                          options.noise_band_z));
      }
      return kept;
    };
    std::vector<Eigen::VectorXcd> spectra;
    std::vector<Eigen::VectorXd> amplitudes;
    for (size_t p = 0; p < periods.size(); ++p) {
      spectra.push_back(
          HalfComplexSpectrum(velocity.col(column).segment(periods[p].start, periods[p].length),
                              periods[p].length / 2)
              .cwiseProduct(inverse_gains[m][p].cast<std::complex<double>>()));
      amplitudes.push_back(spectra.back().cwiseAbs());
    }
    const std::vector<Eigen::VectorXd> kept = kept_of(amplitudes);
    // The bootstrap's truth: each period's spectrum shrunk to its de-biased amplitudes, whose
    // eq. 11 is that period's ratio.
    std::vector<std::optional<double>> ratios;
    std::vector<Eigen::VectorXcd> truth;
    double observed = 0;
    int counted = 0;
    for (size_t p = 0; p < periods.size(); ++p) {
      ratios.push_back(RatioOfKept(kept[p], harmonic_threshold));
      truth.push_back(Shrunk(spectra[p], amplitudes[p], kept[p], harmonic_threshold));
      if (!ratios.back()) continue;
      observed += *ratios.back();
      ++counted;
    }
    if (counted == 0) continue;
    result.observed.smoothness[m] = observed / counted;
    std::vector<Eigen::VectorXd> drawn_amplitudes(periods.size());
    for (int b = 0; b < draws; ++b) {
      for (size_t p = 0; p < periods.size(); ++p)
        drawn_amplitudes[p] = (truth[p] + noise.spectra[m][p][b]).cwiseAbs();
      const std::vector<Eigen::VectorXd> drawn_kept = kept_of(drawn_amplitudes);
      double drawn = 0;
      for (size_t p = 0; p < periods.size(); ++p) {
        if (ratios[p]) drawn += RatioOfKept(drawn_kept[p], harmonic_threshold).value_or(*ratios[p]);
      }
      result.errors[b].smoothness[m] = (drawn - observed) / counted;
    }
  }
  // The median error is what de-biasing left of the bias: taken off too.
  for (int i = 0; i < 4; ++i) {
    TakeOffMedianError(
        &result.observed.similarity[i], result.errors,
        [i](const ComponentScores& e) { return e.similarity[i]; }, -1.0);
  }
  for (int m = 0; m < 11; ++m) {
    TakeOffMedianError(
        &result.observed.smoothness[m], result.errors,
        [m](const ComponentScores& e) { return e.smoothness[m]; }, 0.0);
  }
  return result;
}

ScoreInterval BasicInterval(double estimate, std::vector<double> errors, double level) {
  ScoreInterval interval{estimate, estimate, estimate};
  if (errors.empty()) return interval;
  std::sort(errors.begin(), errors.end());
  const double median = Quantile(errors, 0.5);
  interval.lower = estimate - (Quantile(errors, (1 + level) / 2) - median);
  interval.upper = estimate - (Quantile(errors, (1 - level) / 2) - median);
  return interval;
}

double ModelErrorSd(double floor_sd, double per_correction, double paper_score,
                    double debiased_score) {
  const double correction = std::abs(paper_score - debiased_score);
  return std::isfinite(correction) ? std::max(floor_sd, per_correction * correction) : floor_sd;
}

ScoreInterval WithModelError(const ScoreInterval& interval, double sd, double level) {
  // The normal quantile by bisection on Phi(z) = (1 + level) / 2.
  double low = 0, high = 10;
  for (int i = 0; i < 100; ++i) {
    const double z = (low + high) / 2;
    (0.5 * std::erfc(-z / std::sqrt(2.0)) < (1 + level) / 2 ? low : high) = z;
  }
  const double z_sd = (low + high) / 2 * sd;
  ScoreInterval widened = interval;
  widened.lower = interval.estimate - std::hypot(interval.estimate - interval.lower, z_sd);
  widened.upper = interval.estimate + std::hypot(interval.upper - interval.estimate, z_sd);
  return widened;
}

std::vector<double> ReflectedDraws(double estimate, const std::vector<double>& errors) {
  if (errors.empty()) return {};
  const double median = MedianOf(errors);
  std::vector<double> values;
  for (double error : errors) values.push_back(estimate - (error - median));
  return values;
}

double MedianOf(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return Quantile(values, 0.5);
}

std::optional<double> OrderProbability(const std::vector<double>& better,
                                       const std::vector<double>& worse, double better_model_sd,
                                       double worse_model_sd) {
  if (better.empty() || better.size() != worse.size()) return std::nullopt;
  const double sd = std::hypot(better_model_sd, worse_model_sd);
  double kept = 0;
  for (size_t i = 0; i < better.size(); ++i) {
    const double margin = better[i] - worse[i];
    if (sd > 0) {
      kept += 0.5 * std::erfc(-margin / (sd * std::sqrt(2.0)));  // Φ(margin / sd)
    } else {
      kept += margin > 0 ? 1 : margin == 0 ? 0.5 : 0;
    }
  }
  return kept / static_cast<double>(better.size());
}

}  // namespace skiskill
