#include "pipeline/accuracy.h"

#include <cmath>
#include <sstream>

#include "evaluator/signal.h"

namespace skiskill {

TrackAccuracy CompareToTruth(const Trajectory& truth_position, const Trajectory& truth_velocity,
                             const Trajectory& tracked_position,
                             const Trajectory& tracked_velocity) {
  TrackAccuracy a;
  const int n = std::min({truth_position.num_frames(), truth_velocity.num_frames(),
                          tracked_position.num_frames(), tracked_velocity.num_frames()});
  a.frames = n;
  if (n < 2) return a;
  for (int d = 0; d < kNumDofs; ++d) {
    const Eigen::VectorXd tv = truth_velocity.values.col(d).head(n),
                          kv = tracked_velocity.values.col(d).head(n);
    const Eigen::VectorXd tq = truth_position.values.col(d).head(n),
                          kq = tracked_position.values.col(d).head(n);
    a.velocity_correlation[d] = PearsonCorrelation(tv, kv);
    a.velocity_rmse[d] = std::sqrt((tv - kv).squaredNorm() / n);
    a.position_rmse[d] = std::sqrt((tq - kq).squaredNorm() / n);
  }
  a.min_evaluated_correlation = 1;
  for (std::string_view dof : kSmoothnessMotions) {
    a.min_evaluated_correlation = std::min(
        a.min_evaluated_correlation, a.velocity_correlation[DofIndexOrDie(dof)].value_or(0.0));
  }
  double sum = 0;
  int joints = 0;
  for (int d = 6; d < kNumDofs; ++d) {
    sum += a.position_rmse[d];
    a.max_joint_rmse_rad = std::max(a.max_joint_rmse_rad, a.position_rmse[d]);
    ++joints;
  }
  a.mean_joint_rmse_rad = sum / joints;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (int d = 6; d < kNumDofs; ++d) {
      const bool off =
          std::abs(tracked_position.values(i, d) - truth_position.values(i, d)) > kJointOffRad;
      a.frames_off[d] += off;
      any = any || off;
    }
    a.frames_any_joint_off += any;
  }
  a.pelvis_rmse_m =
      std::sqrt(a.position_rmse[0] * a.position_rmse[0] + a.position_rmse[1] * a.position_rmse[1] +
                a.position_rmse[2] * a.position_rmse[2]);
  return a;
}

std::vector<std::string> JointsOffLong(const TrackAccuracy& accuracy) {
  std::vector<std::string> names;
  for (int d = 0; d < kNumDofs; ++d) {
    if (accuracy.frames_off[d] > kJointOffLongFrames) names.emplace_back(kDofNames[d]);
  }
  return names;
}

std::string AccuracyCsv(const TrackAccuracy& a) {
  std::ostringstream out;
  out.precision(6);
  out << "dof,velocity_correlation,velocity_rmse,position_rmse,unit\n";
  for (int d = 0; d < kNumDofs; ++d) {
    out << kDofNames[d] << ",";
    if (a.velocity_correlation[d]) out << *a.velocity_correlation[d];
    out << "," << a.velocity_rmse[d] << "," << a.position_rmse[d] << ","
        << (IsTranslationDof(d) ? "m" : "rad") << "\n";
  }
  return out.str();
}

}  // namespace skiskill
