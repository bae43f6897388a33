#include "common/trajectory.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>

#include "common/error.h"
#include "common/files.h"

namespace skiskill {
namespace {

constexpr std::string_view kUtf8ByteOrderMark = "\xEF\xBB\xBF";

std::string_view Trim(std::string_view field) {
  const size_t begin = field.find_first_not_of(" \t\r");
  if (begin == std::string_view::npos) return {};
  const size_t end = field.find_last_not_of(" \t\r");
  return field.substr(begin, end - begin + 1);
}

// The fields of one CSV line, trimmed (views into `line`; an empty line has one empty field).
void SplitCsvLine(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t begin = 0;
  while (true) {
    const size_t comma = line.find(',', begin);
    fields->push_back(
        Trim(line.substr(begin, comma == std::string_view::npos ? comma : comma - begin)));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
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
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, "", "cannot open the trajectory file");
  std::string line;
  if (!std::getline(file, line)) throw InputError(path, "line 1", "empty file, expected a header");
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the first column's name.
  if (line.rfind(kUtf8ByteOrderMark, 0) == 0) line.erase(0, kUtf8ByteOrderMark.size());
  std::vector<std::string_view> fields;
  SplitCsvLine(line, &fields);
  const std::vector<std::string> header(fields.begin(), fields.end());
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
  std::vector<double> values;  // row-major, kNumDofs per row
  int line_number = 1;
  while (std::getline(file, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    SplitCsvLine(line, &fields);
    const std::string where = "line " + std::to_string(line_number);
    if (fields.size() != header.size()) {
      throw InputError(path, where,
                       "expected " + std::to_string(header.size()) + " fields, found " +
                           std::to_string(fields.size()));
    }
    const size_t row_begin = values.size();
    values.resize(row_begin + kNumDofs);
    double t = 0;
    for (size_t c = 0; c < fields.size(); ++c) {
      double value = 0;
      const char* begin = fields[c].data();
      const char* end = begin + fields[c].size();
      const auto result = std::from_chars(begin, end, value);
      if (fields[c].empty() || result.ec != std::errc() || result.ptr != end) {
        // from_chars reports a value out of double's range as result_out_of_range.
        const bool too_large = result.ec == std::errc::result_out_of_range && result.ptr == end;
        throw InputError(path, where + ", column " + header[c],
                         too_large ? "expected a finite number of magnitude at most 1e6, found '" +
                                         std::string(fields[c]) + "'"
                                   : "expected a number, found '" + std::string(fields[c]) + "'");
      }
      if (!std::isfinite(value)) {
        throw InputError(path, where + ", column " + header[c], "expected a finite number");
      }
      if (std::abs(value) > kMaxTrajectoryMagnitude) {
        throw InputError(path, where + ", column " + header[c],
                         "expected a finite number of magnitude at most 1e6, found '" +
                             std::string(fields[c]) + "'");
      }
      if (c == 0) {
        t = value;
      } else {
        values[row_begin + column_dof[c]] = value;
      }
    }
    if (!t_s.empty() && !(t > t_s.back())) {
      throw InputError(path, where, "t must be strictly increasing");
    }
    t_s.push_back(t);
  }
  if (file.bad()) throw InputError(path, "line " + std::to_string(line_number + 1), "read error");
  if (static_cast<int>(t_s.size()) < min_rows) {
    throw InputError(path, "",
                     "expected at least " + std::to_string(min_rows) + " rows, found " +
                         std::to_string(t_s.size()));
  }
  Trajectory trajectory;
  trajectory.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values.data(), static_cast<Eigen::Index>(t_s.size()), kNumDofs);
  trajectory.t_s = std::move(t_s);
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
  // The contract's values are finite: a NaN written here would be read back as a refusal at best,
  // and as a result at worst. Nothing is written.
  for (int i = 0; i < trajectory.num_frames(); ++i) {
    if (!std::isfinite(trajectory.t_s[i]))
      throw RunError(path + ": not written: t of row " + std::to_string(i) + " is not finite");
    for (int d = 0; d < kNumDofs; ++d) {
      if (!std::isfinite(trajectory.values(i, d))) {
        throw RunError(path + ": not written: " + std::string(kDofNames[d]) + " of row " +
                       std::to_string(i) + " (t " + std::to_string(trajectory.t_s[i]) +
                       " s) is not finite, a numerical failure upstream");
      }
    }
  }
  WriteFileAtomically(path, TrajectoryToCsv(trajectory));
}

}  // namespace skiskill
