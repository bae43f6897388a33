#include "body/body_model.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "common/data_dir.h"
#include "common/error.h"
#include "common/yaml_reader.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

constexpr std::array<std::string_view, kNumJointCoordinates> kCoordinateNames = {"tx", "ty", "tz",
                                                                                 "rx", "ry", "rz"};

// Ranges of a body model file: joint offsets within a body's size, rotation limits within a
// turn and a little, translation limits within the scenario world.
constexpr double kMaxJointOffsetM = 2.0;
constexpr double kMaxRotationLimitRad = 3.2;
constexpr double kMaxTranslationLimitM = 1e4;

}  // namespace

int BodyModel::total_triangles() const {
  int total = 0;
  for (const Mesh& mesh : meshes) total += mesh.num_triangles();
  return total;
}

std::string DefaultBodyModelPath() {
  return (DataDir() / "body" / "model" / "skier.yaml").string();
}

int PartIndex(std::string_view name) {
  for (int i = 0; i < kNumParts; ++i) {
    if (kPartNames[i] == name) return i;
  }
  return -1;
}

BodyModel LoadBodyModel(const std::string& path) {
  const YamlMap root(LoadYamlFile(path), path, "");
  root.AllowOnly({"name", "parts", "limits"});
  root.Require({"parts", "limits"});
  BodyModel model;
  model.name = root.String("name", fs::path(path).stem().string());

  std::array<bool, kNumParts> defined{};
  std::array<bool, kNumDofs> dof_defined{};
  std::array<std::string, kNumParts> parent_names;
  std::array<std::string, kNumParts> parent_where;
  for (const YamlMap& node : root.MapList("parts")) {
    node.AllowOnly({"name", "parent", "joint_in_parent", "dofs", "mesh"});
    node.Require({"name", "joint_in_parent", "dofs", "mesh"});
    const std::string name = node.String("name", "");
    const int index = PartIndex(name);
    if (index < 0) throw InputError(path, node.Where("name"), "unknown part '" + name + "'");
    if (defined[index])
      throw InputError(path, node.Where("name"), "part '" + name + "' defined twice");
    defined[index] = true;
    Part& part = model.parts[index];
    part.name = name;
    part.dof.fill(-1);
    parent_names[index] = node.String("parent", "");
    parent_where[index] = node.Where("parent");
    const std::vector<double> offset =
        node.Numbers("joint_in_parent", {}, 3, -kMaxJointOffsetM, kMaxJointOffsetM);
    part.joint_in_parent = Eigen::Vector3d(offset[0], offset[1], offset[2]);
    const std::vector<std::string> coordinates = node.StringList("dofs");
    if (coordinates.empty())
      throw InputError(path, node.Where("dofs"), "expected a list such as [rx, ry]");
    for (size_t i = 0; i < coordinates.size(); ++i) {
      const std::string& coordinate = coordinates[i];
      int c = 0;
      while (c < kNumJointCoordinates && kCoordinateNames[c] != coordinate) ++c;
      const std::optional<int> dof = DofIndex(name + "." + coordinate);
      if (c == kNumJointCoordinates || !dof) {
        throw InputError(
            path, node.ItemWhere("dofs", i),
            "'" + coordinate + "' is not one of docs/contracts.md's 22 parameters for " + name);
      }
      if (part.dof[c] >= 0)
        throw InputError(path, node.ItemWhere("dofs", i), "'" + coordinate + "' listed twice");
      part.dof[c] = *dof;
      dof_defined[*dof] = true;
    }
    const std::string mesh = node.String("mesh", "");
    if (mesh.empty()) throw InputError(path, node.Where("mesh"), "missing mesh file");
    part.mesh_path = (fs::path(path).parent_path() / mesh).string();
  }
  for (int i = 0; i < kNumParts; ++i) {
    if (!defined[i])
      throw InputError(path, "field parts", "missing part '" + std::string(kPartNames[i]) + "'");
  }
  for (int d = 0; d < kNumDofs; ++d) {
    if (!dof_defined[d]) {
      throw InputError(path, "field parts",
                       "no part declares the DOF '" + std::string(kDofNames[d]) + "'");
    }
  }
  // Parents: the root is the trunk; every other parent must precede its child in kPartNames.
  for (int i = 0; i < kNumParts; ++i) {
    if (i == 0) {
      if (!parent_names[0].empty())
        throw InputError(path, parent_where[0], "the trunk is the root: parent must be ~");
      continue;
    }
    const int parent = PartIndex(parent_names[i]);
    if (parent < 0 || parent >= i) {
      throw InputError(path, parent_where[i],
                       "parent '" + parent_names[i] + "' must be an earlier part of the tree");
    }
    model.parts[i].parent = parent;
  }
  for (int i = 0; i < kNumParts; ++i) {
    Part& part = model.parts[i];
    part.moved_by = part.parent >= 0 ? model.parts[part.parent].moved_by : 0u;
    for (int c = 0; c < kNumJointCoordinates; ++c) {
      if (part.dof[c] >= 0) part.moved_by |= 1u << part.dof[c];
    }
  }

  const YamlMap limits = root.Map("limits");
  std::array<bool, kNumDofs> limit_defined{};
  for (const std::string& name : limits.Keys()) {
    const std::optional<int> dof = DofIndex(name);
    if (!dof) throw InputError(path, limits.Where(name.c_str()), "unknown DOF '" + name + "'");
    const double range = IsTranslationDof(*dof) ? kMaxTranslationLimitM : kMaxRotationLimitRad;
    const std::vector<double> pair = limits.Numbers(name.c_str(), {}, 2, -range, range);
    if (pair.size() != 2)
      throw InputError(path, limits.Where(name.c_str()), "expected [lower, upper]");
    const JointLimit limit{pair[0], pair[1]};
    if (!(limit.lower < limit.upper)) {
      throw InputError(path, limits.Where(name.c_str()),
                       "the lower limit must be below the upper limit");
    }
    model.limits[*dof] = limit;
    limit_defined[*dof] = true;
  }
  for (int d = 0; d < kNumDofs; ++d) {
    if (!limit_defined[d]) {
      throw InputError(path, "field limits",
                       "missing limits for '" + std::string(kDofNames[d]) + "'");
    }
  }
  for (int i = 0; i < kNumParts; ++i) model.meshes[i] = LoadMesh(model.parts[i].mesh_path);
  return model;
}

void ForwardKinematics(const BodyModel& model, const DofVector& q, BodyData* data) {
  for (int i = 0; i < kNumParts; ++i) {
    const Part& part = model.parts[i];
    auto value = [&](int c) { return part.dof[c] >= 0 ? q[part.dof[c]] : 0.0; };
    Eigen::Isometry3d world_from_joint =
        part.parent >= 0 ? data->world_from_part[part.parent] : Eigen::Isometry3d::Identity();
    world_from_joint.translation() += world_from_joint.linear() * part.joint_in_parent;
    for (int c = kTx; c <= kTz; ++c) {
      if (part.dof[c] < 0) continue;
      const Eigen::Vector3d direction = world_from_joint.linear().col(c);
      world_from_joint.translation() += direction * q[part.dof[c]];
      data->axis_in_world[part.dof[c]] = direction;
      data->origin_in_world[part.dof[c]] = world_from_joint.translation();
    }
    const Eigen::Vector3d origin = world_from_joint.translation();
    const Eigen::Matrix3d r_z =
        Eigen::AngleAxisd(value(kRz), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d r_y =
        Eigen::AngleAxisd(value(kRy), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d r_x =
        Eigen::AngleAxisd(value(kRx), Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Matrix3d world_r_joint = world_from_joint.linear();
    const Eigen::Matrix3d world_r_after_z = world_r_joint * r_z;
    const Eigen::Matrix3d world_r_after_y = world_r_after_z * r_y;
    const std::array<Eigen::Vector3d, 3> axes = {world_r_after_y.col(0), world_r_after_z.col(1),
                                                 world_r_joint.col(2)};
    for (int c = kRx; c <= kRz; ++c) {
      if (part.dof[c] < 0) continue;
      data->axis_in_world[part.dof[c]] = axes[c - kRx];
      data->origin_in_world[part.dof[c]] = origin;
    }
    Eigen::Isometry3d& world_from_part = data->world_from_part[i];
    world_from_part.linear() = world_r_after_y * r_x;
    world_from_part.translation() = origin;
    world_from_part.makeAffine();
  }
}

void PointJacobian(const BodyModel& model, const BodyData& data, int part,
                   const Eigen::Vector3d& point_in_world, PointJacobianMatrix* jacobian) {
  const std::uint32_t moved_by = model.parts[part].moved_by;
  for (int d = 0; d < kNumDofs; ++d) {
    if ((moved_by & (1u << d)) == 0) {
      jacobian->col(d).setZero();
    } else if (IsTranslationDof(d)) {
      jacobian->col(d) = data.axis_in_world[d];
    } else {
      jacobian->col(d) = data.axis_in_world[d].cross(point_in_world - data.origin_in_world[d]);
    }
  }
}

double LowestSurfaceHeight(const BodyModel& model, const BodyData& data) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int part = 0; part < kNumParts; ++part) {
    for (const Eigen::Vector3f& v : model.meshes[part].positions_in_part)
      lowest = std::min(lowest, (data.world_from_part[part] * v.cast<double>()).z());
  }
  return lowest;
}

int FirstDofOutsideLimits(const BodyModel& model, const DofVector& q, double tolerance) {
  for (int d = 0; d < kNumDofs; ++d) {
    if (q[d] < model.limits[d].lower - tolerance || q[d] > model.limits[d].upper + tolerance)
      return d;
  }
  return -1;
}

DofVector ClampToLimits(const BodyModel& model, const DofVector& q) {
  DofVector clamped = q;
  for (int d = 0; d < kNumDofs; ++d) {
    clamped[d] = std::clamp(q[d], model.limits[d].lower, model.limits[d].upper);
  }
  return clamped;
}

}  // namespace skiskill
