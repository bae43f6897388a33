// The articulated skier (docs/contracts.md "World, camera, body"): an immutable BodyModel (tree,
// joint offsets, limits, meshes) beside a scratch BodyData (part poses, joint axes) that
// ForwardKinematics fills and PointJacobian reads. Nothing here allocates per call.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "body/mesh.h"
#include "common/body_geometry.h"  // RotationZyx
#include "common/dof.h"

namespace skiskill {

inline constexpr int kNumParts = 9;

// Canonical part order; part ids in rendered images are 1 + the index here (0 = background).
inline constexpr std::array<std::string_view, kNumParts> kPartNames = {
    "trunk",       "r_upper_arm", "r_lower_arm", "l_upper_arm", "l_lower_arm",
    "r_upper_leg", "r_lower_leg", "l_upper_leg", "l_lower_leg"};

// A joint's six coordinates; a part's active ones map to DOF indices.
enum JointCoordinate { kTx = 0, kTy, kTz, kRx, kRy, kRz, kNumJointCoordinates };

using DofVector = Eigen::Matrix<double, kNumDofs, 1>;
using PointJacobianMatrix = Eigen::Matrix<double, 3, kNumDofs>;

struct Part {
  std::string name;
  int parent = -1;                                            // index into parts, -1 for the root
  Eigen::Vector3d joint_in_parent = Eigen::Vector3d::Zero();  // metres, parent frame
  std::array<int, kNumJointCoordinates> dof;  // DOF index per coordinate, -1 if inactive
  std::uint32_t moved_by = 0;                 // bit d set when DOF d moves this part
  std::string mesh_path;
};

struct JointLimit {
  double lower = 0;  // radians (metres for translations)
  double upper = 0;
};

struct BodyModel {
  std::string name;
  std::array<Part, kNumParts> parts;  // kPartNames order; a parent always precedes its children
  std::array<JointLimit, kNumDofs> limits;
  std::array<Mesh, kNumParts> meshes;

  int total_triangles() const;
};

// Loads a body model file (YAML, see body/model/skier.yaml) and its meshes. Throws InputError
// naming the file and field: an unknown part or DOF, a part without a parent, a DOF set that is
// not docs/contracts.md's 22, a limit with lower > upper, an unreadable mesh.
BodyModel LoadBodyModel(const std::string& path);

// body/model/skier.yaml of the data folder (common/data_dir.h: installed, build tree or
// $SKISKILL_DATA_DIR).
std::string DefaultBodyModelPath();

// Scratch state for one pose. Reuse one per thread.
struct BodyData {
  std::array<Eigen::Isometry3d, kNumParts> world_from_part;
  // For a rotational DOF: its unit axis and the joint centre in W. For a translational DOF: its
  // direction in W (origin unused).
  std::array<Eigen::Vector3d, kNumDofs> axis_in_world;
  std::array<Eigen::Vector3d, kNumDofs> origin_in_world;
};

// Each part's pose in W for the 22 parameters q (docs/contracts.md order).
void ForwardKinematics(const BodyModel& model, const DofVector& q, BodyData* data);

// d(point_in_world)/dq for a point fixed on `part`, at the pose last given to ForwardKinematics
// (eq. 5 of the paper). Columns of DOFs that do not move the part are zero.
void PointJacobian(const BodyModel& model, const BodyData& data, int part,
                   const Eigen::Vector3d& point_in_world, PointJacobianMatrix* jacobian);

// The lowest z in W of any mesh vertex at the pose last given to ForwardKinematics (metres): how
// far the body reaches above (positive) or below (negative) the snow plane z = 0.
double LowestSurfaceHeight(const BodyModel& model, const BodyData& data);

// Index of a part name in kPartNames, or -1.
int PartIndex(std::string_view name);

// The first DOF (in docs/contracts.md order) of q outside its limits, or -1.
int FirstDofOutsideLimits(const BodyModel& model, const DofVector& q, double tolerance = 1e-9);

// q with every DOF clamped into its limits.
DofVector ClampToLimits(const BodyModel& model, const DofVector& q);

}  // namespace skiskill
