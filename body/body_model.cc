#include "body/body_model.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "common/error.h"
#include "common/yaml_reader.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

constexpr std::array<std::string_view, kNumJointCoordinates> kCoordinateNames = {"tx", "ty", "tz",
                                                                                 "rx", "ry", "rz"};

std::string Where(const YAML::Node& node, const std::string& field) {
  return "line " + std::to_string(node.Mark().line + 1) + ", field " + field;
}

Eigen::Vector3d ReadVector3(const std::string& path, const YAML::Node& node,
                            const std::string& field) {
  if (!node || !node.IsSequence() || node.size() != 3) {
    throw InputError(path, Where(node, field), "expected a list of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = node[i].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(path, Where(node, field), "expected a list of 3 numbers");
    }
  }
  return v;
}

}  // namespace

int BodyModel::total_triangles() const {
  int total = 0;
  for (const Mesh& mesh : meshes) total += mesh.num_triangles();
  return total;
}

std::string DefaultBodyModelPath() {
  return std::string(SKISKILL_SOURCE_DIR) + "/body/model/skier.yaml";
}

int PartIndex(std::string_view name) {
  for (int i = 0; i < kNumParts; ++i) {
    if (kPartNames[i] == name) return i;
  }
  return -1;
}

BodyModel LoadBodyModel(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  YamlMap(root, path, "").AllowOnly({"name", "parts", "limits"});
  BodyModel model;
  model.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  const YAML::Node parts = root["parts"];
  if (!parts || !parts.IsSequence())
    throw InputError(path, "field parts", "expected a list of parts");

  std::array<bool, kNumParts> defined{};
  std::array<bool, kNumDofs> dof_defined{};
  std::array<std::string, kNumParts> parent_names;
  for (const YAML::Node& node : parts) {
    if (!node.IsMap() || !node["name"])
      throw InputError(path, Where(node, "parts"), "each part needs a name");
    const std::string name = node["name"].as<std::string>();
    const int index = PartIndex(name);
    if (index < 0) throw InputError(path, Where(node, "name"), "unknown part '" + name + "'");
    if (defined[index])
      throw InputError(path, Where(node, "name"), "part '" + name + "' defined twice");
    defined[index] = true;
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      if (key != "name" && key != "parent" && key != "joint_in_parent" && key != "dofs" &&
          key != "mesh") {
        throw InputError(path, Where(entry.first, key),
                         "unknown key (allowed: name, parent, joint_in_parent, dofs, mesh)");
      }
    }
    Part& part = model.parts[index];
    part.name = name;
    part.dof.fill(-1);
    parent_names[index] =
        node["parent"] && !node["parent"].IsNull() ? node["parent"].as<std::string>() : "";
    part.joint_in_parent = ReadVector3(path, node["joint_in_parent"], name + ".joint_in_parent");
    if (!node["dofs"] || !node["dofs"].IsSequence()) {
      throw InputError(path, Where(node, name + ".dofs"), "expected a list such as [rx, ry]");
    }
    for (const YAML::Node& dof_node : node["dofs"]) {
      const std::string coordinate = dof_node.as<std::string>();
      int c = 0;
      while (c < kNumJointCoordinates && kCoordinateNames[c] != coordinate) ++c;
      const std::optional<int> dof = DofIndex(name + "." + coordinate);
      if (c == kNumJointCoordinates || !dof) {
        throw InputError(
            path, Where(dof_node, name + ".dofs"),
            "'" + coordinate + "' is not one of DESIGN.md's 22 parameters for " + name);
      }
      part.dof[c] = *dof;
      dof_defined[*dof] = true;
    }
    if (!node["mesh"]) throw InputError(path, Where(node, name + ".mesh"), "missing mesh file");
    part.mesh_path = (fs::path(path).parent_path() / node["mesh"].as<std::string>()).string();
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
        throw InputError(path, "field trunk.parent", "the trunk is the root: parent must be ~");
      continue;
    }
    const int parent = PartIndex(parent_names[i]);
    if (parent < 0 || parent >= i) {
      throw InputError(path, "field " + std::string(kPartNames[i]) + ".parent",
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

  const YAML::Node limits = root["limits"];
  if (!limits || !limits.IsMap())
    throw InputError(path, "field limits", "expected a map of DOF: [lower, upper]");
  std::array<bool, kNumDofs> limit_defined{};
  for (const auto& entry : limits) {
    const std::string name = entry.first.as<std::string>();
    const std::optional<int> dof = DofIndex(name);
    if (!dof) throw InputError(path, Where(entry.first, "limits"), "unknown DOF '" + name + "'");
    if (!entry.second.IsSequence() || entry.second.size() != 2) {
      throw InputError(path, Where(entry.second, "limits." + name), "expected [lower, upper]");
    }
    JointLimit limit{entry.second[0].as<double>(), entry.second[1].as<double>()};
    if (!(limit.lower <= limit.upper)) {
      throw InputError(path, Where(entry.second, "limits." + name),
                       "lower limit above upper limit");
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

Eigen::Matrix3d RotationZyx(double rz, double ry, double rx) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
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
