#include "tracker/solve_steps.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace skiskill {
namespace {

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
  DofMatrix damped = A;
  damped.diagonal() += lambda * A.diagonal();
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
