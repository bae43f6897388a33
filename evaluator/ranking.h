// Rankings and how well two of them agree (Kendall tau-b, Spearman rho, exact permutation
// p-values), and weights fitted to reproduce a judged order with the largest margin.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace skiskill {

struct RankAgreement {
  double kendall_tau = 0;  // tau-b
  double spearman_rho = 0;
  double kendall_p = 1;  // two-sided: share of permutations with |tau| >= |observed|
  double spearman_p = 1;
  bool exact = true;  // p from all n! permutations (n <= 9), else 200000 seeded samples
};

// Agreement of two orders (best first) of the same names. Returns nullopt when they are not the
// same set, or have fewer than 2 names.
std::optional<RankAgreement> CompareRankings(const std::vector<std::string>& found,
                                             const std::vector<std::string>& expected);

// Kendall tau-b and Spearman rho of two score vectors (ties handled).
double KendallTauB(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
double SpearmanRho(const Eigen::VectorXd& x, const Eigen::VectorXd& y);

// Names sorted by score, highest first; equal scores by name. A score that is not finite (NaN,
// +inf or -inf: an undefined score, never a good one) ranks after every finite score, those by
// name. The result depends only on the (name, score) pairs, not on their order. Throws
// std::invalid_argument unless there is one score per name.
std::vector<std::string> RankByScore(const std::vector<std::string>& names,
                                     const std::vector<double>& scores);
// The names whose score is not finite (those RankByScore puts last), sorted.
std::vector<std::string> UnrankableNames(const std::vector<std::string>& names,
                                         const std::vector<double>& scores);

struct FittedWeights {
  Eigen::VectorXd weights;  // non-negative, sum 1, one per feature
  double margin =
      0;  // smallest score gap between consecutive skiers of the order (> 0: reproduced)
  bool reproduces_order = false;
  // Leave-one-skier-out: the share of pairs (held-out skier, other skier) that weights fitted
  // without the held-out skier order correctly. nullopt for fewer than 3 skiers.
  std::optional<double> cross_validated_pair_accuracy;
};

// features: one row per skier, in the judged order (best first). Maximises the smallest gap
// w·(f_i - f_{i+1}) over the weight simplex (projected subgradient ascent, deterministic).
FittedWeights FitWeights(const Eigen::MatrixXd& features_best_first);

}  // namespace skiskill
