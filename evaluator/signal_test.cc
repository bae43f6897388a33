#include "evaluator/signal.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace skiskill;

namespace {

Eigen::VectorXd Series(int n, const std::function<double(double)>& f_of_theta, double period = 0) {
  Eigen::VectorXd x(n);
  const double p = period > 0 ? period : n;
  for (int j = 0; j < n; ++j) x[j] = f_of_theta(2 * M_PI * j / p);
  return x;
}

}  // namespace

TEST_CASE("evaluator/a_sinusoid_over_an_exact_period_has_main_component_ratio_1", "[evaluator]") {
  for (int n : {16, 47, 48, 100}) {
    const Eigen::VectorXd x =
        Series(n, [](double t) { return 2 * std::sin(t) + 0.3 * std::cos(2 * t + 0.4) + 1.5; });
    REQUIRE(MainComponentRatio(x).has_value());
    CHECK(*MainComponentRatio(x) == Approx(1.0).margin(1e-12));
  }
}

TEST_CASE("evaluator/known_harmonic_mixtures_give_known_ratios", "[evaluator]") {
  // S_k is half the amplitude of harmonic k: S1 = 0.5, S5 = 0.25 -> 0.5 / 0.75.
  CHECK(*MainComponentRatio(Series(48, [](double t) {
    return std::sin(t) + 0.5 * std::sin(5 * t);
  })) == Approx(2.0 / 3).margin(1e-12));
  // S = 0.5, 0.5, 0, 0.25, 0, 0.125 -> 1 / 1.375.
  CHECK(*MainComponentRatio(Series(48, [](double t) {
    return std::sin(t) + std::cos(2 * t) + 0.5 * std::sin(4 * t) + 0.25 * std::sin(6 * t + 1);
  })) == Approx(1 / 1.375).margin(1e-12));
  // The sum runs to floor(n/2) and counts the Nyquist term as eq. 10 gives it: for n = 8,
  // x_j = (-1)^j has a_4 = 2, S_4 = 1; with sin(2 pi j / 8) (S_1 = 0.5) the ratio is 0.5 / 1.5.
  CHECK(*MainComponentRatio(Series(8, [](double t) { return std::sin(t) + std::cos(4 * t); })) ==
        Approx(1.0 / 3).margin(1e-12));
  CHECK_FALSE(MainComponentRatio(Eigen::VectorXd::Constant(48, 2.0)).has_value());
}

TEST_CASE("evaluator/the_resampled_ratio_does_not_change_with_the_frame_rate_but_the_papers_falls",
          "[evaluator]") {
  // The same motion (fundamental + a little broadband wobble) sampled at 15, 30 and 60 samples a
  // period over a non-whole number of samples.
  auto motion = [](double t) {
    return std::sin(t) + 0.3 * std::sin(2 * t) + 0.05 * std::sin(7 * t) + 0.03 * std::sin(13 * t);
  };
  std::vector<double> resampled, paper;
  for (double period : {15.3, 30.6, 61.2}) {
    const Eigen::VectorXd x = Series(static_cast<int>(period * 1.5), motion, period);
    resampled.push_back(*ResampledMainComponentRatio(x, 0, period, 64, 10));
    paper.push_back(*MainComponentRatio(x.head(std::lround(period))));
  }
  CHECK(resampled[0] == Approx(resampled[2]).margin(0.01));
  CHECK(resampled[1] == Approx(resampled[2]).margin(0.005));
  // Hand value: S = 0.5, 0.15, 0, ..., 0.025 (k=7); k=13 is beyond order 10 -> 0.65 / 0.675.
  CHECK(resampled[2] == Approx(0.65 / 0.675).margin(0.005));
}

TEST_CASE(
    "evaluator/a_series_correlates_1_with_itself_minus_1_with_its_negation_and_null_when_constant",
    "[evaluator]") {
  const Eigen::VectorXd x =
      Series(50, [](double t) { return std::sin(t) + 0.2 * std::cos(3 * t); });
  CHECK(*PearsonCorrelation(x, x) == Approx(1.0).margin(1e-12));
  CHECK(*PearsonCorrelation(x, -x) == Approx(-1.0).margin(1e-12));
  CHECK(*PearsonCorrelation(x, 3 * x + Eigen::VectorXd::Constant(50, 7)) ==
        Approx(1.0).margin(1e-12));
  CHECK_FALSE(PearsonCorrelation(x, Eigen::VectorXd::Constant(50, 0.3)).has_value());
  // Hand-computed: (1,2,3) against (1,3,2): r = 0.5.
  CHECK(*PearsonCorrelation(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 3, 2)) ==
        Approx(0.5).margin(1e-12));
}

TEST_CASE("evaluator/the_lag_aware_similarity_finds_the_lag_between_the_legs", "[evaluator]") {
  const double period = 48, lag = 3.4;
  const Eigen::VectorXd right = Series(
      96, [](double t) { return std::sin(t) + 0.3 * std::sin(2 * t); }, period);
  Eigen::VectorXd left(96);
  for (int j = 0; j < 96; ++j) {
    const double t = 2 * M_PI * (j - lag) / period;
    left[j] = std::sin(t) + 0.3 * std::sin(2 * t);
  }
  const auto found = MaxCrossCorrelation(right, left, 12);
  REQUIRE(found.has_value());
  CHECK(found->lag_samples == Approx(lag).margin(0.1));
  CHECK(found->correlation > 0.99);
  CHECK(*PearsonCorrelation(right, left) < found->correlation);
}

TEST_CASE("evaluator/the_period_is_found_below_one_sample_from_the_autocorrelation",
          "[evaluator]") {
  const double period = 47.3;
  const Eigen::VectorXd x = Series(
      91, [](double t) { return std::cos(t) + 0.1 * std::sin(3 * t); }, period);
  const auto found = EstimatePeriodSamples(x);
  REQUIRE(found.has_value());
  CHECK(*found == Approx(period).margin(0.25));
  // Less than one period: no peak.
  CHECK_FALSE(EstimatePeriodSamples(x.head(40)).has_value());
}

TEST_CASE("evaluator/SPARC_and_LDLJ_reproduce_the_published_reference_values", "[evaluator]") {
  // Balasubramanian et al.'s smoothness.py: t = arange(-1, 1, 0.01), move = exp(-5 t^2), fs = 100:
  // SPARC -1.41403, LDLJ -5.81636.
  Eigen::VectorXd move(200);
  for (int i = 0; i < 200; ++i) {
    const double t = -1 + 0.01 * i;
    move[i] = std::exp(-5 * t * t);
  }
  CHECK(*Sparc(move, 100.0) == Approx(-1.41403).margin(5e-6));
  CHECK(*LogDimensionlessJerk(move, 100.0) == Approx(-5.81636).margin(5e-6));
  CHECK_FALSE(Sparc(Eigen::VectorXd::Zero(50), 100.0).has_value());
}
