#include "body/body_model.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/error.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

DofVector RandomPose(std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  DofVector q;
  for (int d = 0; d < kNumDofs; ++d) {
    const JointLimit& limit = DefaultModelForTests().limits[d];
    const double lower = std::max(limit.lower, -2.0), upper = std::min(limit.upper, 2.0);
    q[d] = lower + (upper - lower) * unit(*rng);
  }
  return q;
}

Eigen::Vector3d PartPointInWorld(const DofVector& q, int part,
                                 const Eigen::Vector3d& point_in_part) {
  BodyData data;
  ForwardKinematics(DefaultModelForTests(), q, &data);
  return data.world_from_part[part] * point_in_part;
}

Eigen::Vector3d FootInWorld(const DofVector& q, const char* lower_leg) {
  return PartPointInWorld(q, PartIndex(lower_leg), {0, 0, -0.45});
}

}  // namespace

TEST_CASE("the default model has docs/contracts.md's parts, DOFs and a few thousand triangles",
          "[body]") {
  const BodyModel& model = DefaultModelForTests();
  CHECK(model.parts[PartIndex("r_lower_leg")].parent == PartIndex("r_upper_leg"));
  CHECK(model.parts[PartIndex("l_upper_arm")].joint_in_parent.isApprox(
      Eigen::Vector3d(0, 0.19, 0.5)));
  CHECK(model.total_triangles() > 2000);
  CHECK(model.total_triangles() < 6000);
  for (const Mesh& mesh : model.meshes) CHECK(mesh.uvs.size() == mesh.positions_in_part.size());
}

TEST_CASE("forward kinematics matches hand-computed poses", "[body]") {
  DofVector q = DofVector::Zero();
  q[DofIndexOrDie("trunk.tx")] = 1.0;
  q[DofIndexOrDie("trunk.tz")] = 0.9;
  // Zero pose: the right knee hangs 0.42 m below the right hip.
  CHECK(PartPointInWorld(q, PartIndex("r_lower_leg"), Eigen::Vector3d::Zero())
            .isApprox(Eigen::Vector3d(1.0, -0.09, 0.48), 1e-12));
  // Trunk twist of 90 degrees: the right hip (0, -0.09, 0) goes to (+0.09, 0, 0) + pelvis.
  q[DofIndexOrDie("trunk.rz")] = M_PI / 2;
  CHECK(PartPointInWorld(q, PartIndex("r_upper_leg"), Eigen::Vector3d::Zero())
            .isApprox(Eigen::Vector3d(1.09, 0.0, 0.9), 1e-12));
  // Then a hip flexion of -90 degrees swings the right knee forward, which is now +y in W.
  q[DofIndexOrDie("r_upper_leg.ry")] = -M_PI / 2;
  CHECK(PartPointInWorld(q, PartIndex("r_lower_leg"), Eigen::Vector3d::Zero())
            .isApprox(Eigen::Vector3d(1.09, 0.42, 0.9), 1e-12));
}

TEST_CASE("positive knee flexion moves the foot backward", "[body]") {
  DofVector q = DofVector::Zero();
  q[DofIndexOrDie("r_lower_leg.ry")] = 0.5;
  CHECK(FootInWorld(q, "r_lower_leg").x() < -0.2);
  CHECK(FootInWorld(q, "r_lower_leg").x() == Approx(-0.45 * std::sin(0.5)).margin(1e-12));
}

TEST_CASE("negative hip ry flexes the hip: the knee goes forward", "[body]") {
  DofVector q = DofVector::Zero();
  q[DofIndexOrDie("l_upper_leg.ry")] = -0.6;
  CHECK(PartPointInWorld(q, PartIndex("l_lower_leg"), Eigen::Vector3d::Zero()).x() > 0.2);
}

TEST_CASE("positive rx on both upper legs moves both feet to the skier's left", "[body]") {
  DofVector q = DofVector::Zero();
  const Eigen::Vector3d right_before = FootInWorld(q, "r_lower_leg");
  const Eigen::Vector3d left_before = FootInWorld(q, "l_lower_leg");
  q[DofIndexOrDie("r_upper_leg.rx")] = 0.3;
  q[DofIndexOrDie("l_upper_leg.rx")] = 0.3;
  CHECK(FootInWorld(q, "r_lower_leg").y() > right_before.y() + 0.2);
  CHECK(FootInWorld(q, "l_lower_leg").y() > left_before.y() + 0.2);
}

TEST_CASE("positive trunk ry leans the trunk forward", "[body]") {
  DofVector q = DofVector::Zero();
  q[DofIndexOrDie("trunk.ry")] = 0.3;
  CHECK(PartPointInWorld(q, 0, {0, 0, 0.7}).x() > 0.15);
}

TEST_CASE("point Jacobians match central differences at random poses", "[body]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-0.15, 0.15);
  BodyData data;
  for (int trial = 0; trial < 20; ++trial) {
    const DofVector q = RandomPose(&rng);
    ForwardKinematics(DefaultModelForTests(), q, &data);
    for (int part = 0; part < kNumParts; ++part) {
      const Eigen::Vector3d point_in_part(offset(rng), offset(rng), offset(rng) - 0.2);
      PointJacobianMatrix jacobian;
      PointJacobian(DefaultModelForTests(), data, part, data.world_from_part[part] * point_in_part,
                    &jacobian);
      PointJacobianMatrix numeric;
      const double h = 1e-6;
      for (int d = 0; d < kNumDofs; ++d) {
        DofVector plus = q, minus = q;
        plus[d] += h;
        minus[d] -= h;
        numeric.col(d) = (PartPointInWorld(plus, part, point_in_part) -
                          PartPointInWorld(minus, part, point_in_part)) /
                         (2 * h);
      }
      INFO("trial " << trial << " part " << kPartNames[part]);
      CHECK((jacobian - numeric).norm() <= 1e-6 * std::max(1.0, numeric.norm()));
    }
  }
}

TEST_CASE("limits are checked and clamped per DOF", "[body]") {
  DofVector q = DofVector::Zero();
  CHECK(FirstDofOutsideLimits(DefaultModelForTests(), q) == -1);
  q[DofIndexOrDie("l_lower_leg.ry")] = -0.2;  // a hyper-extended knee
  CHECK(FirstDofOutsideLimits(DefaultModelForTests(), q) == DofIndexOrDie("l_lower_leg.ry"));
  CHECK(ClampToLimits(DefaultModelForTests(), q)[DofIndexOrDie("l_lower_leg.ry")] == 0.0);
}

TEST_CASE("a malformed body model file is refused with file and field", "[body]") {
  const fs::path dir =
      fs::temp_directory_path() / ("skiskill_body_bad_model_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in(DefaultBodyModelPath());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto expect_error = [&](const std::string& bad_text, const std::string& fragment,
                          const std::string& file_named = "model.yaml") {
    const fs::path path = dir / "model.yaml";
    std::ofstream(path) << bad_text;
    try {
      LoadBodyModel(path.string());
      FAIL("expected an InputError with '" << fragment << "'");
    } catch (const InputError& error) {
      INFO(error.what());
      CHECK(std::string(error.what()).find(fragment) != std::string::npos);
      CHECK(error.file() == (dir / file_named).string());
    }
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string copy = text;
    copy.replace(copy.find(from), from.size(), to);
    return copy;
  };
  expect_error(replaced("dofs: [ry]", "dofs: [ry, rx]"), "not one of docs/contracts.md's 22");
  expect_error(replaced("l_lower_leg.ry: [0.0, 2.5]", "l_lower_leg.ry: [2.5, 0.0]"),
               "line 77, field limits.l_lower_leg.ry: the lower limit must be below the upper");
  expect_error(replaced("l_lower_leg.ry: [0.0, 2.5]", "l_lower_leg.ry: [1.0, 1.0]"),
               "the lower limit must be below the upper");
  // Every value goes through the strict reader: file, line and field, never "bad conversion".
  expect_error(replaced("trunk.rx: [-0.8, 0.8]", "trunk.rx: [-0.8, wide]"),
               "line 59, field limits.trunk.rx[1]: expected a number in [-3.2, 3.2], found wide");
  expect_error(replaced("trunk.rx: [-0.8, 0.8]", "trunk.rx: [-0.8, 0.8, 1]"),
               "line 59, field limits.trunk.rx: expected a list of 2 numbers");
  expect_error(replaced("trunk.rx: [-0.8, 0.8]", "trunk.rx: {lower: 1}"),
               "line 59, field limits.trunk.rx: expected a list of 2 numbers");
  expect_error(replaced("trunk.tx: [-1000, 1000]", "trunk.tx: [-1e9, 1000]"),
               "field limits.trunk.tx[0]: expected a number in [-10000, 10000]");
  expect_error(replaced("trunk.rx: [-0.8, 0.8]", "trunk.rx: [-0.8, 0.8]\n  trunk.rx: [-1, 1]"),
               "line 60, field limits.trunk.rx: duplicate key 'trunk.rx' (first at line 59)");
  expect_error(replaced("joint_in_parent: [0, -0.19, 0.50]", "joint_in_parent: [0, -0.19, 50]"),
               "line 14, field parts[1].joint_in_parent[2]: expected a number in [-2, 2]");
  expect_error(replaced("joint_in_parent: [0, -0.19, 0.50]", "joint_in_parent: 3"),
               "line 14, field parts[1].joint_in_parent: expected a list of 3 numbers");
  expect_error(replaced("parent: trunk", "parent: [trunk]"),
               "line 13, field parts[1].parent: expected a text value, found a list");
  expect_error(replaced("dofs: [rx, ry]", "dofs: [rx, {ry: 1}]"),
               "line 15, field parts[1].dofs[1]: expected a text value, found a map");
  expect_error(replaced("dofs: [rx, ry]", "dofs: [rx, rx]"), "field parts[1].dofs[1]: 'rx' listed");
  expect_error(replaced("    mesh: meshes/upper_arm.obj\n", ""), "field parts[1].mesh: missing");
  expect_error(replaced("name: default-skier", "name: {a: 1}"),
               "line 5, field name: expected a text value");
  expect_error(replaced("name: r_upper_arm", "name: r_wing"), "unknown part 'r_wing'");
  expect_error(text, "cannot read the mesh", "meshes/trunk.obj");  // no meshes/ beside the copy
  expect_error("parts: [", "not valid YAML");
}

TEST_CASE("the default skier's legs are common/body_geometry.h's kDefaultLegs", "[body]") {
  const BodyModel& model = DefaultModelForTests();
  for (const char* side : {"r", "l"}) {
    const Part& hip = model.parts[PartIndex(std::string(side) + "_upper_leg")];
    const Part& knee = model.parts[PartIndex(std::string(side) + "_lower_leg")];
    CHECK(std::abs(hip.joint_in_parent.y()) == kDefaultLegs.hip_half_width_m);
    CHECK(hip.joint_in_parent.z() == 0);
    CHECK(-knee.joint_in_parent.z() == kDefaultLegs.thigh_m);
    // The lower leg's mesh (foot included) reaches shank_m below the knee (float vertices).
    float lowest = 0;
    for (const Eigen::Vector3f& p : model.meshes[PartIndex(knee.name)].positions_in_part)
      lowest = std::min(lowest, p.z());
    CHECK(-lowest == Approx(kDefaultLegs.shank_m).margin(1e-6));
  }
  // RotationZyx is Rz·Ry·Rx (the evaluator's and the body's single definition).
  const Eigen::Matrix3d r = RotationZyx(0.3, -0.2, 0.1);
  CHECK(r.isApprox(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                       Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                       Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                   1e-15));
}
