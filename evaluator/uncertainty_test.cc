#include "evaluator/uncertainty.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/dof.h"
#include "evaluator/evaluator.h"
#include "evaluator/signal.h"

using namespace skiskill;

namespace {

// One period of n samples: sin t + 0.5 cos 2t + 0.2 sin 5t (S = 0.5, 0.25, 0.1: eq. 11 = 0.75 /
// 0.85).
Eigen::VectorXd CleanPeriod(int n) {
  Eigen::VectorXd x(n);
  for (int j = 0; j < n; ++j) {
    const double t = 2 * M_PI * j / n;
    x[j] = std::sin(t) + 0.5 * std::cos(2 * t) + 0.2 * std::sin(5 * t);
  }
  return x;
}

Eigen::VectorXd WhiteNoise(int n, double sigma, std::mt19937_64* random) {
  std::normal_distribution<double> normal(0, sigma);
  Eigen::VectorXd e(n);
  for (int j = 0; j < n; ++j) e[j] = normal(*random);
  return e;
}

// A periodic skier: every DOF a few harmonics of a 48-sample period (trunk.ty the lateral sway
// the period is found in), 4 periods at 30 fps; `jerk` the share of 5th and 7th harmonics, and
// `gain5`, `gain7` what a smoother kept of them.
Eigen::MatrixXd SkierVelocity(double jerk, double gain5 = 1, double gain7 = 1) {
  const int n = 192;
  Eigen::MatrixXd v(n, kNumDofs);
  for (int d = 0; d < kNumDofs; ++d) {
    for (int j = 0; j < n; ++j) {
      const double t = 2 * M_PI * j / 48;
      v(j, d) = std::sin(t + 0.3 * d) + 0.3 * std::cos(2 * t + d) +
                jerk * (gain5 * std::sin(5 * t + 0.7 * d) + gain7 * 0.5 * std::cos(7 * t));
    }
  }
  return v;
}

SkierMotion MotionOf(const Eigen::MatrixXd& velocity, double fps = 30) {
  std::vector<double> t;
  for (int i = 0; i < velocity.rows(); ++i) t.push_back(i / fps);
  return MotionFromVelocity(t, velocity, "skier", "test");
}

// The noise is added after any smoothing: the velocity keeps every frequency (a gain of 1, given,
// as the coverage was measured with a gain).
void KeepsEverything(SkierMotion* motion) {
  motion->velocity_gain.cycles_per_frame = {0.5};
  motion->velocity_gain.gain = Eigen::MatrixXd::Ones(1, kNumDofs);
}

// SkierVelocity(0.15) at `fps`, with white noise of sd 0.05 on every DOF, 100 draws of that
// noise, and a velocity gain of 1.
SkierMotion NoisySkier(double fps) {
  const Eigen::MatrixXd clean = SkierVelocity(0.15);
  const int n = static_cast<int>(clean.rows());
  std::mt19937_64 random(3);
  auto noise = [&] {
    Eigen::MatrixXd e(n, kNumDofs);
    for (int d = 0; d < kNumDofs; ++d) e.col(d) = WhiteNoise(n, 0.05, &random);
    return e;
  };
  SkierMotion motion = MotionOf(clean + noise(), fps);
  for (int b = 0; b < 100; ++b) motion.velocity_noise_draws.push_back(noise());
  KeepsEverything(&motion);
  return motion;
}

// A smoother's gain, the same for every DOF: 1 at 0.05 cycles per frame, 0.8 at 0.1, 0.5 at 0.2,
// 0 at Nyquist (5/48 and 7/48 cycles per frame keep 0.7875 and 0.6625).
VelocityGain FallingGain() {
  VelocityGain gain;
  gain.cycles_per_frame = {0.05, 0.1, 0.2, 0.5};
  gain.gain = Eigen::MatrixXd(4, kNumDofs);
  for (int d = 0; d < kNumDofs; ++d) gain.gain.col(d) << 1, 0.8, 0.5, 0;
  return gain;
}

// `velocity` with white noise of sd 0.005 (seeded) and 50 draws of it, scored without and then
// with `gain`: the motion (with the gain) and both scores.
struct ScoredBothWays {
  SkierMotion motion;
  SkierScores without_gain, with_gain;
};
ScoredBothWays ScoreWithAndWithoutGain(const Eigen::MatrixXd& velocity, const VelocityGain& gain,
                                       std::uint64_t seed) {
  const int n = static_cast<int>(velocity.rows());
  std::mt19937_64 random(seed);
  auto noise = [&] {
    Eigen::MatrixXd e(n, kNumDofs);
    for (int d = 0; d < kNumDofs; ++d) e.col(d) = WhiteNoise(n, 0.005, &random);
    return e;
  };
  ScoredBothWays scored;
  scored.motion = MotionOf(velocity + noise());
  for (int b = 0; b < 50; ++b) scored.motion.velocity_noise_draws.push_back(noise());
  scored.without_gain = ScoreSkier(scored.motion, {});
  scored.motion.velocity_gain = gain;
  scored.with_gain = ScoreSkier(scored.motion, {});
  return scored;
}

// A skier of SkierVelocity(jerk) measured with white noise (sd 0.02), with 60 draws of that
// noise, named `name`, keeping every motion.
SkierMotion NoisySkier(double jerk, char name, std::mt19937_64* random) {
  const Eigen::MatrixXd clean = SkierVelocity(jerk);
  const int n = static_cast<int>(clean.rows());
  auto noise = [&] {
    Eigen::MatrixXd e(n, kNumDofs);
    for (int d = 0; d < kNumDofs; ++d) e.col(d) = WhiteNoise(n, 0.02, random);
    return e;
  };
  SkierMotion motion = MotionOf(clean + noise());
  motion.name = std::string(1, name);
  for (int b = 0; b < 60; ++b) motion.velocity_noise_draws.push_back(noise());
  KeepsEverything(&motion);
  return motion;
}

}  // namespace

TEST_CASE("evaluator/debiased_ratio_without_noise_is_the_papers", "[evaluator]") {
  const Eigen::VectorXd x = CleanPeriod(48);
  const Eigen::VectorXd spectrum = HalfAmplitudeSpectrum(x, 24);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(25);
  CHECK(*DebiasedMainComponentRatio(spectrum, none) == Approx(0.75 / 0.85).margin(1e-12));
  CHECK(*DebiasedMainComponentRatio(spectrum, none) ==
        Approx(*MainComponentRatio(x)).margin(1e-12));
  // Power N_5 = 0.0064 taken from S_5 = 0.1: sqrt(0.01 - 0.0064) = 0.06, ratio 0.75 / 0.81.
  Eigen::VectorXd noise = none;
  noise[5] = 0.0064;
  CHECK(*DebiasedMainComponentRatio(spectrum, noise) == Approx(0.75 / 0.81).margin(1e-12));
  // The gate: S_5² = 0.01 is under 2 x 0.0064, so harmonic 5 counts 0.
  CHECK(*DebiasedMainComponentRatio(spectrum, noise, 3, 2) == Approx(1.0).margin(1e-12));
  // The main components are never touched: noise there changes nothing.
  noise[2] = 1;
  CHECK(*DebiasedMainComponentRatio(spectrum, noise) == Approx(0.75 / 0.81).margin(1e-12));
  CHECK_FALSE(DebiasedMainComponentRatio(Eigen::VectorXd::Zero(25), none).has_value());
}

TEST_CASE("evaluator/debiased_ratio_recovers_the_clean_ratio_in_known_white_noise", "[evaluator]") {
  // White noise of sigma over n samples: a_k and b_k have variance 2 sigma² / n, so
  // N_k = E[S_k²] = sigma² / n for 0 < k < n / 2 (k = n / 2: twice that, a_k's variance 4
  // sigma²/n).
  const int n = 48, seeds = 400;
  const double sigma = 0.02, clean = 0.75 / 0.85;
  Eigen::VectorXd noise_power = Eigen::VectorXd::Constant(n / 2 + 1, sigma * sigma / n);
  noise_power[n / 2] *= 2;
  std::mt19937_64 random(3);
  double paper = 0, debiased = 0, gated = 0, banded = 0;
  for (int s = 0; s < seeds; ++s) {
    const Eigen::VectorXd x = CleanPeriod(n) + WhiteNoise(n, sigma, &random);
    const Eigen::VectorXd spectrum = HalfAmplitudeSpectrum(x, n / 2);
    paper += *MainComponentRatio(x) / seeds;
    debiased += *DebiasedMainComponentRatio(spectrum, noise_power) / seeds;
    gated += *DebiasedMainComponentRatio(spectrum, noise_power, 3, 3) / seeds;
    banded += *DebiasedMainComponentRatio(spectrum, noise_power, 3, 3, 3, 2) / seeds;
  }
  INFO("clean " << clean << ", paper " << paper << ", de-biased " << debiased << ", gated " << gated
                << ", gated and banded " << banded);
  // The noise (20 harmonics above the 3rd, each S about 0.886 sigma / sqrt(n) = 0.0026, a sum of
  // 0.051 against 0.85) lowers the paper's ratio to about 0.75 / 0.90 = 0.833; power subtraction
  // leaves 37% of each noise-only harmonic's amplitude (0.019: 0.864), the gate of 3 about 9%
  // (0.005: 0.877).
  CHECK(paper == Approx(0.833).margin(0.005));
  CHECK(debiased == Approx(0.864).margin(0.006));
  CHECK(gated == Approx(clean).margin(0.008));
  CHECK(std::abs(gated - clean) < 0.25 * std::abs(paper - clean));
  // The neighbourhood test (UncertaintyOptions' defaults, half width 3, z 2) keeps the true 5th
  // harmonic (its power is about 1200 x the noise's) and drops most of the noise-only ones that
  // pass the gate alone: less than half the gate's bias is left.
  CHECK(banded == Approx(clean).margin(0.003));
  CHECK(std::abs(banded - clean) < 0.5 * std::abs(gated - clean));
}

TEST_CASE("evaluator/debiased_ratio_drops_a_harmonic_whose_neighbourhood_holds_only_noise",
          "[evaluator]") {
  // S_1 = 0.5, S_2 = 0.25 (main: 0.75) and S_5 = 0.1, against a noise power N_k = 0.0025 above the
  // 3rd harmonic: S_5² = 4 N_5 passes a gate of 3.
  Eigen::VectorXd spectrum = Eigen::VectorXd::Zero(25), noise = Eigen::VectorXd::Zero(25);
  spectrum[1] = 0.5;
  spectrum[2] = 0.25;
  spectrum[5] = 0.1;
  for (int k = 4; k < 25; ++k) noise[k] = 0.0025;
  const double kept = std::sqrt(0.01 - 0.0025);  // S'_5 = 0.0866
  CHECK(*DebiasedMainComponentRatio(spectrum, noise, 3, 3) == Approx(0.75 / (0.75 + kept)));
  // Half width 3: harmonics 4-8 hold 0.01 against a noise power of 5 x 0.0025: no excess at all.
  CHECK(*DebiasedMainComponentRatio(spectrum, noise, 3, 3, 3, 2) == Approx(1.0).margin(1e-12));
  // Half width 0 (the harmonic alone): an excess of 0.0075 against 2 x sd 0.0025 = 0.005 passes,
  // against 4 x 0.0025 = 0.01 it does not.
  CHECK(*DebiasedMainComponentRatio(spectrum, noise, 3, 3, 0, 2) == Approx(0.75 / (0.75 + kept)));
  CHECK(*DebiasedMainComponentRatio(spectrum, noise, 3, 3, 0, 4) == Approx(1.0).margin(1e-12));
  // A band of jerk, S_4 = S_5 = S_6 = 0.1: around harmonic 5 (4-8) an excess of 0.03 - 0.0125 =
  // 0.0175 against 2 x sqrt(5) x 0.0025 = 0.0112, around 4 (4-7) 0.02 against 0.0100, around 6
  // (4-9) 0.015 against 0.0122: all three are kept, as by the gate alone.
  spectrum[4] = spectrum[6] = 0.1;
  CHECK(*DebiasedMainComponentRatio(spectrum, noise, 3, 3, 3, 2) ==
        Approx(0.75 / (0.75 + 3 * kept)).margin(1e-12));
  CHECK(*DebiasedMainComponentRatio(spectrum, noise, 3, 3, 3, 2) ==
        Approx(*DebiasedMainComponentRatio(spectrum, noise, 3, 3)).margin(1e-12));
  // -1: no neighbourhood test, the gate alone.
  spectrum[4] = spectrum[6] = 0;
  CHECK(*DebiasedMainComponentRatio(spectrum, noise, 3, 3, -1, 100) ==
        Approx(0.75 / (0.75 + kept)));
}

TEST_CASE("evaluator/pooled_periods_keep_a_faint_true_band_that_each_period_drops", "[evaluator]") {
  // Tremor as strong as the noise: harmonics 4-8 of every period hold S_k² = N_k (phases drawn
  // anew each period), in white noise of known power. Each period on its own, such a harmonic
  // passes the gate only when the noise adds to it, so the ratio comes out too smooth however many
  // periods there are; decided on the pooled power, the band is kept in every period.
  const int n = 48, seeds = 200;
  const double sigma = 0.02, noise = sigma * sigma / n, tremor = std::sqrt(noise);
  const double clean = 0.75 / (0.75 + 5 * tremor);  // 0.981
  Eigen::VectorXd noise_power = Eigen::VectorXd::Constant(n / 2 + 1, noise);
  noise_power[n / 2] *= 2;
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> phase(0, 2 * M_PI);
  double pooled_error_at_4 = 0;
  for (const int periods : {4, 12}) {
    double each = 0, pooled = 0;
    for (int s = 0; s < seeds; ++s) {
      std::vector<Eigen::VectorXd> spectra;
      for (int p = 0; p < periods; ++p) {
        Eigen::VectorXd x(n);
        std::array<double, 9> phases{};
        for (int k = 4; k <= 8; ++k) phases[k] = phase(random);
        for (int j = 0; j < n; ++j) {
          const double t = 2 * M_PI * j / n;
          x[j] = std::sin(t) + 0.5 * std::cos(2 * t);
          for (int k = 4; k <= 8; ++k) x[j] += 2 * tremor * std::sin(k * t + phases[k]);
        }
        spectra.push_back(HalfAmplitudeSpectrum(x + WhiteNoise(n, sigma, &random), n / 2));
        each += *DebiasedMainComponentRatio(spectra.back(), noise_power, 3, 3, 3, 2) /
                (seeds * periods);
      }
      const std::vector<Eigen::VectorXd> powers(periods, noise_power);
      for (const std::optional<double>& r : PooledDebiasedMainComponentRatios(spectra, powers))
        pooled += *r / (seeds * periods);
    }
    INFO(periods << " periods: clean " << clean << ", each period on its own " << each
                 << ", pooled " << pooled);
    // On its own: the band is mostly dropped, most of the way to 1 (no tremor at all).
    CHECK(each - clean > 0.5 * (1 - clean));
    // Pooled: the band is kept, within a fifth of that distance, 12 periods closer than 4.
    CHECK(std::abs(pooled - clean) < 0.2 * (1 - clean));
    if (periods == 4) pooled_error_at_4 = std::abs(pooled - clean);
    if (periods == 12) CHECK(std::abs(pooled - clean) < pooled_error_at_4);
  }
}

TEST_CASE("evaluator/pooled_periods_keep_no_noise_only_band", "[evaluator]") {
  // Nothing above the 3rd harmonic but the noise: decided on the pooled power, a noise-only
  // neighbourhood passes as rarely as in one period (z = 2), and the ratio stays within 0.002 of 1.
  const int n = 48, seeds = 200;
  const double sigma = 0.02;
  Eigen::VectorXd noise_power = Eigen::VectorXd::Constant(n / 2 + 1, sigma * sigma / n);
  noise_power[n / 2] *= 2;
  std::mt19937_64 random(13);
  for (const int periods : {2, 4, 12}) {
    double pooled = 0, each = 0;
    for (int s = 0; s < seeds; ++s) {
      std::vector<Eigen::VectorXd> spectra;
      for (int p = 0; p < periods; ++p) {
        Eigen::VectorXd x(n);
        for (int j = 0; j < n; ++j) {
          const double t = 2 * M_PI * j / n;
          x[j] = std::sin(t) + 0.5 * std::cos(2 * t);
        }
        spectra.push_back(HalfAmplitudeSpectrum(x + WhiteNoise(n, sigma, &random), n / 2));
        each += *DebiasedMainComponentRatio(spectra.back(), noise_power, 3, 3, 3, 2) /
                (seeds * periods);
      }
      for (const std::optional<double>& r : PooledDebiasedMainComponentRatios(
               spectra, std::vector<Eigen::VectorXd>(periods, noise_power)))
        pooled += *r / (seeds * periods);
    }
    INFO(periods << " periods: pooled " << pooled << ", each period on its own " << each);
    CHECK(pooled == Approx(1.0).margin(0.002));
  }
  // Periods of different lengths: a harmonic beyond a shorter period's last is decided on the
  // periods that hold it and kept only there. Hand-computed: main 0.75 in each; harmonic 5 of
  // 0.1 in both against N = 0.0025, pooled excess 2 x 0.0075 over the band 4-8 of the first
  // (noise 5 x 0.0025 each: 0.02 - 0.025 = -0.005 < 0), so with half width 0: 0.015 against
  // 2 x sqrt(2) x 0.0025 = 0.0071, kept at sqrt(0.0075) in both.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(25), b = Eigen::VectorXd::Zero(13);
  a[1] = b[1] = 0.5;
  a[2] = b[2] = 0.25;
  a[5] = b[5] = 0.1;
  Eigen::VectorXd na = Eigen::VectorXd::Zero(25), nb = Eigen::VectorXd::Zero(13);
  na.tail(21).setConstant(0.0025);
  nb.tail(9).setConstant(0.0025);
  const double kept = std::sqrt(0.0075);
  const auto ratios = PooledDebiasedMainComponentRatios({a, b}, {na, nb}, 3, 0, 2);
  REQUIRE(ratios.size() == 2);
  CHECK(*ratios[0] == Approx(0.75 / (0.75 + kept)).margin(1e-12));
  CHECK(*ratios[1] == Approx(0.75 / (0.75 + kept)).margin(1e-12));
  // Harmonic 20 of 0.1 in the first period alone (the second ends at 12): excess 0.0075 against
  // 2 x 0.0025, kept there.
  a[20] = 0.1;
  const auto longer = PooledDebiasedMainComponentRatios({a, b}, {na, nb}, 3, 0, 2);
  CHECK(*longer[0] == Approx(0.75 / (0.75 + 2 * kept)).margin(1e-12));
  CHECK(*longer[1] == Approx(0.75 / (0.75 + kept)).margin(1e-12));
  // Spectra and noise powers that do not pair up: nothing, not a guess.
  CHECK(PooledDebiasedMainComponentRatios({a, b}, {na}).empty());
  CHECK(PooledDebiasedMainComponentRatios({a, b}, {nb, na}).empty());
}

TEST_CASE("evaluator/debiased_correlation_removes_known_noise_variance", "[evaluator]") {
  // a = s + e1, b = s + e2, var(s) = 0.5, var(e) = 0.25: Pearson 0.5 / 0.75; with the noise's
  // (co)variances removed, 1.
  const int n = 20000;
  std::mt19937_64 random(5);
  Eigen::VectorXd s(n);
  for (int j = 0; j < n; ++j) s[j] = std::sin(2 * M_PI * j / 50.0);
  const Eigen::VectorXd a = s + WhiteNoise(n, 0.5, &random), b = s + WhiteNoise(n, 0.5, &random);
  CHECK(*PearsonCorrelation(a, b) == Approx(2.0 / 3).margin(0.02));
  CHECK(*DebiasedCorrelation(a, b, 0.25, 0.25, 0) == Approx(1.0).margin(0.02));
  // Noise that explains all the variance: undefined.
  CHECK_FALSE(DebiasedCorrelation(a, b, 1.0, 0.25, 0).has_value());
}

TEST_CASE("evaluator/basic_interval_reflects_the_draws_quantiles", "[evaluator]") {
  // Errors 0, 0.01, .., 1 (median 0.5; 2.5% and 97.5% quantiles 0.025 and 0.975) around a
  // corrected estimate of 2: [2 - 0.475, 2 + 0.475]. Skewed errors reflect: at level 0.5 the
  // quantiles of 0, 0.1, 0.2, 0.3, 10 are 0.1 and 0.3 about a median of 0.2: [-0.1, 0.1].
  std::vector<double> errors;
  for (int i = 0; i <= 100; ++i) errors.push_back(i / 100.0);
  const ScoreInterval interval = BasicInterval(2, errors, 0.95);
  CHECK(interval.estimate == 2);
  CHECK(interval.lower == Approx(1.525).margin(1e-12));
  CHECK(interval.upper == Approx(2.475).margin(1e-12));
  const ScoreInterval reflected = BasicInterval(0, {0, 0.1, 0.2, 0.3, 10}, 0.5);
  CHECK(reflected.lower == Approx(-0.1).margin(1e-12));
  CHECK(reflected.upper == Approx(0.1).margin(1e-12));
  const std::vector<double> values = ReflectedDraws(1, {0, 0.1, 0.5});  // median 0.1
  REQUIRE(values.size() == 3);
  CHECK(values[0] == Approx(1.1).margin(1e-12));
  CHECK(values[2] == Approx(0.6).margin(1e-12));
  CHECK(MedianOf({3, 1, 2, 10}) == Approx(2.5).margin(1e-12));
}

TEST_CASE("evaluator/model_error_widens_each_side_in_quadrature", "[evaluator]") {
  // z(0.975) = 1.959964, z sd = 0.0979982: sides sqrt(0.1² + 0.098²) = 0.140013 and
  // sqrt(0.2² + 0.098²) = 0.222719.
  const ScoreInterval widened = WithModelError({1, 0.9, 1.2}, 0.05, 0.95);
  CHECK(widened.estimate == 1);
  CHECK(widened.lower == Approx(1 - 0.140013).margin(1e-6));
  CHECK(widened.upper == Approx(1 + 0.222719).margin(1e-6));
  const ScoreInterval same = WithModelError({1, 0.9, 1.2}, 0, 0.95);
  CHECK(same.lower == Approx(0.9).margin(1e-12));
  CHECK(same.upper == Approx(1.2).margin(1e-12));
}

TEST_CASE("evaluator/model_error_grows_with_the_correction_past_its_floor", "[evaluator]") {
  CHECK(ModelErrorSd(0.02, 0.5, 0.80, 0.83) == Approx(0.02).margin(1e-12));  // 0.015 < floor
  CHECK(ModelErrorSd(0.02, 0.5, 0.80, 0.90) == Approx(0.05).margin(1e-12));  // either sign
  CHECK(ModelErrorSd(0.02, 0.5, 0.90, 0.80) == Approx(0.05).margin(1e-12));
  CHECK(ModelErrorSd(0.02, 0.0, 0.50, 0.90) == Approx(0.02).margin(1e-12));
  CHECK(ModelErrorSd(0.02, 0.5, std::nan(""), 0.9) == Approx(0.02).margin(1e-12));
}

TEST_CASE("evaluator/order_probability_is_the_share_of_kept_orders_widened_by_model_error",
          "[evaluator]") {
  CHECK(*OrderProbability({1, 2, 3, 4}, {0, 3, 1, 4}) == Approx(0.625).margin(1e-12));
  CHECK_FALSE(OrderProbability({}, {}).has_value());
  CHECK_FALSE(OrderProbability({1}, {1, 2}).has_value());
  // With model errors: the mean of Φ(margin / sqrt(sd_b² + sd_w²)), by hand. Margins 0.01 and
  // 0.03 over sd sqrt(0.02² + 0.02²) = 0.028284: Φ(0.35355) = 0.638163, Φ(1.06066) = 0.855578.
  CHECK(*OrderProbability({0.51, 0.53}, {0.5, 0.5}, 0.02, 0.02) ==
        Approx((0.638163 + 0.855578) / 2).margin(1e-5));
  // Draws that never cross are no longer certain when the model errors dwarf their margin.
  CHECK(*OrderProbability({0.39, 0.39}, {0.378, 0.378}, 0.02, 0.02) < 0.7);
  CHECK(*OrderProbability({0.39, 0.39}, {0.378, 0.378}) == 1.0);
}

TEST_CASE("evaluator/noise_draws_cover_similarity_and_shrink_the_smoothness_error", "[evaluator]") {
  // White velocity noise of known sigma on a periodic skier, draws of the same noise, 120 seeds.
  // Eq. 7: the 95% interval covers the noise-free similarity 88-99% of the time. Eq. 11: the
  // de-biased smoothness errs by less than 15% of the paper's ratio's error on average; its
  // interval covers the noise-free value far less often than 95% (14-48% here: what de-biasing
  // leaves of the bias is larger than the scatter, evaluator/README.md), so no coverage is claimed.
  for (const double jerk : {0.0, 0.15}) {
    const Eigen::MatrixXd clean = SkierVelocity(jerk);
    const SkierScores truth = ScoreSkier(MotionOf(clean), EvaluationOptions());
    const int seeds = 120, draws = 100, n = static_cast<int>(clean.rows());
    const double sigma = 0.05;
    std::mt19937_64 random(11);
    auto noise = [&] {
      Eigen::MatrixXd e(n, kNumDofs);
      for (int d = 0; d < kNumDofs; ++d) e.col(d) = WhiteNoise(n, sigma, &random);
      return e;
    };
    int covered = 0;
    double paper_error = 0, debiased_error = 0;
    for (int s = 0; s < seeds; ++s) {
      SkierMotion motion = MotionOf(clean + noise());
      for (int b = 0; b < draws; ++b) motion.velocity_noise_draws.push_back(noise());
      const SkierScores scores = ScoreSkier(motion, EvaluationOptions());
      REQUIRE(scores.uncertainty);
      const double true_similarity = PresetScore(truth, "similarity");
      const ScoreInterval& interval = scores.uncertainty->noise_only_interval[0];
      covered += interval.lower <= true_similarity && true_similarity <= interval.upper;
      const double true_smoothness = PresetScore(truth, "smoothness");
      paper_error += std::abs(PresetScore(scores, "smoothness") - true_smoothness) / seeds;
      debiased_error += std::abs(scores.uncertainty->debiased_score[1] - true_smoothness) / seeds;
    }
    INFO("jerk " << jerk << ": similarity covered " << covered << " of " << seeds
                 << "; mean |error| of smoothness: paper " << paper_error << ", de-biased "
                 << debiased_error);
    CHECK(covered >= 0.88 * seeds);
    CHECK(covered <= 0.99 * seeds);
    CHECK(debiased_error < 0.15 * paper_error);
  }
}

TEST_CASE("evaluator/velocity_gain_interpolates_and_is_checked", "[evaluator]") {
  VelocityGain gain;
  gain.cycles_per_frame = {0.05, 0.1, 0.2, 0.5};
  gain.gain = Eigen::MatrixXd::Ones(4, kNumDofs);
  gain.gain.col(0) << 1, 0.8, 0.5, 0;
  gain.gain.col(1) << 0.9, 0.7, 0.4, 0;
  CHECK(gain.At(0, 0.01) == Approx(1).margin(1e-12));      // a slow motion loses nothing
  CHECK(gain.At(1, 0.025) == Approx(0.95).margin(1e-12));  // from (0, 1) to the first row
  CHECK(gain.At(1, 0) == Approx(1).margin(1e-12));
  CHECK(gain.At(1, 0.05) == Approx(0.9).margin(1e-12));
  CHECK(gain.At(0, 0.15) == Approx(0.65).margin(1e-12));
  CHECK(gain.At(1, 0.35) == Approx(0.2).margin(1e-12));
  CHECK(gain.At(0, 0.5) == Approx(0).margin(1e-12));
  CHECK(VelocityGain().At(3, 0.3) == 1);
  std::string why;
  CHECK(gain.Check(&why));
  CHECK(VelocityGain().Check(&why));
  auto refused = [&](const VelocityGain& bad, const std::string& fragment) {
    std::string reason;
    CHECK_FALSE(bad.Check(&reason));
    CHECK(reason.find(fragment) != std::string::npos);
  };
  VelocityGain bad = gain;
  bad.cycles_per_frame = {0.05, 0.2, 0.1, 0.5};
  refused(bad, "increase");
  bad.cycles_per_frame = {0, 0.1, 0.2, 0.5};
  refused(bad, "increase");
  bad.cycles_per_frame = {0.05, 0.1, 0.2, 0.6};
  refused(bad, "increase");
  bad = gain;
  bad.gain(2, 1) = std::nan("");
  refused(bad, "finite");
  bad = gain;
  bad.gain(2, 1) = -0.1;
  refused(bad, ">= 0");
  bad = gain;
  bad.cycles_per_frame.pop_back();
  refused(bad, "one row per frequency");
  bad = gain;
  bad.gain.conservativeResize(4, 3);
  refused(bad, "one column per DOF");
  UncertaintyOptions options;
  options.min_velocity_gain = 0;
  CHECK_FALSE(options.Check(&why));
  CHECK(why.find("min_velocity_gain") != std::string::npos);
}

TEST_CASE("evaluator/debiased_ratio_undoes_the_velocity_gain", "[evaluator]") {
  // A skier whose 5th and 7th harmonics (5/48 and 7/48 cycles per frame) a smoother kept 0.7875
  // and 0.6625 of, and a little white noise with its draws: told the gain, the de-biased
  // smoothness is the unattenuated skier's within 0.01; not told, it is the attenuated one's (and
  // 0.03 or more too smooth).
  const VelocityGain gain = FallingGain();
  const double g5 = gain.At(0, 5 / 48.0), g7 = gain.At(0, 7 / 48.0);
  REQUIRE(g5 == Approx(0.7875));
  REQUIRE(g7 == Approx(0.6625));
  const double jerk = 0.3;
  const Eigen::MatrixXd attenuated = SkierVelocity(jerk, g5, g7);
  const double truth = PresetScore(ScoreSkier(MotionOf(SkierVelocity(jerk)), {}), "smoothness");
  const double attenuated_truth = PresetScore(ScoreSkier(MotionOf(attenuated), {}), "smoothness");
  REQUIRE(attenuated_truth > truth + 0.03);
  ScoredBothWays scored = ScoreWithAndWithoutGain(attenuated, gain, 5);
  SkierMotion& motion = scored.motion;
  const SkierScores& without_gain = scored.without_gain;
  const SkierScores& with_gain = scored.with_gain;
  REQUIRE(without_gain.uncertainty);
  REQUIRE(with_gain.uncertainty);
  INFO("truth " << truth << ", attenuated " << attenuated_truth << "; de-biased without the gain "
                << without_gain.uncertainty->debiased_score[1] << ", with it "
                << with_gain.uncertainty->debiased_score[1]);
  CHECK(with_gain.uncertainty->debiased_score[1] == Approx(truth).margin(0.01));
  CHECK(without_gain.uncertainty->debiased_score[1] == Approx(attenuated_truth).margin(0.01));
  // min_velocity_gain 1 undoes nothing, even a gain above 1.
  EvaluationOptions not_undone;
  not_undone.uncertainty.min_velocity_gain = 1;
  CHECK(ScoreSkier(motion, not_undone).uncertainty->debiased_score[1] ==
        Approx(without_gain.uncertainty->debiased_score[1]).margin(1e-12));
  SkierMotion overshooting = motion;
  overshooting.velocity_gain.gain.setConstant(1.2);
  CHECK(ScoreSkier(overshooting, not_undone).uncertainty->debiased_score[1] ==
        Approx(without_gain.uncertainty->debiased_score[1]).margin(1e-12));
  // A gain of the wrong shape gives no de-biased scores rather than wrong ones.
  motion.velocity_gain.gain.conservativeResize(4, 3);
  CHECK_FALSE(ScoreSkier(motion, {}).uncertainty);
}

TEST_CASE("evaluator/debiased_similarity_undoes_the_velocity_gain_of_a_jerky_leg", "[evaluator]") {
  // The right leg jerks (5th and 7th harmonics), the left does not; a smoother that keeps 0.7875
  // and 0.6625 of those harmonics takes more from the right leg, so the legs look more alike
  // (eq. 7 up by 0.03 or more). Told the gain, the de-biased similarity is the unattenuated
  // skier's within 0.005; not told, the attenuated one's.
  const VelocityGain gain = FallingGain();
  const double g5 = gain.At(0, 5 / 48.0), g7 = gain.At(0, 7 / 48.0);
  const double jerk = 0.6;
  auto legs = [&](double gain5, double gain7) {
    Eigen::MatrixXd v = SkierVelocity(0);
    for (const LegPair& pair : kLegPairs) {
      const int right = DofIndexOrDie(pair.right);
      v.col(DofIndexOrDie(pair.left)) = v.col(right);  // alike but for the jerk
      for (int j = 0; j < v.rows(); ++j) {
        const double t = 2 * M_PI * j / 48;
        v(j, right) += jerk * (gain5 * std::sin(5 * t) + gain7 * 0.5 * std::cos(7 * t));
      }
    }
    return v;
  };
  const Eigen::MatrixXd attenuated = legs(g5, g7);
  const double truth = PresetScore(ScoreSkier(MotionOf(legs(1, 1)), {}), "similarity");
  const double attenuated_truth = PresetScore(ScoreSkier(MotionOf(attenuated), {}), "similarity");
  REQUIRE(attenuated_truth > truth + 0.03);
  const ScoredBothWays scored = ScoreWithAndWithoutGain(attenuated, gain, 7);
  const SkierScores& without_gain = scored.without_gain;
  const SkierScores& with_gain = scored.with_gain;
  REQUIRE(without_gain.uncertainty);
  REQUIRE(with_gain.uncertainty);
  INFO("truth " << truth << ", attenuated " << attenuated_truth << "; de-biased without the gain "
                << without_gain.uncertainty->debiased_score[0] << ", with it "
                << with_gain.uncertainty->debiased_score[0]);
  CHECK(with_gain.uncertainty->debiased_score[0] == Approx(truth).margin(0.005));
  CHECK(without_gain.uncertainty->debiased_score[0] == Approx(attenuated_truth).margin(0.005));
  // A gain of 1 everywhere changes nothing (the mirrored filter is the identity).
  SkierMotion kept = scored.motion;
  KeepsEverything(&kept);
  CHECK(ScoreSkier(kept, {}).uncertainty->debiased_score[0] ==
        Approx(without_gain.uncertainty->debiased_score[0]).margin(1e-9));
}

TEST_CASE("evaluator/report_json_names_each_interval_for_what_it_is", "[evaluator]") {
  // The interval a reader finds first (lower, upper) is the one with the model error, and it
  // holds the noise's alone, which is named noise_only and carries its measured coverage; with
  // settings other than those the coverage was measured at, the coverage is null.
  const SkierMotion motion = NoisySkier(30);
  EvaluationOptions options;
  const nlohmann::ordered_json json = ReportToJson(Evaluate({motion}, options, {}, std::nullopt));
  const nlohmann::ordered_json& intervals = json["skiers"][0]["intervals"];
  CHECK_FALSE(intervals.contains("level"));
  CHECK(intervals["nominal_level"].get<double>() == 0.95);
  // The clip is at 30 fps (4 periods, each on its own by default): the coverage measured on the
  // held-out skier-runs at 30 fps.
  CHECK_FALSE(intervals["periods_pooled"].get<bool>());
  const std::array<double, 3> with_model = {1.000, 1.000, 1.000},
                              noise_only = {0.737, 0.342, 0.342};
  const std::array<double, 3> floor_sd = {0.0039, 0.0212, 0.0157},
                              per_correction = {0.503, 0.255, 0.256};
  for (size_t p = 0; p < kIntervalPresets.size(); ++p) {
    const nlohmann::ordered_json& i = intervals["scores"][std::string(kIntervalPresets[p])];
    INFO(kIntervalPresets[p] << ": " << i.dump());
    CHECK(i.begin().key() == "estimate");
    CHECK(std::next(i.begin()).key() == "lower");
    CHECK_FALSE(i.contains("lower_with_model_error"));
    const double lower = i["lower"], upper = i["upper"];
    const double noise_lower = i["noise_only"]["lower"], noise_upper = i["noise_only"]["upper"];
    CHECK(lower < noise_lower);
    CHECK(noise_lower <= i["estimate"].get<double>());
    CHECK(i["estimate"].get<double>() <= noise_upper);
    CHECK(noise_upper <= upper);
    // The model error's half-width alone is 1.96 x model_error_sd (0.0039, 0.0212, 0.0157).
    CHECK(i["estimate"].get<double>() - lower >= 1.96 * floor_sd[p] - 1e-9);
    // The model error's sd: the floor, or the share of the de-biasing correction when larger.
    const double paper = json["skiers"][0]["scores"][std::string(kIntervalPresets[p])];
    CHECK(i["model_error_sd"].get<double>() ==
          Approx(std::max(floor_sd[p],
                          per_correction[p] * std::abs(paper - i["estimate"].get<double>())))
              .margin(1e-12));
    CHECK(i["measured_coverage"].get<double>() == with_model[p]);
    CHECK(i["noise_only"]["measured_coverage"].get<double>() == noise_only[p]);
    CHECK(i["noise_only"]["note"].get<std::string>().find("not a 95% interval") !=
          std::string::npos);
  }
  // Without the neighbourhood test the coverage was not measured either.
  options.uncertainty.noise_band_half_width = -1;
  CHECK(ReportToJson(Evaluate(
      {motion}, options, {},
      std::nullopt))["skiers"][0]["intervals"]["scores"]["smoothness"]["measured_coverage"]
            .is_null());
  options.uncertainty.noise_band_half_width = UncertaintyOptions().noise_band_half_width;
  options.uncertainty.noise_gate = 1;
  const nlohmann::ordered_json other =
      ReportToJson(Evaluate({motion}, options, {}, std::nullopt))["skiers"][0]["intervals"];
  CHECK(other["scores"]["smoothness"]["measured_coverage"].is_null());
  CHECK(other["scores"]["smoothness"]["noise_only"]["measured_coverage"].is_null());
  CHECK(other["measured_on"].get<std::string>().find("not measured") != std::string::npos);
  // Without the velocity's gain the intervals were not measured either: the coverage was measured
  // with the smoother's gain undone.
  SkierMotion without_gain = motion;
  without_gain.velocity_gain = VelocityGain();
  const nlohmann::ordered_json unknown = ReportToJson(
      Evaluate({without_gain}, EvaluationOptions(), {}, std::nullopt))["skiers"][0]["intervals"];
  CHECK(unknown["scores"]["smoothness"]["measured_coverage"].is_null());
  CHECK(unknown["scores"]["similarity"]["noise_only"]["measured_coverage"].is_null());
  CHECK(unknown["measured_on"].get<std::string>().find("without the velocity's smoother gain") !=
        std::string::npos);
}

TEST_CASE("evaluator/measured_coverage_is_the_one_measured_nearest_the_clips_frame_rate",
          "[evaluator]") {
  // The intervals' coverage differs with the frame rate (the noise's smoothness interval alone
  // covered 63% of held-out truths at 15 fps, 34% at 30 fps): each clip reports the row measured
  // nearest its own frame rate, within a factor of sqrt(2), and null where none was measured.
  const UncertaintyOptions defaults;
  const std::vector<MeasuredCoverage>& rows = defaults.measured_coverage;
  REQUIRE(rows.size() == 6);
  auto fps_at = [&](double fps) {
    const MeasuredCoverage* row = MeasuredCoverageAt(rows, fps);
    CHECK((row == nullptr || !row->periods_pooled));
    return row ? row->fps : 0.0;
  };
  // A clip whose periods were pooled reads the rows measured on such clips, at the same rates.
  for (const double fps : {12.5, 15.0, 29.97, 50.0}) {
    const MeasuredCoverage *pooled = MeasuredCoverageAt(rows, fps, true),
                           *one = MeasuredCoverageAt(rows, fps, false);
    REQUIRE(pooled != nullptr);
    REQUIRE(one != nullptr);
    CHECK(pooled->periods_pooled);
    CHECK(pooled->fps == one->fps);
    CHECK(pooled->skier_runs != one->skier_runs);
  }
  CHECK(MeasuredCoverageAt(rows, 10, true) == nullptr);
  CHECK(fps_at(15) == 15);
  CHECK(fps_at(12.5) == 15);
  CHECK(fps_at(20) == 15);
  CHECK(fps_at(25) == 30);
  CHECK(fps_at(29.97) == 30);
  CHECK(fps_at(50) == 60);
  CHECK(fps_at(84) == 60);
  CHECK(fps_at(10) == 0);  // 1.5 x below 15
  CHECK(fps_at(120) == 0);
  CHECK(fps_at(0) == 0);
  CHECK(fps_at(std::nan("")) == 0);
  CHECK(MeasuredCoverageAt({}, 30) == nullptr);
  CHECK(rows[0].noise_only[1] > 1.5 * rows[1].noise_only[1]);  // smoothness: 15 fps against 30
  // In the report: a clip at 15 fps gets the 15-fps row and says so; one at 10 fps gets none.
  // Asked to pool (pool_min_periods 2), NoisySkier's 4 periods read the pooled rows; its first 72
  // frames, one period, the one-period rows; a pooling measured nowhere (3) none.
  for (const double fps : {15.0, 10.0}) {
    SkierMotion motion = NoisySkier(fps);
    const nlohmann::ordered_json intervals = ReportToJson(
        Evaluate({motion}, EvaluationOptions(), {}, std::nullopt))["skiers"][0]["intervals"];
    INFO(fps << " fps: " << intervals.dump().substr(0, 1500));
    const nlohmann::ordered_json& smoothness = intervals["scores"]["smoothness"];
    const std::string measured_on = intervals["measured_on"];
    if (fps == 15) {
      CHECK_FALSE(intervals["periods_pooled"].get<bool>());
      CHECK(smoothness["measured_coverage"].get<double>() == rows[0].with_model_error[1]);
      CHECK(smoothness["noise_only"]["measured_coverage"].get<double>() == rows[0].noise_only[1]);
      CHECK(measured_on.find("35 held-out") != std::string::npos);
      CHECK(measured_on.find("at 15 fps") != std::string::npos);
      CHECK(measured_on.find("pooled") == std::string::npos);
      EvaluationOptions pooling;
      pooling.uncertainty.pool_min_periods = 2;
      const nlohmann::ordered_json pooled =
          ReportToJson(Evaluate({motion}, pooling, {}, std::nullopt))["skiers"][0]["intervals"];
      INFO("pooled: " << pooled.dump().substr(0, 1500));
      CHECK(pooled["periods_pooled"].get<bool>());
      CHECK(pooled["scores"]["smoothness"]["measured_coverage"].get<double>() ==
            rows[3].with_model_error[1]);
      CHECK(pooled["scores"]["smoothness"]["noise_only"]["measured_coverage"].get<double>() ==
            rows[3].noise_only[1]);
      const std::string pooled_on = pooled["measured_on"];
      CHECK(pooled_on.find("20 held-out") != std::string::npos);
      CHECK(pooled_on.find("periods were pooled") != std::string::npos);
      pooling.uncertainty.pool_min_periods = 3;
      CHECK(ReportToJson(Evaluate(
          {motion}, pooling, {},
          std::nullopt))["skiers"][0]["intervals"]["scores"]["smoothness"]["measured_coverage"]
                .is_null());
      // One period (the first 72 frames, the period given), asked to pool: not pooled, the rows
      // of clips of one period.
      const int frames = 72;
      motion.t_s.resize(frames);
      motion.velocity.conservativeResize(frames, Eigen::NoChange);
      for (Eigen::MatrixXd& draw : motion.velocity_noise_draws)
        draw.conservativeResize(frames, Eigen::NoChange);
      EvaluationOptions given_period;
      given_period.period_s = 48 / fps;
      given_period.uncertainty.pool_min_periods = 2;
      const nlohmann::ordered_json scored =
          ReportToJson(Evaluate({motion}, given_period, {}, std::nullopt))["skiers"][0];
      const nlohmann::ordered_json& one = scored["intervals"];
      INFO("one period: " << one.dump().substr(0, 1500));
      CHECK(scored["periods_scored"] == 1);
      CHECK_FALSE(one["periods_pooled"].get<bool>());
      CHECK(one["scores"]["smoothness"]["measured_coverage"].get<double>() ==
            rows[0].with_model_error[1]);
      const std::string one_measured_on = one["measured_on"];
      CHECK(one_measured_on.find("35 held-out") != std::string::npos);
      CHECK(one_measured_on.find("pooled") == std::string::npos);
    } else {
      CHECK(smoothness["measured_coverage"].is_null());
      CHECK(smoothness["noise_only"]["measured_coverage"].is_null());
      CHECK(measured_on.find("not measured at 10 fps") != std::string::npos);
    }
  }
}

TEST_CASE("evaluator/a_weak_track_claims_no_coverage_and_its_orders_say_so", "[evaluator]") {
  // Three skiers with noise draws; the middle one's track had weak frames. Its intervals claim no
  // measured coverage, and every neighbour order it enters is marked rests_on_weak_track; the
  // order between the other two is not.
  std::mt19937_64 random(5);
  std::vector<SkierMotion> motions;
  const std::array<double, 3> jerks = {0.0, 0.15, 0.4};
  for (int k = 0; k < 3; ++k) {
    SkierMotion motion = NoisySkier(jerks[k], static_cast<char>('a' + k), &random);
    motion.weak_track = k == 1;
    motions.push_back(motion);
  }
  const EvaluationReport report = Evaluate(motions, EvaluationOptions(), {}, std::nullopt);
  const nlohmann::ordered_json json = ReportToJson(report);
  for (const auto& skier : json["skiers"]) {
    const bool weak = skier["name"] == "b";
    INFO(skier["name"]);
    CHECK(skier["intervals"]["scores"]["combined"]["measured_coverage"].is_null() == weak);
    const std::string warnings = skier["warnings"].dump();
    CHECK((warnings.find("weak frames") != std::string::npos) == weak);
  }
  REQUIRE(json.contains("order_probability"));
  int marked = 0, unmarked = 0;
  for (const auto& [preset, orders] : json["order_probability"].items()) {
    for (const auto& order : orders) {
      const bool involves_b = order["better"] == "b" || order["worse"] == "b";
      CHECK(order["rests_on_weak_track"] == involves_b);
      (involves_b ? marked : unmarked) += 1;
    }
  }
  CHECK(marked > 0);
  CHECK(marked + unmarked == 6);  // 3 presets, 2 neighbour pairs each
}

TEST_CASE("evaluator/a_track_made_with_other_tracker_options_claims_no_coverage", "[evaluator]") {
  // Two skiers with noise draws, tracked alike but for the options: the second's were not the
  // defaults the coverage was measured with, so its intervals claim none, and say why.
  std::mt19937_64 random(7);
  std::vector<SkierMotion> motions;
  for (int k = 0; k < 2; ++k) {
    SkierMotion motion = NoisySkier(0.1 * k, static_cast<char>('a' + k), &random);
    if (k == 1) motion.tracker_not_as_calibrated = "region_weight 4";
    motions.push_back(motion);
  }
  const nlohmann::ordered_json json =
      ReportToJson(Evaluate(motions, EvaluationOptions(), {}, std::nullopt));
  for (const auto& skier : json["skiers"]) {
    const bool other = skier["name"] == "b";
    INFO(skier["name"] << " " << skier["intervals"].dump().substr(0, 400));
    for (const char* preset : {"similarity", "smoothness", "combined"})
      CHECK(skier["intervals"]["scores"][preset]["measured_coverage"].is_null() == other);
    CHECK((skier["warnings"].dump().find("region_weight 4") != std::string::npos) == other);
  }
}

TEST_CASE("evaluator/a_track_whose_frames_are_unlike_the_calibrations_claims_no_coverage",
          "[evaluator]") {
  // The same, for a track that measured its frames to be unlike the calibration's (shading):
  // the second skier's intervals claim no coverage, and its warning and measured_on say why.
  std::mt19937_64 random(7);
  std::vector<SkierMotion> motions;
  for (int k = 0; k < 2; ++k) {
    SkierMotion motion = NoisySkier(0.1 * k, static_cast<char>('a' + k), &random);
    if (k == 1) motion.frames_not_as_calibrated = "a part's brightness moved by 13%";
    motions.push_back(motion);
  }
  const nlohmann::ordered_json json =
      ReportToJson(Evaluate(motions, EvaluationOptions(), {}, std::nullopt));
  for (const auto& skier : json["skiers"]) {
    const bool unlike = skier["name"] == "b";
    INFO(skier["name"] << " " << skier["intervals"].dump().substr(0, 400));
    for (const char* preset : {"similarity", "smoothness", "combined"}) {
      CHECK(skier["intervals"]["scores"][preset]["measured_coverage"].is_null() == unlike);
      CHECK(skier["intervals"]["scores"][preset]["noise_only"]["measured_coverage"].is_null() ==
            unlike);
    }
    CHECK((skier["warnings"].dump().find("brightness moved by 13%") != std::string::npos) ==
          unlike);
    CHECK((skier["intervals"]["measured_on"].get<std::string>().find("not measured on frames") !=
           std::string::npos) == unlike);
  }
}
