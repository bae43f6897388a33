#include "tracker/solve_steps.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace skiskill {
namespace {

constexpr int kTrimRounds = 2;  // CompensateBrightness: trim-and-fit rounds
// The pelvis's horizontal position: trunk.tx, then trunk.ty.
constexpr int kTrunkX = 0;
static_assert(kDofNames[kTrunkX] == "trunk.tx" && kDofNames[kTrunkX + 1] == "trunk.ty");

// Huber's IRLS weight and cost at u = |r| / scale.
double HuberWeight(double u, double k) { return u <= k ? 1.0 : k / u; }
double HuberCost(double u, double k) { return u <= k ? 0.5 * u * u : k * u - 0.5 * k * k; }

}  // namespace

double Median(std::vector<double>* values) {
  if (values->empty()) return 0;
  auto middle = values->begin() + values->size() / 2;
  std::nth_element(values->begin(), middle, values->end());
  return *middle;
}

std::array<Eigen::Vector3d, kNumDofs> DofMoments(const BodyData& data) {
  std::array<Eigen::Vector3d, kNumDofs> moments;
  for (int d = 0; d < kNumDofs; ++d)
    moments[d] = data.origin_in_world[d].cross(data.axis_in_world[d]);
  return moments;
}

void IntensityJacobian(const Camera& camera, const BodyData& data,
                       const std::array<Eigen::Vector3d, kNumDofs>& moments,
                       const std::vector<int>& dofs, const Eigen::Vector3d& point_in_world,
                       double ix, double iy, double* jacobian) {
  const Eigen::Vector3d point_in_cam = camera.cam_from_world * point_in_world;
  const double inv_z = 1 / point_in_cam.z();
  // Eq. 3: the image gradient times d(pixel)/d(point), in the camera frame, then in W ...
  const Eigen::Vector3d g_in_cam(
      ix * camera.fx * inv_z, iy * camera.fy * inv_z,
      -(ix * camera.fx * point_in_cam.x() + iy * camera.fy * point_in_cam.y()) * inv_z * inv_z);
  const Eigen::Vector3d g = camera.cam_from_world.linear().transpose() * g_in_cam;
  // ... and eq. 5's Jacobian takes it to the DOFs that move the part.
  const Eigen::Vector3d p_cross_g = point_in_world.cross(g);
  for (size_t k = 0; k < dofs.size(); ++k) {
    const int d = dofs[k];
    jacobian[k] = IsTranslationDof(d) ? g.dot(data.axis_in_world[d])
                                      : data.axis_in_world[d].dot(p_cross_g) + moments[d].dot(g);
  }
}

namespace {

// The rows of each (part, set), by index.
std::array<std::array<std::vector<int>, 2>, kNumParts> RowGroups(const std::vector<Row>& rows) {
  std::array<std::array<std::vector<int>, 2>, kNumParts> groups;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i)
    groups[rows[i].part][rows[i].set == 0 ? 0 : 1].push_back(i);
  return groups;
}

// The robust gain and offset of one group of rows (at least min_rows_for_offset of them): a
// median offset at gain 1 to start; then twice, keep the rows within trim_scales robust scales of
// the current fit (what an occluded patch or a wrong match puts far out is left out) and fit again
// by least squares, with an offset alone when the group or its templates are too small for a gain
// or the gain would leave its range. *fitted: the rows of the last fit; returns whether it has a
// gain.
bool FitGroup(const BrightnessOptions& options, const std::vector<Row>& rows,
              const std::vector<int>& group, double* gain, double* offset,
              std::vector<int>* fitted) {
  const bool gain_wanted = static_cast<int>(group.size()) >= options.min_rows_for_gain;
  auto fit = [&](const std::vector<int>& members) {
    double n = 0, st = 0, ss = 0, stt = 0, sst = 0;
    for (int i : members) {
      const Row& row = rows[i];
      const double t = row.template_grey, sample = row.residual + row.template_grey;
      n += 1, st += t, ss += sample, stt += t * t, sst += sample * t;
    }
    const double mean_t = st / n, mean_s = ss / n, var_t = stt / n - mean_t * mean_t;
    *gain = 1;
    const double std_t = std::sqrt(std::max(0.0, var_t));
    const bool gain_seen = gain_wanted && std_t >= options.min_template_std_grey;
    if (gain_seen) {
      *gain = std::clamp((sst / n - mean_t * mean_s) / var_t, options.min_gain, options.max_gain);
    }
    *offset = mean_s - *gain * mean_t;
    return gain_seen && *gain > options.min_gain && *gain < options.max_gain;
  };
  std::vector<double> deviations;
  *gain = 1;
  for (int i : group) deviations.push_back(rows[i].residual);
  *offset = Median(&deviations);
  bool has_gain = false;
  *fitted = group;
  for (int round = 0; round < kTrimRounds; ++round) {
    deviations.clear();
    auto deviation = [&](const Row& row) {
      return std::abs(row.residual + row.template_grey - *gain * row.template_grey - *offset);
    };
    for (int i : group) deviations.push_back(deviation(rows[i]));
    const double limit = options.trim_scales * std::max(1e-6, 1.4826 * Median(&deviations));
    std::vector<int> kept;
    for (int i : group) {
      if (deviation(rows[i]) <= limit) kept.push_back(i);
    }
    if (static_cast<int>(kept.size()) < options.min_rows_for_offset) break;
    *fitted = std::move(kept);
    has_gain = fit(*fitted);
  }
  return has_gain;
}

}  // namespace

void CompensateBrightness(const BrightnessOptions& options, std::vector<Row>* rows) {
  const auto groups = RowGroups(*rows);
  std::vector<int> fitted;
  for (const auto& part_groups : groups) {
    for (int set = 0; set < 2; ++set) {
      const std::vector<int>& group = part_groups[set];
      if (set == 0 && !options.frame_to_frame) continue;
      if (static_cast<int>(group.size()) < options.min_rows_for_offset) continue;
      double gain, offset;
      const bool has_gain = FitGroup(options, *rows, group, &gain, &offset, &fitted);
      // The projection onto span(T, 1) (or span(1)) over the fitted rows, applied to each
      // Jacobian column: J -= B (B^T B)^-1 B^T J.
      const int columns = kMaxPartDofs;
      Eigen::Matrix2d btb = Eigen::Matrix2d::Zero();
      Eigen::Matrix<double, 2, kMaxPartDofs> btj = Eigen::Matrix<double, 2, kMaxPartDofs>::Zero();
      for (int i : fitted) {
        const Row& row = (*rows)[i];
        const Eigen::Vector2d b(has_gain ? row.template_grey : 0.0, 1.0);
        btb += b * b.transpose();
        for (int c = 0; c < columns; ++c) btj.col(c) += b * row.jacobian[c];
      }
      if (!has_gain) btb(0, 0) = 1;  // the gain's row is all zero: keep the system regular
      const Eigen::Matrix<double, 2, kMaxPartDofs> coefficients = btb.ldlt().solve(btj);
      for (int i : group) {
        Row& row = (*rows)[i];
        row.residual = static_cast<float>(row.residual + row.template_grey -
                                          gain * row.template_grey - offset);
      }
      // Every row of the group moves with a and b, trimmed or not: each gets the correction.
      for (int i : group) {
        Row& row = (*rows)[i];
        const Eigen::Vector2d b(has_gain ? row.template_grey : 0.0, 1.0);
        for (int c = 0; c < columns; ++c) row.jacobian[c] -= b.dot(coefficients.col(c));
      }
    }
  }
}

std::array<double, kNumParts> PartBrightnessChanges(const BrightnessOptions& options,
                                                    const std::vector<Row>& rows) {
  const auto groups = RowGroups(rows);
  std::array<double, kNumParts> changes{};
  std::vector<int> fitted;
  for (int part = 0; part < kNumParts; ++part) {
    const std::vector<int>& anchors = groups[part][1];
    if (static_cast<int>(anchors.size()) < std::max(1, options.min_rows_for_gain)) continue;
    double gain, offset;
    FitGroup(options, rows, anchors, &gain, &offset, &fitted);
    // The fit's mean sample less its mean template (a least-squares line with an offset passes
    // through the means), over the mean template.
    double residual_sum = 0, template_sum = 0;
    for (int i : fitted) {
      residual_sum += rows[i].residual;
      template_sum += rows[i].template_grey;
    }
    if (template_sum < 1) continue;  // a black part: no brightness to change by a share
    changes[part] = residual_sum / template_sum;
  }
  return changes;
}

int ShadingBasis(int order, const Eigen::Vector3d& n, double* y, double* gradient) {
  const double x = n.x(), yy = n.y(), z = n.z();
  y[0] = x, y[1] = yy, y[2] = z;
  if (gradient) {
    const double g[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::copy(g, g + 9, gradient);
  }
  if (order < 2) return 3;
  y[3] = x * yy, y[4] = x * z, y[5] = yy * z, y[6] = x * x - yy * yy, y[7] = 3 * z * z - 1;
  if (gradient) {
    const double g[15] = {yy, x, 0, z, 0, x, 0, z, yy, 2 * x, -2 * yy, 0, 0, 0, 6 * z};
    std::copy(g, g + 15, gradient + 9);
  }
  return 8;
}

namespace {

constexpr int kMaxBasis = 8;
using Basis = Eigen::Matrix<double, kMaxBasis, 1>;

Eigen::Vector3d NormalOf(const std::array<float, 3>& v) {
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// An anchor row with normals, with Y(n_now) and Y(n_seen).
struct ShadedRow {
  int row;
  Basis y_now, y_seen;
};

// The rows FitShading and ApplyShading work on; *m the basis's size.
std::vector<ShadedRow> ShadedRows(const ShadingOptions& options, const std::vector<Row>& rows,
                                  int* m) {
  std::vector<ShadedRow> members;
  double y[kMaxBasis];
  *m = ShadingBasis(options.order, Eigen::Vector3d::UnitZ(), y, nullptr);
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    const Row& row = rows[i];
    if (row.set == 0 || NormalOf(row.normal_now_in_world).squaredNorm() < 0.25 ||
        NormalOf(row.normal_seen_in_world).squaredNorm() < 0.25) {
      continue;
    }
    ShadedRow member{i, Basis::Zero(), Basis::Zero()};
    ShadingBasis(options.order, NormalOf(row.normal_now_in_world), member.y_now.data(), nullptr);
    ShadingBasis(options.order, NormalOf(row.normal_seen_in_world), member.y_seen.data(), nullptr);
    members.push_back(member);
  }
  return members;
}

double Shading(const ShadingOptions& options, int m, const Basis& y, const Basis& c) {
  return std::max(options.min_shading, 1 + y.head(m).dot(c.head(m)));
}

// S - T s(n_now) / s(n_seen) of one row under light c.
double ShadedDeviation(const ShadingOptions& options, int m, const Row& row,
                       const ShadedRow& member, const Basis& c) {
  const double sample = row.residual + row.template_grey;
  return sample - row.template_grey * Shading(options, m, member.y_now, c) /
                      Shading(options, m, member.y_seen, c);
}

}  // namespace

bool FitShading(const ShadingOptions& options, const std::vector<Row>& rows,
                const ShadingFit* prior, ShadingFit* fit) {
  constexpr int kGaussNewtonSteps = 3;  // per trim round, from the last round's light
  int m = 3;
  const std::vector<ShadedRow> members = ShadedRows(options, rows, &m);
  *fit = ShadingFit();
  if (prior) fit->coefficients = prior->coefficients;
  if (static_cast<int>(members.size()) < options.min_rows) return false;
  Basis c = Basis::Zero(), centre = Basis::Zero();
  for (int j = 0; j < m; ++j) c[j] = centre[j] = fit->coefficients[j];
  const Eigen::MatrixXd prior_information =
      prior ? Eigen::MatrixXd(prior->information.topLeftCorner(m, m)) : Eigen::MatrixXd::Zero(m, m);
  auto deviation = [&](size_t k) {
    return ShadedDeviation(options, m, rows[members[k].row], members[k], c);
  };
  // Least squares in c (Gauss-Newton, with the ridge and the prior), on the rows kept: a fit on
  // all, then twice: keep the rows within trim_scales robust scales of it and fit again.
  std::vector<char> kept(members.size(), 1);
  std::vector<double> deviations;
  Eigen::MatrixXd information;
  int used = 0;
  for (int round = 0; round <= kTrimRounds; ++round) {
    deviations.clear();
    for (size_t k = 0; k < members.size(); ++k) {
      if (kept[k]) deviations.push_back(std::abs(deviation(k)));
    }
    used = static_cast<int>(deviations.size());
    if (used < options.min_rows) return false;
    const double scale = std::max(1.0, 1.4826 * Median(&deviations));
    const double ridge = 1 / (options.coefficient_sigma * options.coefficient_sigma);
    // Neighbouring anchors' errors are alike (a texture misfit spans a patch), so the rows count
    // as fewer independent ones.
    const double per_error = 1 / options.rows_per_independent_error;
    auto cost = [&](const Basis& x) {
      double sum = 0;
      for (size_t k = 0; k < members.size(); ++k) {
        if (!kept[k]) continue;
        const double r = ShadedDeviation(options, m, rows[members[k].row], members[k], x) / scale;
        sum += per_error * r * r;
      }
      const Eigen::VectorXd from_centre = (x - centre).head(m);
      return sum + from_centre.dot(prior_information * from_centre) +
             ridge * x.head(m).squaredNorm();
    };
    for (int step = 0; step < kGaussNewtonSteps; ++step) {
      // In units of the robust scale, so that the prior's information adds to it.
      Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(m, m);
      Eigen::VectorXd jtr = Eigen::VectorXd::Zero(m);
      for (size_t k = 0; k < members.size(); ++k) {
        if (!kept[k]) continue;
        const ShadedRow& member = members[k];
        const double t = rows[member.row].template_grey;
        const double s_now = Shading(options, m, member.y_now, c);
        const double s_seen = Shading(options, m, member.y_seen, c);
        // d deviation / dc = -T (Y(n_now) - (s_now / s_seen) Y(n_seen)) / s_seen.
        const Eigen::VectorXd j =
            -t / scale * (member.y_now.head(m) - (s_now / s_seen) * member.y_seen.head(m)) / s_seen;
        jtj += per_error * j * j.transpose();
        jtr += per_error * j * (deviation(k) / scale);
      }
      information = jtj;
      Eigen::MatrixXd a = jtj + prior_information;
      a.diagonal().array() += ridge;
      const Eigen::VectorXd g = jtr + prior_information * (c - centre).head(m) + ridge * c.head(m);
      Eigen::VectorXd delta = a.ldlt().solve(-g);
      if (!delta.allFinite()) return false;
      // Halved until it lowers the cost: where s(n) is held at min_shading the cost is flat, and a
      // full step runs away there.
      const double before = cost(c);
      Basis trial = c;
      bool lowered = false;
      for (int halving = 0; halving < 8 && !lowered; ++halving, delta *= 0.5) {
        trial.head(m) = c.head(m) + delta;
        lowered = cost(trial) < before;
      }
      if (!lowered) break;
      c = trial;
    }
    if (round == kTrimRounds) break;
    deviations.clear();
    for (size_t k = 0; k < members.size(); ++k) deviations.push_back(std::abs(deviation(k)));
    const double limit = options.trim_scales * std::max(1e-6, 1.4826 * Median(&deviations));
    for (size_t k = 0; k < members.size(); ++k) kept[k] = std::abs(deviation(k)) <= limit;
  }
  if (!c.allFinite()) return false;
  fit->rows = used;
  for (int j = 0; j < m; ++j) fit->coefficients[j] = c[j];
  fit->information.setZero();
  fit->information.topLeftCorner(m, m) = information + prior_information;
  return true;
}

void ApplyShading(const ShadingOptions& options, const std::array<double, 8>& coefficients,
                  const BodyData& data, const std::array<std::vector<int>, kNumParts>& part_dofs,
                  std::vector<Row>* rows) {
  int m = 3;
  const std::vector<ShadedRow> members = ShadedRows(options, *rows, &m);
  Basis c = Basis::Zero();
  for (int j = 0; j < m; ++j) c[j] = coefficients[j];
  for (const ShadedRow& member : members) {
    Row& row = (*rows)[member.row];
    const Eigen::Vector3d n_now = NormalOf(row.normal_now_in_world);
    double y[kMaxBasis], gradient[3 * kMaxBasis];
    ShadingBasis(options.order, n_now, y, gradient);
    Eigen::Vector3d ds_dn = Eigen::Vector3d::Zero();
    for (int j = 0; j < m; ++j)
      ds_dn += c[j] * Eigen::Vector3d(gradient[3 * j], gradient[3 * j + 1], gradient[3 * j + 2]);
    const double s_seen = Shading(options, m, member.y_seen, c);
    const double t = row.template_grey;
    row.residual = static_cast<float>(ShadedDeviation(options, m, row, member, c));
    if (1 + member.y_now.head(m).dot(c.head(m)) <= options.min_shading) continue;  // held there
    const std::vector<int>& dofs = part_dofs[row.part];
    for (size_t k = 0; k < dofs.size(); ++k) {
      const int d = dofs[k];
      if (IsTranslationDof(d)) continue;
      row.jacobian[k] -= t / s_seen * ds_dn.dot(data.axis_in_world[d].cross(n_now));
    }
  }
}

std::array<double, kNumParts> RobustScales(const std::vector<Row>& rows, double min_scale,
                                           std::array<std::vector<double>, kNumParts>* scratch) {
  for (std::vector<double>& m : *scratch) m.clear();
  for (const Row& row : rows) (*scratch)[row.part].push_back(std::abs(row.residual));
  std::array<double, kNumParts> scales;
  for (int part = 0; part < kNumParts; ++part)
    scales[part] = std::max(min_scale, 1.4826 * Median(&(*scratch)[part]));
  return scales;
}

double RobustCost(const std::vector<Row>& rows, const std::array<double, kNumParts>& scales,
                  double huber_k) {
  double cost = 0;
  for (const Row& row : rows)
    cost += row.weight_set * HuberCost(std::abs(row.residual) / scales[row.part], huber_k);
  return cost;
}

void BuildNormalEquations(const std::vector<Row>& rows, const std::array<double, kNumParts>& scales,
                          const std::array<std::vector<int>, kNumParts>& part_dofs, double huber_k,
                          NormalEquations* equations) {
  DofMatrix& H = equations->hessian;
  DofVector& b = equations->gradient;
  H.setZero();
  b.setZero();
  equations->cost = 0;
  equations->inlier_square_sum = 0;
  equations->inliers = 0;
  equations->rows = static_cast<int>(rows.size());
  for (const Row& row : rows) {
    const double s = scales[row.part];
    const double u = std::abs(row.residual) / s;
    const double w = row.weight_set * HuberWeight(u, huber_k) / (s * s);
    equations->cost += row.weight_set * HuberCost(u, huber_k);
    const std::vector<int>& dofs = part_dofs[row.part];
    for (size_t a = 0; a < dofs.size(); ++a) {
      const double wa = w * row.jacobian[a];
      b[dofs[a]] += wa * row.residual;
      for (size_t c = a; c < dofs.size(); ++c) H(dofs[a], dofs[c]) += wa * row.jacobian[c];
    }
    if (u <= 3) {
      equations->inlier_square_sum += row.residual * row.residual;
      ++equations->inliers;
    }
  }
  // Rows fill the upper triangle in part_dofs order (ascending): mirror it.
  H.triangularView<Eigen::StrictlyLower>() = H.transpose().triangularView<Eigen::StrictlyLower>();
}

bool DampedStep(const DofMatrix& A, const DofVector& gradient, double lambda,
                const std::array<bool, kNumDofs>& frozen, DofVector* step) {
  // Marquardt's scaling is diag(A), but for the pelvis's horizontal position, whose 2x2 block of
  // A is its own scaling: diag(A) alone would damp trunk.tx and trunk.ty each by its own curvature,
  // and those trade places as the world frame turns about its vertical, so the step would depend
  // on which way the world's x axis was chosen. With the block, turning the world turns the step.
  DofMatrix scaling = A.diagonal().asDiagonal();
  scaling.block<2, 2>(kTrunkX, kTrunkX) = A.block<2, 2>(kTrunkX, kTrunkX);
  DofMatrix damped = A + lambda * scaling;
  DofVector rhs = gradient;
  for (int d = 0; d < kNumDofs; ++d) {
    if (!frozen[d]) continue;
    damped.row(d).setZero();
    damped.col(d).setZero();
    damped(d, d) = 1;
    rhs[d] = 0;
  }
  if (!damped.allFinite() || !rhs.allFinite()) return false;
  const Eigen::LDLT<DofMatrix> ldlt(damped);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  *step = -ldlt.solve(rhs);
  return step->allFinite();
}

bool Uncertainty(const DofMatrix& A, std::array<double, kNumDofs>* standard_error,
                 double* condition_number) {
  if (!A.allFinite() || (A.diagonal().array() <= 0).any()) return false;
  const Eigen::LLT<DofMatrix> llt(A);
  if (llt.info() != Eigen::Success) return false;
  const DofMatrix covariance = llt.solve(DofMatrix::Identity());
  for (int d = 0; d < kNumDofs; ++d) (*standard_error)[d] = std::sqrt(covariance(d, d));
  const DofVector inv_sqrt_diag = A.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<DofMatrix> eigen(
      inv_sqrt_diag.asDiagonal() * A * inv_sqrt_diag.asDiagonal(), Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (!(smallest > 0)) return false;
  *condition_number = eigen.eigenvalues().maxCoeff() / smallest;
  return covariance.allFinite() && std::isfinite(*condition_number);
}

}  // namespace skiskill
