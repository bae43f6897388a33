#include "evaluator/ranking.h"

#include <catch2/catch.hpp>

using namespace skiskill;

TEST_CASE("rank agreement: identical, reversed and one swap, with exact p-values", "[evaluator]") {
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

TEST_CASE("tau-b and rho handle ties", "[evaluator]") {
  // Hand-computed: x = (1,2,3,4), y = (1,1,2,3): 5 concordant, 0 discordant, 1 tie in y:
  // tau-b = 5 / sqrt(6 * 5).
  CHECK(KendallTauB(Eigen::Vector4d(1, 2, 3, 4), Eigen::Vector4d(1, 1, 2, 3)) ==
        Approx(5 / std::sqrt(30.0)));
  CHECK(SpearmanRho(Eigen::Vector4d(1, 2, 3, 4), Eigen::Vector4d(10, 20, 30, 40)) == Approx(1));
}

TEST_CASE("ranking by score runs best first with ties broken by name", "[evaluator]") {
  CHECK(RankByScore({"b", "a", "c"}, {0.5, 0.5, 0.9}) == std::vector<std::string>{"c", "a", "b"});
}

TEST_CASE("fitted weights reproduce a judged order with a margin and generalise", "[evaluator]") {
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
