#include "common/trajectory.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/files.h"

namespace skiskill {
namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, ',')) {
    const size_t begin = field.find_first_not_of(" \t\r");
    const size_t end = field.find_last_not_of(" \t\r");
    fields.push_back(begin == std::string::npos ? "" : field.substr(begin, end - begin + 1));
  }
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

void AppendNumber(double value, std::string* out) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

}  // namespace

Eigen::VectorXd Trajectory::Column(std::string_view dof_name) const {
  return values.col(DofIndexOrDie(dof_name));
}

Trajectory ReadTrajectoryCsv(const std::string& path, int min_rows) {
  std::ifstream file(path);
  if (!file) throw InputError(path, "", "cannot open the trajectory file");
  std::string line;
  if (!std::getline(file, line)) throw InputError(path, "line 1", "empty file, expected a header");
  const std::vector<std::string> header = SplitCsvLine(line);
  if (header.empty() || header[0] != "t") {
    throw InputError(path, "line 1", "the first column must be 't'");
  }
  // column_dof[c] is the DOF index of CSV column c (c >= 1).
  std::vector<int> column_dof(header.size(), -1);
  std::vector<bool> seen(kNumDofs, false);
  for (size_t c = 1; c < header.size(); ++c) {
    const std::optional<int> dof = DofIndex(header[c]);
    if (!dof) throw InputError(path, "line 1", "unknown column '" + header[c] + "'");
    if (seen[*dof]) throw InputError(path, "line 1", "repeated column '" + header[c] + "'");
    seen[*dof] = true;
    column_dof[c] = *dof;
  }
  for (int d = 0; d < kNumDofs; ++d) {
    if (!seen[d])
      throw InputError(path, "line 1", "missing column '" + std::string(kDofNames[d]) + "'");
  }

  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> rows;
  int line_number = 1;
  while (std::getline(file, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = SplitCsvLine(line);
    const std::string where = "line " + std::to_string(line_number);
    if (fields.size() != header.size()) {
      throw InputError(path, where,
                       "expected " + std::to_string(header.size()) + " fields, found " +
                           std::to_string(fields.size()));
    }
    Eigen::VectorXd row(kNumDofs);
    double t = 0;
    for (size_t c = 0; c < fields.size(); ++c) {
      double value = 0;
      const char* begin = fields[c].data();
      const char* end = begin + fields[c].size();
      const auto result = std::from_chars(begin, end, value);
      if (fields[c].empty() || result.ec != std::errc() || result.ptr != end) {
        throw InputError(path, where + ", column " + header[c],
                         "expected a number, found '" + fields[c] + "'");
      }
      if (!std::isfinite(value)) {
        throw InputError(path, where + ", column " + header[c], "expected a finite number");
      }
      if (c == 0) {
        t = value;
      } else {
        row[column_dof[c]] = value;
      }
    }
    if (!t_s.empty() && !(t > t_s.back())) {
      throw InputError(path, where, "t must be strictly increasing");
    }
    t_s.push_back(t);
    rows.push_back(row);
  }
  if (static_cast<int>(rows.size()) < min_rows) {
    throw InputError(path, "",
                     "expected at least " + std::to_string(min_rows) + " rows, found " +
                         std::to_string(rows.size()));
  }
  Trajectory trajectory;
  trajectory.t_s = std::move(t_s);
  trajectory.values.resize(static_cast<int>(rows.size()), kNumDofs);
  for (size_t i = 0; i < rows.size(); ++i) trajectory.values.row(static_cast<int>(i)) = rows[i];
  return trajectory;
}

std::string TrajectoryToCsv(const Trajectory& trajectory) {
  std::string out = "t";
  for (std::string_view name : kDofNames) {
    out += ',';
    out += name;
  }
  out += '\n';
  for (int i = 0; i < trajectory.num_frames(); ++i) {
    AppendNumber(trajectory.t_s[i], &out);
    for (int d = 0; d < kNumDofs; ++d) {
      out += ',';
      AppendNumber(trajectory.values(i, d), &out);
    }
    out += '\n';
  }
  return out;
}

void WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, TrajectoryToCsv(trajectory));
}

}  // namespace skiskill
