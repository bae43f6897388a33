#include "evaluator/ranking.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace skiskill {
namespace {

Eigen::VectorXd AverageRanks(const Eigen::VectorXd& x) {
  const int n = static_cast<int>(x.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x[a] < x[b]; });
  Eigen::VectorXd ranks(n);
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && x[order[j + 1]] == x[order[i]]) ++j;
    for (int k = i; k <= j; ++k) ranks[order[k]] = 0.5 * (i + j) + 1;
    i = j + 1;
  }
  return ranks;
}

// Projects v onto the probability simplex (Duchi et al. 2008).
Eigen::VectorXd ProjectToSimplex(const Eigen::VectorXd& v) {
  std::vector<double> u(v.data(), v.data() + v.size());
  std::sort(u.begin(), u.end(), std::greater<>());
  double cumulative = 0, theta = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    cumulative += u[i];
    const double t = (cumulative - 1) / double(i + 1);
    if (u[i] - t > 0) theta = t;
  }
  return (v.array() - theta).max(0.0).matrix();
}

// max over the simplex of min_j d_j·w, for rows d_j of `gaps`.
Eigen::VectorXd MaxMinWeights(const Eigen::MatrixXd& gaps, double* margin) {
  const int m = static_cast<int>(gaps.cols());
  Eigen::VectorXd w = Eigen::VectorXd::Constant(m, 1.0 / m), best = w;
  double best_value = (gaps * w).minCoeff();
  const double scale = std::max(1e-12, gaps.cwiseAbs().maxCoeff());
  for (int iteration = 1; iteration <= 20000; ++iteration) {
    Eigen::Index worst = 0;
    (gaps * w).minCoeff(&worst);
    w = ProjectToSimplex(w + (0.5 / scale / std::sqrt(double(iteration))) *
                                 gaps.row(worst).transpose());
    const double value = (gaps * w).minCoeff();
    if (value > best_value) {
      best_value = value;
      best = w;
    }
  }
  *margin = best_value;
  return best;
}

}  // namespace

double KendallTauB(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const int n = static_cast<int>(x.size());
  double concordant = 0, discordant = 0, ties_x = 0, ties_y = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      if (dx == 0 && dy == 0) continue;
      if (dx == 0) {
        ++ties_x;
      } else if (dy == 0) {
        ++ties_y;
      } else if ((dx > 0) == (dy > 0)) {
        ++concordant;
      } else {
        ++discordant;
      }
    }
  }
  const double denominator =
      std::sqrt((concordant + discordant + ties_x) * (concordant + discordant + ties_y));
  return denominator > 0 ? (concordant - discordant) / denominator : 0.0;
}

double SpearmanRho(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const Eigen::ArrayXd rx = AverageRanks(x).array() - (x.size() + 1) / 2.0;
  const Eigen::ArrayXd ry = AverageRanks(y).array() - (y.size() + 1) / 2.0;
  const double denominator = std::sqrt((rx * rx).sum() * (ry * ry).sum());
  return denominator > 0 ? (rx * ry).sum() / denominator : 0.0;
}

std::optional<RankAgreement> CompareRankings(const std::vector<std::string>& found,
                                             const std::vector<std::string>& expected) {
  const int n = static_cast<int>(expected.size());
  if (n < 2 || found.size() != expected.size()) return std::nullopt;
  // x: position in the expected order; y: position in the found order, of the same name.
  Eigen::VectorXd x(n), y(n);
  for (int i = 0; i < n; ++i) {
    const auto it = std::find(found.begin(), found.end(), expected[i]);
    if (it == found.end()) return std::nullopt;
    x[i] = i;
    y[i] = static_cast<double>(it - found.begin());
  }
  RankAgreement agreement;
  agreement.kendall_tau = KendallTauB(x, y);
  agreement.spearman_rho = SpearmanRho(x, y);
  std::vector<int> permutation(n);
  std::iota(permutation.begin(), permutation.end(), 0);
  long long total = 0, kendall_extreme = 0, spearman_extreme = 0;
  auto count = [&](const std::vector<int>& p) {
    Eigen::VectorXd permuted(n);
    for (int i = 0; i < n; ++i) permuted[i] = p[i];
    ++total;
    if (std::abs(KendallTauB(x, permuted)) >= std::abs(agreement.kendall_tau) - 1e-12)
      ++kendall_extreme;
    if (std::abs(SpearmanRho(x, permuted)) >= std::abs(agreement.spearman_rho) - 1e-12)
      ++spearman_extreme;
  };
  if (n <= 9) {
    do count(permutation);
    while (std::next_permutation(permutation.begin(), permutation.end()));
  } else {
    agreement.exact = false;
    std::mt19937 rng(12345);
    for (int sample = 0; sample < 200000; ++sample) {
      std::shuffle(permutation.begin(), permutation.end(), rng);
      count(permutation);
    }
  }
  agreement.kendall_p = double(kendall_extreme) / double(total);
  agreement.spearman_p = double(spearman_extreme) / double(total);
  return agreement;
}

std::vector<std::string> RankByScore(const std::vector<std::string>& names,
                                     const std::vector<double>& scores) {
  if (names.size() != scores.size()) throw std::invalid_argument("RankByScore: one score per name");
  std::vector<int> order(names.size());
  std::iota(order.begin(), order.end(), 0);
  // A strict weak order on (finite first, higher score first, name, input position): NaN and
  // +-inf compare by name only, after every finite score. The input position only orders repeated
  // names with equal scores, which print the same.
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const bool finite_a = std::isfinite(scores[a]), finite_b = std::isfinite(scores[b]);
    if (finite_a != finite_b) return finite_a;
    if (finite_a && scores[a] != scores[b]) return scores[a] > scores[b];
    if (names[a] != names[b]) return names[a] < names[b];
    return a < b;
  });
  std::vector<std::string> ranked;
  ranked.reserve(order.size());
  for (int i : order) ranked.push_back(names[i]);
  return ranked;
}

std::vector<std::string> UnrankableNames(const std::vector<std::string>& names,
                                         const std::vector<double>& scores) {
  std::vector<std::string> unrankable;
  for (size_t i = 0; i < names.size() && i < scores.size(); ++i) {
    if (!std::isfinite(scores[i])) unrankable.push_back(names[i]);
  }
  std::sort(unrankable.begin(), unrankable.end());
  return unrankable;
}

FittedWeights FitWeights(const Eigen::MatrixXd& features) {
  const int n = static_cast<int>(features.rows());
  FittedWeights fitted;
  if (n < 2) {
    fitted.weights = Eigen::VectorXd::Constant(features.cols(),
                                               1.0 / std::max<Eigen::Index>(1, features.cols()));
    return fitted;
  }
  auto fit = [&](const std::vector<int>& skiers, double* margin) {
    Eigen::MatrixXd gaps(static_cast<int>(skiers.size()) - 1, features.cols());
    for (size_t i = 0; i + 1 < skiers.size(); ++i)
      gaps.row(i) = features.row(skiers[i]) - features.row(skiers[i + 1]);
    return MaxMinWeights(gaps, margin);
  };
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  fitted.weights = fit(all, &fitted.margin);
  fitted.reproduces_order = fitted.margin > 0;
  if (n >= 3) {
    int correct = 0, pairs = 0;
    for (int held_out = 0; held_out < n; ++held_out) {
      std::vector<int> rest;
      for (int i = 0; i < n; ++i) {
        if (i != held_out) rest.push_back(i);
      }
      double margin = 0;
      const Eigen::VectorXd w = fit(rest, &margin);
      const double held_score = features.row(held_out).dot(w);
      for (int other : rest) {
        const bool held_is_better = held_out < other;
        const double other_score = features.row(other).dot(w);
        correct += held_is_better ? held_score > other_score : held_score < other_score;
        ++pairs;
      }
    }
    fitted.cross_validated_pair_accuracy = double(correct) / pairs;
  }
  return fitted;
}

}  // namespace skiskill
