#include "evaluator/ranking.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>

using namespace skiskill;

TEST_CASE("evaluator/rank_agreement_identical_reversed_and_one_swap_with_exact_p_values",
          "[evaluator]") {
  const std::vector<std::string> expected = {"a", "b", "c", "d"};
  auto same = CompareRankings(expected, expected);
  REQUIRE(same.has_value());
  CHECK(same->kendall_tau == Approx(1));
  CHECK(same->spearman_rho == Approx(1));
  CHECK(same->kendall_p == Approx(2.0 / 24));  // only the order and its reverse reach |tau| = 1
  CHECK(same->exact);
  CHECK(CompareRankings({"d", "c", "b", "a"}, expected)->kendall_tau == Approx(-1));
  const auto swap = CompareRankings({"a", "b", "d", "c"}, expected);
  CHECK(swap->kendall_tau == Approx(4.0 / 6));  // 5 concordant, 1 discordant pair
  CHECK(swap->spearman_rho == Approx(1 - 6.0 * 2 / (4 * 15)));
  CHECK_FALSE(CompareRankings({"a", "b", "x", "c"}, expected).has_value());
}

TEST_CASE("evaluator/tau_b_and_rho_handle_ties", "[evaluator]") {
  // Hand-computed: x = (1,2,3,4), y = (1,1,2,3): 5 concordant, 0 discordant, 1 tie in y:
  // tau-b = 5 / sqrt(6 * 5).
  CHECK(KendallTauB(Eigen::Vector4d(1, 2, 3, 4), Eigen::Vector4d(1, 1, 2, 3)) ==
        Approx(5 / std::sqrt(30.0)));
  CHECK(SpearmanRho(Eigen::Vector4d(1, 2, 3, 4), Eigen::Vector4d(10, 20, 30, 40)) == Approx(1));
}

TEST_CASE("evaluator/ranking_by_score_runs_best_first_with_ties_broken_by_name", "[evaluator]") {
  CHECK(RankByScore({"b", "a", "c"}, {0.5, 0.5, 0.9}) == std::vector<std::string>{"c", "a", "b"});
}

TEST_CASE("evaluator/fitted_weights_reproduce_a_judged_order_with_a_margin_and_generalise",
          "[evaluator]") {
  // Five skiers, best first. Feature 0 orders them exactly; feature 1 is noise; feature 2 reversed.
  Eigen::MatrixXd features(5, 3);
  features << 0.9, 0.3, 0.1,  //
      0.8, 0.9, 0.2,          //
      0.7, 0.1, 0.3,          //
      0.6, 0.5, 0.4,          //
      0.5, 0.2, 0.5;
  const FittedWeights fitted = FitWeights(features);
  CHECK(fitted.reproduces_order);
  CHECK(fitted.weights.sum() == Approx(1));
  CHECK(fitted.weights[0] > 0.95);
  CHECK(fitted.margin == Approx(0.1).margin(1e-3));  // the best margin: all weight on feature 0
  REQUIRE(fitted.cross_validated_pair_accuracy.has_value());
  CHECK(*fitted.cross_validated_pair_accuracy == Approx(1.0));
}

namespace {

// 40 finite scores on a coarse grid (so that many tie), named s00..s39 in a scrambled order.
void FiniteSkiers(std::vector<std::string>* names, std::vector<double>* scores) {
  std::mt19937 rng(4242);
  std::uniform_int_distribution<int> level(0, 12);
  for (int i = 0; i < 40; ++i) {
    names->push_back("s" + std::to_string(10 + (i * 17) % 40));
    scores->push_back(0.05 * level(rng) - 0.2);
  }
}

// True when `ranked` runs by score, highest first, equal scores by name.
bool RunsByScoreThenName(const std::vector<std::string>& ranked,
                         const std::map<std::string, double>& score_of) {
  for (size_t i = 0; i + 1 < ranked.size(); ++i) {
    const double a = score_of.at(ranked[i]), b = score_of.at(ranked[i + 1]);
    if (a < b || (a == b && ranked[i] > ranked[i + 1])) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("evaluator/ranking_does_not_depend_on_input_order", "[evaluator]") {
  std::vector<std::string> names;
  std::vector<double> scores;
  FiniteSkiers(&names, &scores);
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 9; ++i) {
    names.push_back("n" + std::to_string(i));
    scores.push_back(i % 3 == 0 ? nan : i % 3 == 1 ? inf : -inf);
  }
  const std::vector<std::string> reference = RankByScore(names, scores);
  REQUIRE(reference.size() == names.size());
  std::vector<int> order(names.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::string> shuffled_names;
    std::vector<double> shuffled_scores;
    for (int i : order) {
      shuffled_names.push_back(names[i]);
      shuffled_scores.push_back(scores[i]);
    }
    REQUIRE(RankByScore(shuffled_names, shuffled_scores) == reference);
  }
}

TEST_CASE("evaluator/ranking_breaks_ties_by_name", "[evaluator]") {
  std::vector<std::string> names;
  std::vector<double> scores;
  FiniteSkiers(&names, &scores);
  std::map<std::string, double> score_of;
  for (size_t i = 0; i < names.size(); ++i) score_of[names[i]] = scores[i];
  REQUIRE(score_of.size() == 40);
  const std::vector<std::string> ranked = RankByScore(names, scores);
  CHECK(RunsByScoreThenName(ranked, score_of));
  // The grid of 13 levels over 40 skiers ties many: the check above ran over ties.
  int ties = 0;
  for (size_t i = 0; i + 1 < ranked.size(); ++i)
    ties += score_of[ranked[i]] == score_of[ranked[i + 1]];
  CHECK(ties >= 20);
  CHECK(RankByScore({"b", "a", "c"}, {0.5, 0.5, 0.9}) == std::vector<std::string>{"c", "a", "b"});
  CHECK_THROWS_AS(RankByScore({"a", "b"}, {1.0}), std::invalid_argument);
}

TEST_CASE("evaluator/ranking_puts_non_finite_scores_last_and_keeps_the_finite_order",
          "[evaluator]") {
  std::vector<std::string> finite_names;
  std::vector<double> finite_scores;
  FiniteSkiers(&finite_names, &finite_scores);
  const std::vector<std::string> finite_order = RankByScore(finite_names, finite_scores);
  // 14 non-finite scores (NaN, +inf, -inf) mixed among the 40 finite ones at seeded positions.
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  std::vector<std::string> names = finite_names;
  std::vector<double> scores = finite_scores;
  std::vector<std::string> bad_names;
  std::mt19937 rng(99);
  for (int i = 0; i < 14; ++i) {
    const std::string name = "a" + std::to_string(13 - i);  // names that sort before the finite
    const double value = i % 3 == 0 ? nan : i % 3 == 1 ? inf : -inf;
    const size_t at = std::uniform_int_distribution<size_t>(0, names.size())(rng);
    names.insert(names.begin() + at, name);
    scores.insert(scores.begin() + at, value);
    bad_names.push_back(name);
  }
  std::sort(bad_names.begin(), bad_names.end());
  const std::vector<std::string> ranked = RankByScore(names, scores);
  REQUIRE(ranked.size() == 54);
  // The finite ones first, in exactly their order without the others; then the rest by name.
  CHECK(std::vector<std::string>(ranked.begin(), ranked.begin() + 40) == finite_order);
  CHECK(std::vector<std::string>(ranked.begin() + 40, ranked.end()) == bad_names);
  CHECK(UnrankableNames(names, scores) == bad_names);
  // A NaN never ranks first, even alone among two.
  CHECK(RankByScore({"a", "b"}, {nan, -5.0}) == std::vector<std::string>{"b", "a"});
  CHECK(RankByScore({"a", "b"}, {inf, 0.1}) == std::vector<std::string>{"b", "a"});
}
