#include "tracker/solve_steps.h"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <random>

#include "body/camera.h"
#include "tests/test_support.h"

using namespace skiskill;

namespace {

std::vector<int> DofsOfPart(const BodyModel& model, int part) {
  std::vector<int> dofs;
  for (int d = 0; d < kNumDofs; ++d) {
    if (model.parts[part].moved_by & (1u << d)) dofs.push_back(d);
  }
  return dofs;
}

// A pose a little away from zero, within the limits, from a fixed seed.
DofVector SomePose(const BodyModel& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  DofVector q;
  for (int d = 0; d < kNumDofs; ++d) q[d] = u(rng);
  q[0] += -2;   // the skier 17 m from the camera
  q[2] += 0.8;  // pelvis at hip height
  return ClampToLimits(model, q);
}

}  // namespace

TEST_CASE("tracker/intensity_jacobian_equals_point_jacobian_and_finite_differences",
          "[tracker][solve]") {
  const BodyModel& model = DefaultModelForTests();
  const Camera camera = DefaultCamera();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (unsigned trial = 0; trial < 6; ++trial) {
    const DofVector q = SomePose(model, 100 + trial);
    BodyData data;
    ForwardKinematics(model, q, &data);
    const auto moments = DofMoments(data);
    for (int part = 0; part < kNumParts; ++part) {
      const std::vector<int> dofs = DofsOfPart(model, part);
      const Eigen::Vector3d point_in_part(0.05 * u(rng), 0.05 * u(rng), -0.1 + 0.05 * u(rng));
      const Eigen::Vector3d point_in_world = data.world_from_part[part] * point_in_part;
      const double ix = 20 * u(rng), iy = 20 * u(rng);  // grey levels / px
      std::array<double, kMaxPartDofs> row{};
      IntensityJacobian(camera, data, moments, dofs, point_in_world, ix, iy, row.data());

      // Against the body module's point Jacobian (eq. 5) through the camera's pixel Jacobian.
      PointJacobianMatrix point_jacobian;
      PointJacobian(model, data, part, point_in_world, &point_jacobian);
      Eigen::Matrix<double, 2, 3> d_pixel;
      camera.ProjectWithJacobian(point_in_world, &d_pixel);
      const Eigen::Matrix<double, 1, kNumDofs> expected =
          Eigen::RowVector2d(ix, iy) * d_pixel * point_jacobian;
      // Against central finite differences of the projected pixel through forward kinematics.
      for (size_t k = 0; k < dofs.size(); ++k) {
        const int d = dofs[k];
        const double h = 1e-6;
        DofVector plus = q, minus = q;
        plus[d] += h;
        minus[d] -= h;
        BodyData data_plus, data_minus;
        ForwardKinematics(model, plus, &data_plus);
        ForwardKinematics(model, minus, &data_minus);
        const Eigen::Vector2d pixel_plus =
            camera.Project(data_plus.world_from_part[part] * point_in_part);
        const Eigen::Vector2d pixel_minus =
            camera.Project(data_minus.world_from_part[part] * point_in_part);
        const double numeric = Eigen::RowVector2d(ix, iy).dot((pixel_plus - pixel_minus) / (2 * h));
        INFO("part " << part << ", DOF " << kDofNames[d]);
        CHECK(row[k] == Approx(expected[d]).margin(1e-9).epsilon(1e-9));
        CHECK(row[k] == Approx(numeric).margin(1e-4).epsilon(1e-5));
      }
      // DOFs that do not move the part have no column: the point Jacobian is zero there.
      for (int d = 0; d < kNumDofs; ++d) {
        if (std::find(dofs.begin(), dofs.end(), d) == dofs.end()) CHECK(expected[d] == 0);
      }
    }
  }
}

TEST_CASE("tracker/robust_scales_are_per_part_mad_with_a_floor", "[tracker][solve]") {
  std::vector<Row> rows;
  for (int i = 1; i <= 5; ++i) {
    Row row;
    row.part = 0;
    row.residual = static_cast<float>(i % 2 ? i : -i);  // |r| = 1..5, median 3
    rows.push_back(row);
  }
  Row small;
  small.part = 2;
  small.residual = 0.1f;  // below the floor
  rows.push_back(small);
  std::array<std::vector<double>, kNumParts> scratch;
  const auto scales = RobustScales(rows, 0.5, &scratch);
  CHECK(scales[0] == Approx(1.4826 * 3).epsilon(1e-12));
  CHECK(scales[2] == Approx(0.5).epsilon(1e-12));
  CHECK(scales[1] == Approx(0.5).epsilon(1e-12));  // no rows: the floor
}

TEST_CASE("tracker/normal_equations_equal_dense_weighted_least_squares", "[tracker][solve]") {
  const BodyModel& model = DefaultModelForTests();
  std::array<std::vector<int>, kNumParts> part_dofs;
  for (int part = 0; part < kNumParts; ++part) part_dofs[part] = DofsOfPart(model, part);
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0, 1);
  std::vector<Row> rows;
  for (int i = 0; i < 200; ++i) {
    Row row;
    row.part = i % kNumParts;
    row.residual = static_cast<float>(3 * n(rng) + (i % 17 == 0 ? 40 : 0));  // a few outliers
    row.weight_set = i % 3 ? 1.f : 3.f;
    for (size_t k = 0; k < part_dofs[row.part].size(); ++k) row.jacobian[k] = n(rng);
    rows.push_back(row);
  }
  std::array<double, kNumParts> scales;
  for (int part = 0; part < kNumParts; ++part) scales[part] = 2 + 0.1 * part;
  const double k = 0.7;
  NormalEquations equations;
  BuildNormalEquations(rows, scales, part_dofs, k, &equations);
  // Dense: J (rows x 22), W diagonal, r.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows.size(), kNumDofs);
  Eigen::VectorXd w(rows.size()), r(rows.size());
  double cost = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    for (size_t c = 0; c < part_dofs[row.part].size(); ++c)
      J(i, part_dofs[row.part][c]) = row.jacobian[c];
    const double s = scales[row.part], u = std::abs(row.residual) / s;
    w[i] = row.weight_set * (u <= k ? 1 : k / u) / (s * s);
    r[i] = row.residual;
    cost += row.weight_set * (u <= k ? 0.5 * u * u : k * u - 0.5 * k * k);
  }
  const Eigen::MatrixXd H = J.transpose() * w.asDiagonal() * J;
  const Eigen::VectorXd b = J.transpose() * w.asDiagonal() * r;
  CHECK((equations.hessian - H).cwiseAbs().maxCoeff() <= 1e-9 * H.cwiseAbs().maxCoeff());
  CHECK((equations.gradient - b).cwiseAbs().maxCoeff() <= 1e-9 * b.cwiseAbs().maxCoeff());
  CHECK(equations.cost == Approx(cost).epsilon(1e-9));
  CHECK(RobustCost(rows, scales, k) == Approx(cost).epsilon(1e-9));
  CHECK(equations.rows == 200);
  CHECK(equations.inliers < 200);  // the outliers are not inliers
  // The IRLS gradient is the derivative of the robust cost in the residuals: a small change of
  // the residuals along J dq changes the cost by b·dq.
  const DofVector dq = DofVector::Constant(1e-4);
  std::vector<Row> moved = rows;
  for (size_t i = 0; i < rows.size(); ++i)
    moved[i].residual += static_cast<float>((J.row(i) * dq)(0));
  CHECK(RobustCost(moved, scales, k) - cost == Approx(b.dot(dq)).epsilon(2e-2));
}

TEST_CASE("tracker/damped_step_solves_the_system_and_refuses_a_non_finite_one",
          "[tracker][solve]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  Eigen::Matrix<double, 40, kNumDofs> M;
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j) M(i, j) = n(rng);
  const DofMatrix A = M.transpose() * M + DofMatrix::Identity();
  DofVector gradient;
  for (int d = 0; d < kNumDofs; ++d) gradient[d] = n(rng);
  std::array<bool, kNumDofs> frozen{};
  DofVector step;
  REQUIRE(DampedStep(A, gradient, 0, frozen, &step));
  CHECK((A * step + gradient).cwiseAbs().maxCoeff() <= 1e-9);
  // Damping shortens the step; frozen DOFs do not move and the rest solve the reduced system.
  DofVector damped;
  REQUIRE(DampedStep(A, gradient, 1.0, frozen, &damped));
  CHECK(damped.norm() < step.norm());
  frozen[7] = frozen[12] = true;
  REQUIRE(DampedStep(A, gradient, 0, frozen, &step));
  CHECK(step[7] == 0);
  CHECK(step[12] == 0);
  const DofVector residual = A * step + gradient;
  for (int d = 0; d < kNumDofs; ++d) {
    if (!frozen[d]) CHECK(std::abs(residual[d]) <= 1e-9);
  }
  // A NaN in the system or the gradient, or an indefinite system: no step.
  frozen = {};
  DofMatrix bad = A;
  bad(3, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(DampedStep(bad, gradient, 1e-3, frozen, &step));
  DofVector bad_gradient = gradient;
  bad_gradient[0] = std::numeric_limits<double>::infinity();
  CHECK_FALSE(DampedStep(A, bad_gradient, 1e-3, frozen, &step));
  DofMatrix indefinite = A;
  indefinite(5, 5) = -1e6;
  CHECK_FALSE(DampedStep(indefinite, gradient, 0, frozen, &step));
}

TEST_CASE("tracker/uncertainty_is_the_covariance_and_refuses_a_singular_matrix",
          "[tracker][solve]") {
  DofMatrix A = DofMatrix::Zero();
  for (int d = 0; d < kNumDofs; ++d) A(d, d) = (d + 1) * (d + 1);
  std::array<double, kNumDofs> se{};
  double condition = 0;
  REQUIRE(Uncertainty(A, &se, &condition));
  for (int d = 0; d < kNumDofs; ++d) CHECK(se[d] == Approx(1.0 / (d + 1)).epsilon(1e-12));
  CHECK(condition == Approx(1).epsilon(1e-9));  // unit diagonal after scaling
  A(0, 1) = A(1, 0) = 2 * 0.999;  // correlated DOFs 0 and 1: ill-conditioned, still definite
  REQUIRE(Uncertainty(A, &se, &condition));
  CHECK(condition == Approx(1.999 / 0.001).epsilon(1e-6));
  A(0, 1) = A(1, 0) = 2.5;  // now indefinite
  CHECK_FALSE(Uncertainty(A, &se, &condition));
  A = DofMatrix::Identity();
  A(4, 4) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(Uncertainty(A, &se, &condition));
}

namespace {

// Rows of one part and set whose samples are S = gain T + offset + J q + noise: linear in q, so
// the compensated residual's Jacobian can be checked exactly by differences.
struct LinearRows {
  std::vector<double> templates, base;        // T and S at q = 0
  std::vector<std::array<double, kMaxPartDofs>> jacobians;
  std::vector<Row> At(const Eigen::Matrix<double, kMaxPartDofs, 1>& q, int part, int set) const {
    std::vector<Row> rows(templates.size());
    for (size_t i = 0; i < rows.size(); ++i) {
      double sample = base[i];
      for (int c = 0; c < kMaxPartDofs; ++c) sample += jacobians[i][c] * q[c];
      rows[i].part = part;
      rows[i].set = set;
      rows[i].template_grey = static_cast<float>(templates[i]);
      rows[i].residual = static_cast<float>(sample - templates[i]);
      rows[i].jacobian = jacobians[i];
    }
    return rows;
  }
};

LinearRows MakeRows(int n, double gain, double offset, double noise, double template_std,
                    unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  LinearRows rows;
  for (int i = 0; i < n; ++i) {
    const double t = 120 + template_std * normal(rng);
    rows.templates.push_back(t);
    rows.base.push_back(gain * t + offset + noise * normal(rng));
    std::array<double, kMaxPartDofs> j;
    for (double& v : j) v = 5 * normal(rng);
    rows.jacobians.push_back(j);
  }
  return rows;
}

}  // namespace

TEST_CASE("tracker/brightness_compensation_takes_out_a_parts_gain_and_offset",
          "[tracker][solve]") {
  BrightnessOptions options;
  options.min_template_std_grey = 3;
  // Anchors of part 2 lit 30% brighter and 12 grey up; frame-to-frame rows of part 5 likewise.
  const LinearRows lit = MakeRows(200, 1.3, 12, 1.0, 20, 1);
  std::vector<Row> rows = lit.At(Eigen::Matrix<double, kMaxPartDofs, 1>::Zero(), 2, 1);
  const std::vector<Row> frame_rows =
      lit.At(Eigen::Matrix<double, kMaxPartDofs, 1>::Zero(), 5, 0);
  rows.insert(rows.end(), frame_rows.begin(), frame_rows.end());
  CompensateBrightness(options, &rows);
  double square_sum = 0;
  for (int i = 0; i < 200; ++i) square_sum += rows[i].residual * rows[i].residual;
  INFO("anchor residual RMS after compensation: " << std::sqrt(square_sum / 200) << " grey");
  CHECK(std::sqrt(square_sum / 200) < 1.1);  // the noise's 1.0, less the two fitted DOFs
  // The frame-to-frame rows are left alone unless asked ...
  for (int i = 200; i < 400; ++i) CHECK(rows[i].residual == frame_rows[i - 200].residual);
  // ... and compensated when asked.
  options.frame_to_frame = true;
  std::vector<Row> both = frame_rows;
  CompensateBrightness(options, &both);
  square_sum = 0;
  for (const Row& row : both) square_sum += row.residual * row.residual;
  CHECK(std::sqrt(square_sum / 200) < 1.1);

  // A flat template (a plain suit) has no gain to see: the offset alone is taken out.
  const LinearRows flat = MakeRows(100, 1.0, -9, 0.5, 1, 2);
  std::vector<Row> flat_rows = flat.At(Eigen::Matrix<double, kMaxPartDofs, 1>::Zero(), 3, 1);
  CompensateBrightness(options, &flat_rows);
  double mean = 0;
  for (const Row& row : flat_rows) mean += row.residual / 100.0;
  CHECK(std::abs(mean) < 1e-4);
  // Too few rows: left as they are.
  std::vector<Row> few = flat.At(Eigen::Matrix<double, kMaxPartDofs, 1>::Zero(), 3, 1);
  few.resize(options.min_rows_for_offset - 1);
  const float before = few[0].residual;
  CompensateBrightness(options, &few);
  CHECK(few[0].residual == before);
}

TEST_CASE("tracker/brightness_compensation_ignores_an_occluded_patch", "[tracker][solve]") {
  BrightnessOptions options;
  options.min_template_std_grey = 3;
  LinearRows rows = MakeRows(200, 0.8, 5, 1.0, 20, 3);
  for (int i = 0; i < 30; ++i) rows.base[i] = 250;  // 15% of the part behind something white
  std::vector<Row> compensated = rows.At(Eigen::Matrix<double, kMaxPartDofs, 1>::Zero(), 1, 1);
  CompensateBrightness(options, &compensated);
  double square_sum = 0;
  for (int i = 30; i < 200; ++i) square_sum += compensated[i].residual * compensated[i].residual;
  INFO("unoccluded residual RMS: " << std::sqrt(square_sum / 170) << " grey");
  CHECK(std::sqrt(square_sum / 170) < 1.2);
  for (int i = 0; i < 30; ++i) CHECK(compensated[i].residual > 50);  // still outliers
}

TEST_CASE("tracker/part_brightness_change_is_the_anchors_mean_share_and_ignores_noise_and_blur",
          "[tracker][solve]") {
  const Eigen::Matrix<double, kMaxPartDofs, 1> zero =
      Eigen::Matrix<double, kMaxPartDofs, 1>::Zero();
  auto rows_of = [&](const LinearRows& linear, int part, int set, size_t count) {
    std::vector<Row> rows = linear.At(zero, part, set);
    rows.resize(std::min(count, rows.size()));
    return rows;
  };
  std::vector<Row> rows;
  auto add = [&rows](const std::vector<Row>& more) {
    rows.insert(rows.end(), more.begin(), more.end());
  };
  add(rows_of(MakeRows(201, 1.2, 0, 0, 20, 1), 2, 1, 201));  // lit 20% brighter, exactly
  add(rows_of(MakeRows(200, 1.0, 0, 8, 20, 2), 4, 1, 200));  // sensor noise of 8 grey alone
  add(rows_of(MakeRows(200, 1.5, 0, 0, 20, 3), 5, 0, 200));  // frame-to-frame rows: not anchors
  add(rows_of(MakeRows(200, 1.5, 0, 0, 20, 4), 6, 1, 11));   // 11 anchors: too few
  LinearRows occluded = MakeRows(200, 0.8, 0, 1.0, 20, 5);   // 20% darker, 15% of it hidden
  for (int i = 0; i < 30; ++i) occluded.base[i] = 250;
  add(rows_of(occluded, 1, 1, 200));
  // Blur on a skewed texture (mostly dark, a few bright flecks): contrast halved about its mean,
  // which moves its median but not its mean.
  LinearRows blurred;
  double template_mean = 0;
  for (int i = 0; i < 200; ++i) {
    const double u = (i + 0.5) / 200;
    blurred.templates.push_back(80 + 120 * u * u * u);
    template_mean += blurred.templates.back() / 200;
  }
  for (double t : blurred.templates)
    blurred.base.push_back(template_mean + 0.5 * (t - template_mean));
  blurred.jacobians.resize(200);
  add(rows_of(blurred, 7, 1, 200));
  const std::array<double, kNumParts> changes = PartBrightnessChanges(BrightnessOptions(), rows);
  CHECK(changes[2] == Approx(0.2).margin(1e-6));
  CHECK(std::abs(changes[4]) < 0.02);  // 8 grey of noise on a 120-grey part: its median ~0.7 grey
  CHECK(changes[5] == 0);
  CHECK(changes[6] == 0);
  CHECK(changes[1] == Approx(-0.2).margin(0.005));  // the hidden 15% are trimmed off
  CHECK(changes[7] != 0);
  CHECK(std::abs(changes[7]) < 0.01);
  CHECK(changes[0] == 0);  // no rows at all
}

TEST_CASE("tracker/brightness_compensated_jacobian_equals_finite_differences",
          "[tracker][solve]") {
  // With the templates fixed the compensation is a fixed projection of the residuals, so the
  // compensated rows' Jacobian is exact: checked column by column.
  BrightnessOptions options;
  options.min_template_std_grey = 3;
  for (const double template_std : {20.0, 1.0}) {  // gain and offset; offset alone
    const LinearRows rows = MakeRows(60, 1.1, 3, 0.5, template_std, 4);
    Eigen::Matrix<double, kMaxPartDofs, 1> q = Eigen::Matrix<double, kMaxPartDofs, 1>::Zero();
    std::vector<Row> at = rows.At(q, 4, 1);
    CompensateBrightness(options, &at);
    const double h = 1e-3;
    for (int c = 0; c < kMaxPartDofs; ++c) {
      Eigen::Matrix<double, kMaxPartDofs, 1> plus = q, minus = q;
      plus[c] += h;
      minus[c] -= h;
      std::vector<Row> a = rows.At(plus, 4, 1), b = rows.At(minus, 4, 1);
      CompensateBrightness(options, &a);
      CompensateBrightness(options, &b);
      for (size_t i = 0; i < at.size(); ++i) {
        const double difference = (a[i].residual - b[i].residual) / (2 * h);
        CHECK(difference == Approx(at[i].jacobian[c]).margin(2e-2));
      }
    }
  }
}

TEST_CASE("tracker/damped_step_turns_with_the_world_about_its_vertical", "[tracker][solve]") {
  // Turning the world frame by theta about its vertical turns the pelvis's horizontal position
  // (trunk.tx, trunk.ty) by theta and adds theta to the heading, whose Jacobian column is
  // unchanged: the normal equations become T A T^T and T g, and the step must become T step.
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  Eigen::Matrix<double, 60, kNumDofs> M;
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j) M(i, j) = n(rng);
  // Depth poorly determined beside the lateral position, as from a camera looking along x.
  M.col(0) *= 0.02;
  const DofMatrix A = M.transpose() * M + 1e-3 * DofMatrix::Identity();
  DofVector gradient;
  for (int d = 0; d < kNumDofs; ++d) gradient[d] = n(rng);
  const double theta = 0.7;
  DofMatrix turn = DofMatrix::Identity();
  turn.block<2, 2>(0, 0) << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  const std::array<bool, kNumDofs> frozen{};
  for (const double lambda : {1e-3, 1.0, 100.0}) {
    INFO("lambda " << lambda);
    DofVector step, turned_step;
    REQUIRE(DampedStep(A, gradient, lambda, frozen, &step));
    REQUIRE(DampedStep(turn * A * turn.transpose(), turn * gradient, lambda, frozen, &turned_step));
    CHECK((turned_step - turn * step).cwiseAbs().maxCoeff() <= 1e-9 * step.cwiseAbs().maxCoeff());
  }
}

namespace {

// s(n) = 1 + c . Y(n) of `order` (the model CompensateShading fits).
double ShadingOf(int order, const std::array<double, 8>& c, const Eigen::Vector3d& n) {
  double y[8];
  const int m = ShadingBasis(order, n, y, nullptr);
  double s = 1;
  for (int j = 0; j < m; ++j) s += c[j] * y[j];
  return s;
}

Eigen::Vector3d RandomUnit(std::mt19937* rng) {
  std::normal_distribution<double> normal(0, 1);
  Eigen::Vector3d n(normal(*rng), normal(*rng), normal(*rng));
  return n.normalized();
}

void SetNormals(const Eigen::Vector3d& now, const Eigen::Vector3d& seen, Row* row) {
  for (int k = 0; k < 3; ++k) {
    row->normal_now_in_world[k] = static_cast<float>(now[k]);
    row->normal_seen_in_world[k] = static_cast<float>(seen[k]);
  }
}

}  // namespace

TEST_CASE("tracker/shading_basis_gradient_equals_finite_differences", "[tracker][solve]") {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector3d n = RandomUnit(&rng);
    double y[8], gradient[24];
    REQUIRE(ShadingBasis(2, n, y, gradient) == 8);
    CHECK(ShadingBasis(1, n, y, nullptr) == 3);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      Eigen::Vector3d plus = n, minus = n;
      plus[k] += h;
      minus[k] -= h;
      double yp[8], ym[8];
      ShadingBasis(2, plus, yp, nullptr);
      ShadingBasis(2, minus, ym, nullptr);
      for (int j = 0; j < 8; ++j)
        CHECK((yp[j] - ym[j]) / (2 * h) == Approx(gradient[3 * j + k]).margin(1e-6));
    }
  }
}

TEST_CASE("tracker/shading_fit_recovers_a_shared_light_and_takes_it_out", "[tracker][solve]") {
  // 600 anchors on several parts, each of its own albedo, seen first under normal n_seen and now
  // under a turned normal n_now, lit by one light (order 2, a directional light and some of the
  // quadratic terms), 1 grey level of noise; 10% of them behind something white.
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> albedo(60, 180);
  const std::array<double, 8> light = {0.25, 0.1, 0.4, 0.05, -0.04, 0.03, 0.02, 0.06};
  std::vector<Row> rows;
  std::vector<double> lit_now;  // A s(n_now): what an anchor shows now, unoccluded
  for (int i = 0; i < 600; ++i) {
    Eigen::Vector3d seen = RandomUnit(&rng);
    if (seen.z() < 0) seen = -seen;  // lit surfaces mostly, as a camera sees them
    const Eigen::Vector3d now = (seen + 0.5 * RandomUnit(&rng)).normalized();
    const double a = albedo(rng);
    Row row;
    row.part = i % 7;
    row.set = 1;
    row.template_grey = static_cast<float>(a * ShadingOf(2, light, seen) + noise(rng));
    lit_now.push_back(a * ShadingOf(2, light, now));
    const double sample = i % 10 == 3 ? 255.0 : lit_now.back() + noise(rng);
    row.residual = static_cast<float>(sample - row.template_grey);
    SetNormals(now, seen, &row);
    rows.push_back(row);
  }
  // A frame-to-frame row and a row without normals are left alone.
  Row frame_row = rows[0];
  frame_row.set = 0;
  Row no_normal = rows[1];
  no_normal.normal_now_in_world = {0, 0, 0};
  rows.push_back(frame_row);
  rows.push_back(no_normal);

  ShadingOptions options;
  options.order = 2;
  ShadingFit fit;
  REQUIRE(FitShading(options, rows, nullptr, &fit));
  INFO("fitted on " << fit.rows << " rows");
  CHECK(fit.rows >= 530);  // the occluded 60 left out, few others
  for (int j = 0; j < 8; ++j) CHECK(fit.coefficients[j] == Approx(light[j]).margin(0.03));

  BodyData data;  // the Jacobian's rotation term needs axes; the residuals do not
  ForwardKinematics(DefaultModelForTests(), DofVector::Zero(), &data);
  std::array<std::vector<int>, kNumParts> part_dofs;
  std::vector<Row> compensated = rows;
  ApplyShading(options, fit.coefficients, data, part_dofs, &compensated);
  double square_sum = 0;
  int n = 0;
  for (int i = 0; i < 600; ++i) {
    if (i % 10 == 3) {  // still an outlier, by what the white thing hides
      CHECK(compensated[i].residual == Approx(255 - lit_now[i]).margin(4));
      continue;
    }
    square_sum += compensated[i].residual * compensated[i].residual;
    ++n;
  }
  const double rms = std::sqrt(square_sum / n);
  INFO("residual RMS after compensation " << rms << " grey");
  CHECK(rms < 2.0);  // the noise of S and T, sqrt(2) x 1 grey, scaled by the shading
  double before = 0;
  for (int i = 0; i < 600; ++i) {
    if (i % 10 != 3) before += rows[i].residual * rows[i].residual;
  }
  CHECK(std::sqrt(before / n) > 10 * rms);  // the light changed the anchors far more than that
  CHECK(compensated[600].residual == rows[600].residual);
  CHECK(compensated[601].residual == rows[601].residual);

  // Too few rows: no fit, the prior's light kept.
  std::vector<Row> few(rows.begin(), rows.begin() + options.min_rows - 1);
  ShadingFit prior;
  prior.coefficients[2] = 0.3;
  CHECK_FALSE(FitShading(options, few, &prior, &fit));
  CHECK(fit.coefficients[2] == 0.3);
}

TEST_CASE("tracker/shading_fit_keeps_the_pooled_light_where_a_frame_cannot_see_it",
          "[tracker][solve]") {
  // A frame whose parts have not turned (n_now = n_seen) says nothing of the light: with the
  // earlier frames' light and information as its prior, the fit stays there, where alone it
  // stays near none.
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0, 1);
  std::vector<Row> rows;
  for (int i = 0; i < 300; ++i) {
    Eigen::Vector3d n = RandomUnit(&rng);
    if (n.z() < 0) n = -n;
    Row row;
    row.set = 1;
    row.template_grey = 100;
    row.residual = static_cast<float>(noise(rng));
    SetNormals(n, n, &row);
    rows.push_back(row);
  }
  ShadingOptions options;
  ShadingFit alone, pooled, prior;
  REQUIRE(FitShading(options, rows, nullptr, &alone));
  for (int j = 0; j < 8; ++j) CHECK(std::abs(alone.coefficients[j]) < 0.05);
  prior.coefficients = {0.5, 0.2, 0.8, 0, 0, 0, 0, 0};
  prior.information.diagonal().setConstant(1e4);
  REQUIRE(FitShading(options, rows, &prior, &pooled));
  for (int j = 0; j < 8; ++j)
    CHECK(pooled.coefficients[j] == Approx(prior.coefficients[j]).margin(0.02));
  // Its information is the prior's and the frame's.
  CHECK(pooled.information(0, 0) >= prior.information(0, 0));
}

TEST_CASE("tracker/shading_compensated_jacobian_equals_finite_differences", "[tracker][solve]") {
  // Anchors on the body at pose q: the sample S(q) = A s(n_now(q)) under the true light, its
  // Jacobian dS/dq by differences (what the image gradient gives in the tracker); compensated
  // with another light held, the residual S - T s(n_now(q)) / s(n_seen) has the Jacobian that
  // ApplyShading says (the normal turning with each rotational DOF). Under the true light held,
  // the residual is zero.
  const BodyModel& model = DefaultModelForTests();
  const std::array<double, 8> truth = {0.3, -0.2, 0.5, 0.05, 0.02, -0.03, 0.04, 0.05};
  const std::array<double, 8> light = {0.1, 0.3, 0.2, -0.05, 0.06, 0.02, -0.04, 0.1};
  ShadingOptions options;
  options.order = 2;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> albedo(60, 180);
  std::array<std::vector<int>, kNumParts> part_dofs;
  for (int part = 0; part < kNumParts; ++part) part_dofs[part] = DofsOfPart(model, part);
  struct Anchor {
    int part;
    Eigen::Vector3d normal_in_part, normal_seen;
    double albedo;
  };
  std::vector<Anchor> anchors;
  for (int part = 0; part < kNumParts; ++part) {
    for (int k = 0; k < 3; ++k)
      anchors.push_back({part, RandomUnit(&rng), RandomUnit(&rng), albedo(rng)});
  }
  const DofVector q = SomePose(model, 21);
  auto rows_at = [&](const DofVector& x) {
    BodyData data;
    ForwardKinematics(model, x, &data);
    std::vector<Row> rows;
    for (const Anchor& anchor : anchors) {
      const Eigen::Vector3d now =
          data.world_from_part[anchor.part].linear() * anchor.normal_in_part;
      Row row;
      row.part = anchor.part;
      row.set = 1;
      row.template_grey =
          static_cast<float>(anchor.albedo * ShadingOf(2, truth, anchor.normal_seen));
      row.residual =
          static_cast<float>(anchor.albedo * ShadingOf(2, truth, now) - row.template_grey);
      SetNormals(now, anchor.normal_seen, &row);
      rows.push_back(row);
    }
    return rows;
  };
  const double h = 1e-3;  // the residuals are floats: a smaller step is lost in their rounding
  std::vector<Row> at = rows_at(q);
  // dS/dq by differences, as the rows' uncompensated Jacobian.
  for (int part = 0; part < kNumParts; ++part) {
    for (size_t k = 0; k < part_dofs[part].size(); ++k) {
      DofVector plus = q, minus = q;
      plus[part_dofs[part][k]] += h;
      minus[part_dofs[part][k]] -= h;
      const std::vector<Row> a = rows_at(plus), b = rows_at(minus);
      for (size_t i = 0; i < at.size(); ++i) {
        if (at[i].part == part) at[i].jacobian[k] = (a[i].residual - b[i].residual) / (2 * h);
      }
    }
  }
  BodyData data;
  ForwardKinematics(model, q, &data);
  std::vector<Row> exact = at;
  ApplyShading(options, truth, data, part_dofs, &exact);
  for (const Row& row : exact) CHECK(std::abs(row.residual) < 1e-3);
  std::vector<Row> compensated = at;
  ApplyShading(options, light, data, part_dofs, &compensated);
  int checked = 0, moved = 0;
  for (int part = 0; part < kNumParts; ++part) {
    for (size_t k = 0; k < part_dofs[part].size(); ++k) {
      DofVector plus = q, minus = q;
      plus[part_dofs[part][k]] += h;
      minus[part_dofs[part][k]] -= h;
      std::vector<Row> a = rows_at(plus), b = rows_at(minus);
      ApplyShading(options, light, data, part_dofs, &a);  // the normals are a's own
      ApplyShading(options, light, data, part_dofs, &b);
      for (size_t i = 0; i < at.size(); ++i) {
        if (at[i].part != part) continue;
        const double difference = (a[i].residual - b[i].residual) / (2 * h);
        INFO("part " << part << " dof " << kDofNames[part_dofs[part][k]]);
        CHECK(difference == Approx(compensated[i].jacobian[k]).epsilon(2e-3).margin(2e-2));
        ++checked;
        moved += std::abs(difference) > 1;
      }
    }
  }
  CHECK(checked > 100);
  CHECK(moved > checked / 4);  // the columns checked are not all zero
}
