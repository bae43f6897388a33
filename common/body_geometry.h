// Facts of the body that code without a body model needs (the evaluator, the generator): the
// rotation order of every joint and the default skier's leg dimensions. body/model/skier.yaml and
// its meshes are the source; body/body_model_test.cc checks that these agree with them.
#pragma once

#include <Eigen/Geometry>

namespace skiskill {

// Rz(rz)·Ry(ry)·Rx(rx): a joint's rotation relative to its parent (docs/contracts.md).
inline Eigen::Matrix3d RotationZyx(double rz, double ry, double rx) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The default skier's legs, in metres: hips at (0, +-hip_half_width_m, 0) of the pelvis, each knee
// thigh_m below its hip, the sole shank_m below the knee (the lower leg with its foot).
struct LegDimensions {
  double hip_half_width_m = 0.09;
  double thigh_m = 0.42;
  double shank_m = 0.45;
  constexpr double hip_to_sole_m() const { return thigh_m + shank_m; }
};
inline constexpr LegDimensions kDefaultLegs{};

}  // namespace skiskill
