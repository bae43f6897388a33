// How well a tracked trajectory matches the truth, per DOF: velocity correlation, velocity RMSE and
// position RMSE; and the summary figures the tracker is held to.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/trajectory.h"

namespace skiskill {

struct TrackAccuracy {
  std::array<std::optional<double>, kNumDofs> velocity_correlation;  // null for a constant truth
  std::array<double, kNumDofs> velocity_rmse{};                      // rad/s or m/s
  std::array<double, kNumDofs> position_rmse{};                      // rad or m
  double min_evaluated_correlation = 0;  // over the 11 evaluated motions
  double mean_joint_rmse_rad = 0;        // over the 16 joint DOFs (not the trunk)
  double max_joint_rmse_rad = 0;
  double pelvis_rmse_m = 0;  // of the pelvis position (trunk.tx, ty, tz together)
  int frames = 0;            // compared (the shorter of the two)
  // Per DOF, the frames where a joint (the 16 joint DOFs, not the trunk) is more than
  // kJointOffRad from the truth; 0 for the trunk's DOFs. What a status of "ok" must not hide
  // for long (docs/tracker.md).
  std::array<int, kNumDofs> frames_off{};
  int frames_any_joint_off = 0;  // frames where any joint is
};

constexpr double kJointOffRad = 10 * 3.14159265358979323846 / 180;  // 10 deg
constexpr int kJointOffLongFrames = 10;  // ... for more frames than this: a hidden error

// The joints more than kJointOffRad off the truth for more than kJointOffLongFrames frames, by name
// (docs/contracts.md order): what a track whose frames are all "ok" must not have.
std::vector<std::string> JointsOffLong(const TrackAccuracy& accuracy);

TrackAccuracy CompareToTruth(const Trajectory& truth_position, const Trajectory& truth_velocity,
                             const Trajectory& tracked_position,
                             const Trajectory& tracked_velocity);

// One row per DOF: dof, velocity_correlation, velocity_rmse, position_rmse (units in the header).
std::string AccuracyCsv(const TrackAccuracy& accuracy);

}  // namespace skiskill
