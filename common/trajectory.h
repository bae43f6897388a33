// Trajectory and velocity CSV files (docs/contracts.md, "Files"): header `t,` then the 22 DOF names
// in any order; one row per frame; t in seconds, strictly increasing; metres and radians (or their
// rates).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/dof.h"

namespace skiskill {

struct Trajectory {
  std::vector<double> t_s;  // sample times, seconds, strictly increasing
  Eigen::MatrixXd values;   // frames x kNumDofs, columns in kDofNames order

  int num_frames() const { return static_cast<int>(t_s.size()); }
  // One DOF's series as a vector (a copy).
  Eigen::VectorXd Column(std::string_view dof_name) const;
};

// Every value of a trajectory CSV (t included) is at most this in magnitude: far beyond any
// motion in metres, radians or seconds, and small enough that sums and squares stay exact enough.
inline constexpr double kMaxTrajectoryMagnitude = 1e6;

// Reads and validates a trajectory CSV. A UTF-8 byte order mark before the header is skipped.
// Throws InputError naming the file, the line or column, and what was wrong: a missing, unknown or
// repeated column, a non-number, NaN or inf, a value above kMaxTrajectoryMagnitude, t not strictly
// increasing, a short row, or fewer than min_rows rows. Time and memory are linear in the file
// (the result holds 184 bytes per row; reading peaks at about twice that).
Trajectory ReadTrajectoryCsv(const std::string& path, int min_rows = 2);

// The CSV text of a trajectory (shortest round-trip representation of every value).
std::string TrajectoryToCsv(const Trajectory& trajectory);

// Writes the CSV atomically (temporary file, then rename).
void WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory);

}  // namespace skiskill
