#include "tools/sweep_command.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/files.h"
#include "common/yaml_reader.h"
#include "tools/run_command.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

using Json = nlohmann::ordered_json;

// Sets one factor on a cell's scenario and tracker options.
void ApplyFactor(const FactorValue& v, Scenario* s, TrackerOptions* t) {
  const std::string& f = v.factor;
  const int integer = static_cast<int>(std::lround(v.value));
  if (f == "noise_sigma_grey")
    s->degrade.noise_sigma_grey = v.value;
  else if (f == "poisson_gain")
    s->degrade.poisson_gain = v.value;
  else if (f == "blur_sigma_px")
    s->degrade.blur_sigma_px = v.value;
  else if (f == "jpeg_quality")
    s->degrade.jpeg_quality = integer;
  else if (f == "motion_blur_samples")
    s->degrade.motion_blur_samples = integer;
  else if (f == "frame_step")
    s->degrade.frame_step = integer;
  else if (f == "fps")
    s->fps = v.value;
  else if (f == "image_scale") {
    const double focal =
        s->render.focal_px > 0 ? s->render.focal_px : 1600.0 * s->render.width / 640.0;
    s->render.width = static_cast<int>(std::lround(s->render.width * v.value));
    s->render.height = static_cast<int>(std::lround(s->render.height * v.value));
    s->render.focal_px = focal * v.value;
  } else if (f == "texture_contrast_grey")
    s->render.texture_contrast_grey = v.value;
  else if (f == "init_error_rad")
    s->init_error.sigma_rad = v.value;
  else if (f == "camera_x_m")
    s->render.camera_position_m[0] = v.value;
  else if (f == "smoothing_strength")
    t->smoother.strength = v.value;
  else if (f == "kalman_accel_sigma")
    t->smoother.accel_sigma_rad = v.value;
}

std::string CellId(int index) {
  char id[16];
  std::snprintf(id, sizeof(id), "c%03d", index);
  return id;
}

std::string Number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// Runs one cell and returns its cell.json.
Json RunCell(const Sweep& sweep, const SweepCell& cell, const fs::path& cell_dir) {
  const auto start = std::chrono::steady_clock::now();
  RunRequest request;
  request.ladder_path = sweep.ladder_path;
  request.out_dir = (cell_dir / "run").string();
  request.jobs = 1;
  request.figures = false;
  for (const FactorValue& v : cell.values) {
    if (v.factor == "smoothing_strength" || v.factor == "kalman_accel_sigma")
      ApplyFactor(v, nullptr, &request.tracker);
  }
  request.adjust_scenario = [&](Scenario* scenario) {
    TrackerOptions ignored;
    for (const FactorValue& v : cell.values) {
      if (v.factor != "smoothing_strength" && v.factor != "kalman_accel_sigma")
        ApplyFactor(v, scenario, &ignored);
    }
  };
  Json json;
  json["id"] = cell.id;
  json["index"] = cell.index;
  Json values;
  for (const FactorValue& v : cell.values) values[v.factor] = v.value;
  json["values"] = values;
  try {
    const RunReport report = RunPipeline(request, nullptr);
    json["failed"] = false;
    Json agreement;
    for (const auto& [preset, ranking] : report.tracked.rankings) {
      Json entry = {{"agrees", ranking == report.tracked.expected_order},
                    {"matches_truth", ranking == *FindRanking(report.truth, preset)}};
      for (const auto& [name, a] : report.tracked.agreement) {
        if (name == preset) {
          entry["kendall_tau"] = a.kendall_tau;
          entry["spearman_rho"] = a.spearman_rho;
        }
      }
      agreement[preset] = entry;
    }
    json["agreement"] = agreement;
    Json skiers = Json::array();
    for (size_t i = 0; i < report.skiers.size(); ++i) {
      const SkierRun& run = report.skiers[i];
      Json correlation, rmse;
      for (std::string_view dof : kSmoothnessMotions) {
        const int d = DofIndexOrDie(dof);
        correlation[std::string(dof)] = run.accuracy.velocity_correlation[d]
                                            ? Json(*run.accuracy.velocity_correlation[d])
                                            : Json(nullptr);
        rmse[std::string(dof)] = run.accuracy.velocity_rmse[d];
      }
      const SkierScores& tracked = report.tracked.skiers[i];
      const SkierScores& truth = report.truth.skiers[i];
      auto mean = [](const std::array<std::optional<double>, 11>& values) {
        double sum = 0;
        int count = 0;
        for (const auto& v : values) {
          if (v) sum += *v, ++count;
        }
        return count ? sum / count : 0.0;
      };
      skiers.push_back({{"name", run.name},
                        {"velocity_correlation", correlation},
                        {"velocity_rmse", rmse},
                        {"smoothness_tracked", PresetScore(tracked, "smoothness")},
                        {"smoothness_truth", PresetScore(truth, "smoothness")},
                        {"smoothness_resampled_tracked", mean(tracked.smoothness_resampled)},
                        {"smoothness_resampled_truth", mean(truth.smoothness_resampled)}});
    }
    json["skiers"] = skiers;
  } catch (const std::exception& e) {  // a lost track, or a degradation the pipeline cannot take
    json["failed"] = true;
    json["message"] = e.what();
  }
  json["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Only the summary is kept: the runs' frames and tracks are large and the cell is reproducible.
  std::error_code ignored;
  fs::remove_all(cell_dir / "run", ignored);
  return json;
}

std::vector<Json> ReadCells(const std::vector<fs::path>& dirs) {
  std::vector<Json> cells;
  for (const fs::path& dir : dirs) {
    if (!fs::is_directory(dir / "cells")) continue;
    for (const auto& entry : fs::directory_iterator(dir / "cells")) {
      const fs::path file = entry.path() / "cell.json";
      if (fs::is_regular_file(file)) cells.push_back(Json::parse(ReadFileOrThrow(file)));
    }
  }
  std::sort(cells.begin(), cells.end(),
            [](const Json& a, const Json& b) { return a["index"] < b["index"]; });
  return cells;
}

void WriteResults(const Sweep& sweep, const std::vector<Json>& cells, const fs::path& out,
                  bool figures, ProgressReporter* progress) {
  std::ostringstream tidy, timings;
  tidy << "cell";
  timings << "cell,wall_s\n";
  for (const std::string& factor : sweep.factors) tidy << "," << factor;
  tidy << ",skier,metric,value\n";
  for (const Json& cell : cells) {
    std::string prefix = cell["id"].get<std::string>();
    for (const std::string& factor : sweep.factors)
      prefix += "," + Number(cell["values"][factor].get<double>());
    timings << cell["id"].get<std::string>() << "," << Number(cell["wall_s"].get<double>()) << "\n";
    tidy << prefix << ",*,failed," << (cell["failed"].get<bool>() ? 1 : 0) << "\n";
    if (cell["failed"].get<bool>()) continue;
    for (const auto& [preset, a] : cell["agreement"].items()) {
      tidy << prefix << ",*,agrees." << preset << "," << (a["agrees"].get<bool>() ? 1 : 0) << "\n";
      tidy << prefix << ",*,matches_truth." << preset << ","
           << (a["matches_truth"].get<bool>() ? 1 : 0) << "\n";
      if (a.contains("kendall_tau")) {
        tidy << prefix << ",*,kendall_tau." << preset << ","
             << Number(a["kendall_tau"].get<double>()) << "\n";
        tidy << prefix << ",*,spearman_rho." << preset << ","
             << Number(a["spearman_rho"].get<double>()) << "\n";
      }
    }
    for (const Json& skier : cell["skiers"]) {
      const std::string name = skier["name"].get<std::string>();
      for (const auto& [dof, value] : skier["velocity_correlation"].items()) {
        tidy << prefix << "," << name << ",velocity_correlation." << dof << ","
             << (value.is_null() ? "" : Number(value.get<double>())) << "\n";
      }
      for (const auto& [dof, value] : skier["velocity_rmse"].items()) {
        tidy << prefix << "," << name << ",velocity_rmse." << dof << ","
             << Number(value.get<double>()) << "\n";
      }
      for (const char* metric : {"smoothness_tracked", "smoothness_truth",
                                 "smoothness_resampled_tracked", "smoothness_resampled_truth"}) {
        tidy << prefix << "," << name << "," << metric << "," << Number(skier[metric].get<double>())
             << "\n";
      }
    }
  }
  WriteFileAtomically(out / "sweep.csv", tidy.str());
  WriteFileAtomically(out / "timings.csv", timings.str());

  // For each factor, with every other factor at its first level (the baseline: list levels from the
  // least degraded), the first level at which each preset's ranking from tracked data disagrees
  // with the expected order (the baseline level itself when the preset disagrees even there).
  Json summary;
  summary["name"] = sweep.name;
  summary["cells"] = cells.size();
  Json breaks;
  for (size_t f = 0; f < sweep.factors.size(); ++f) {
    Json per_preset;
    for (std::string_view preset : kPresetNames) {
      Json first = nullptr;
      for (double level : sweep.levels[f]) {
        for (const Json& cell : cells) {
          bool baseline = cell["values"][sweep.factors[f]].get<double>() == level;
          for (size_t g = 0; g < sweep.factors.size() && baseline; ++g) {
            if (g != f)
              baseline = cell["values"][sweep.factors[g]].get<double>() == sweep.levels[g].front();
          }
          if (!baseline) continue;
          const bool agrees = !cell["failed"].get<bool>() &&
                              cell["agreement"][std::string(preset)]["agrees"].get<bool>();
          if (!agrees && first.is_null()) first = level;
        }
        if (!first.is_null()) break;
      }
      per_preset[std::string(preset)] = first;
    }
    breaks[sweep.factors[f]] = per_preset;
  }
  summary["first_disagreement"] = breaks;
  summary["baseline"] = Json::object();
  for (size_t f = 0; f < sweep.factors.size(); ++f)
    summary["baseline"][sweep.factors[f]] = sweep.levels[f].front();
  int failed = 0;
  for (const Json& cell : cells) failed += cell["failed"].get<bool>();
  summary["cells_failed"] = failed;
  WriteFileAtomically(out / "summary.json", summary.dump(2) + "\n");
  if (figures) {
    const std::string command = "/usr/bin/python3 '" + std::string(SKISKILL_SOURCE_DIR) +
                                "/tools/plot_sweep.py' '" + out.string() + "'";
    if (std::system(command.c_str()) != 0 && progress) {
      progress->Message(
          "warning: the sweep figures could not be drawn (needs /usr/bin/python3 with matplotlib)");
    }
  }
}

}  // namespace

const std::vector<std::string>& SweepFactorNames() {
  static const std::vector<std::string> names = {
      "noise_sigma_grey",      "poisson_gain",   "blur_sigma_px", "jpeg_quality",
      "motion_blur_samples",   "frame_step",     "fps",           "image_scale",
      "texture_contrast_grey", "init_error_rad", "camera_x_m",    "smoothing_strength",
      "kalman_accel_sigma"};
  return names;
}

Sweep LoadSweep(const std::string& path) {
  const YamlMap root(LoadYamlFile(path), path, "");
  root.AllowOnly({"name", "ladder", "grid", "cells", "description"});
  Sweep sweep;
  sweep.path = path;
  sweep.name = root.String("name", fs::path(path).stem().string());
  const std::string ladder = root.String("ladder", "");
  if (ladder.empty())
    throw InputError(path, "field ladder",
                     "a sweep needs a ladder (a path relative to the sweep file)");
  sweep.ladder_path = ResolveRelativeTo(path, ladder);
  if (!fs::is_regular_file(sweep.ladder_path))
    throw InputError(path, root.Where("ladder"), "no such ladder " + sweep.ladder_path);
  if (root.Has("grid") == root.Has("cells"))
    throw InputError(path, "", "give either grid: or cells:");
  auto check_factor = [&](const std::string& name, const std::string& where) {
    const auto& names = SweepFactorNames();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError(path, where, "unknown factor '" + name + "' (allowed: " + list + ")");
    }
  };
  if (root.Has("grid")) {
    const YamlMap grid = root.Map("grid");
    for (const std::string& factor : grid.Keys()) {
      check_factor(factor, grid.Where(factor.c_str()));
      std::vector<double> levels = grid.Numbers(factor.c_str(), {}, 0, -1e6, 1e6);
      if (levels.empty())
        throw InputError(path, grid.Where(factor.c_str()), "a factor needs at least one value");
      sweep.factors.push_back(factor);
      sweep.levels.push_back(levels);
    }
    // Every combination, the last factor varying fastest.
    std::vector<size_t> at(sweep.factors.size(), 0);
    for (bool done = sweep.factors.empty(); !done;) {
      SweepCell cell;
      cell.index = static_cast<int>(sweep.cells.size());
      cell.id = CellId(cell.index);
      for (size_t f = 0; f < sweep.factors.size(); ++f)
        cell.values.push_back({sweep.factors[f], sweep.levels[f][at[f]]});
      sweep.cells.push_back(cell);
      size_t f = sweep.factors.size();
      while (f > 0 && ++at[f - 1] == sweep.levels[f - 1].size()) at[--f] = 0;
      done = f == 0;
    }
  } else {
    for (const YamlMap& item : root.MapList("cells")) {
      SweepCell cell;
      cell.index = static_cast<int>(sweep.cells.size());
      cell.id = CellId(cell.index);
      for (const std::string& factor : item.Keys()) {
        check_factor(factor, item.Where(factor.c_str()));
        cell.values.push_back({factor, item.Number(factor.c_str(), 0, -1e6, 1e6)});
        if (std::find(sweep.factors.begin(), sweep.factors.end(), factor) == sweep.factors.end()) {
          sweep.factors.push_back(factor);
          sweep.levels.emplace_back();
        }
        auto& levels = sweep.levels[std::find(sweep.factors.begin(), sweep.factors.end(), factor) -
                                    sweep.factors.begin()];
        if (std::find(levels.begin(), levels.end(), cell.values.back().value) == levels.end())
          levels.push_back(cell.values.back().value);
      }
      sweep.cells.push_back(cell);
    }
    // A list names factors per cell: a factor a cell does not name keeps its first listed value.
    for (SweepCell& cell : sweep.cells) {
      for (size_t f = 0; f < sweep.factors.size(); ++f) {
        const bool named =
            std::any_of(cell.values.begin(), cell.values.end(),
                        [&](const FactorValue& v) { return v.factor == sweep.factors[f]; });
        if (!named) cell.values.push_back({sweep.factors[f], sweep.levels[f].front()});
      }
    }
  }
  if (sweep.cells.empty()) throw InputError(path, "", "the sweep has no cells");
  return sweep;
}

SweepSummary RunSweep(const SweepRequest& request, ProgressReporter* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (request.shard_count < 1 || request.shard_index < 0 ||
      request.shard_index >= request.shard_count) {
    throw InputError("", "--shard", "expected i/N with 0 <= i < N");
  }
  const Sweep sweep = LoadSweep(request.sweep_path);
  const fs::path out(request.out_dir);
  fs::create_directories(out / "cells");
  std::vector<const SweepCell*> todo;
  SweepSummary summary;
  for (const SweepCell& cell : sweep.cells) {
    if (cell.index % request.shard_count != request.shard_index) continue;
    if (fs::is_regular_file(out / "cells" / cell.id / "cell.json")) {
      ++summary.cells_skipped;  // finished in an earlier run: resume
    } else {
      todo.push_back(&cell);
    }
  }
  std::atomic<int> next{0}, done{0}, failed{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (int i; (i = next++) < static_cast<int>(todo.size());) {
      try {
        const SweepCell& cell = *todo[i];
        const fs::path cell_dir = out / "cells" / cell.id;
        fs::create_directories(cell_dir);
        const Json json = RunCell(sweep, cell, cell_dir);
        WriteFileAtomically(cell_dir / "cell.json", json.dump(2) + "\n");
        failed += json["failed"].get<bool>();
        const int finished = ++done;
        if (progress) {
          std::string line = "sweep " + sweep.name + ": cell " + cell.id + " (" +
                             std::to_string(finished) + "/" + std::to_string(todo.size()) + ")";
          for (const FactorValue& v : cell.values) line += " " + v.factor + "=" + Number(v.value);
          line += json["failed"].get<bool>()
                      ? "  FAILED: " + json["message"].get<std::string>()
                      : "  combined agrees: " +
                            std::string(json["agreement"]["combined"]["agrees"].get<bool>() ? "yes"
                                                                                            : "no");
          progress->Message(line + " (" +
                            Number(std::round(json["wall_s"].get<double>() * 10) / 10) + " s)");
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int jobs = std::max(
      1, request.jobs > 0 ? request.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, std::max<size_t>(1, todo.size())); ++j)
    threads.emplace_back(worker);
  for (std::thread& thread : threads) thread.join();
  if (error) std::rethrow_exception(error);
  summary.cells_run = done;
  summary.cells_failed = failed;
  WriteResults(sweep, ReadCells({out}), out, request.figures && request.shard_count == 1, progress);
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

void MergeSweep(const std::string& sweep_path, const std::vector<std::string>& shard_dirs,
                const std::string& out_dir, bool figures, ProgressReporter* progress) {
  const Sweep sweep = LoadSweep(sweep_path);
  std::vector<fs::path> dirs(shard_dirs.begin(), shard_dirs.end());
  const std::vector<Json> cells = ReadCells(dirs);
  if (cells.size() != sweep.cells.size()) {
    throw InputError(sweep_path, "",
                     "the shards hold " + std::to_string(cells.size()) + " of the sweep's " +
                         std::to_string(sweep.cells.size()) +
                         " cells: run the missing shards first");
  }
  fs::create_directories(fs::path(out_dir) / "cells");
  for (const Json& cell : cells) {
    const fs::path dir = fs::path(out_dir) / "cells" / cell["id"].get<std::string>();
    fs::create_directories(dir);
    WriteFileAtomically(dir / "cell.json", cell.dump(2) + "\n");
  }
  WriteResults(sweep, cells, out_dir, figures, progress);
}

}  // namespace skiskill
