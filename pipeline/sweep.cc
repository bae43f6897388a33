#include "pipeline/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/data_dir.h"
#include "common/error.h"
#include "common/files.h"
#include "common/output_folder.h"
#include "common/parallel.h"
#include "common/yaml_reader.h"
#include "pipeline/ladder.h"
#include "pipeline/run.h"
#include "pipeline/sweep_factors.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

using Json = nlohmann::ordered_json;
using sweep_internal::FindFactor;
using sweep_internal::Number;
using sweep_internal::SweepFactor;

// Runs one cell and returns its cell.json.
Json RunCell(const Sweep& sweep, const SweepCell& cell, const fs::path& cell_dir) {
  const auto start = std::chrono::steady_clock::now();
  RunRequest request;
  request.ladder_path = sweep.ladder_path;
  request.body_path = sweep.body_path;
  request.out_dir = (cell_dir / "run").string();
  request.jobs = 1;
  request.figures = false;
  request.adjust_tracker = [&](TrackerOptions* tracker) {
    for (const FactorValue& v : cell.values) {
      const SweepFactor& factor = *FindFactor(v.factor);
      if (factor.tracker) factor.apply(v.value, nullptr, tracker);
    }
  };
  request.adjust_scenario = [&](Scenario* scenario) {
    for (const FactorValue& v : cell.values) {
      const SweepFactor& factor = *FindFactor(v.factor);
      if (!factor.tracker) factor.apply(v.value, scenario, nullptr);
    }
    if (scenario->render.width < 16 || scenario->render.width > 8192 ||
        scenario->render.height < 16 || scenario->render.height > 8192) {
      throw InputError(sweep.path, "cell " + cell.id,
                       "image_scale makes the image " + std::to_string(scenario->render.width) +
                           "x" + std::to_string(scenario->render.height) + " px, outside 16..8192");
    }
  };
  Json json;
  json["id"] = cell.id;
  json["index"] = cell.index;
  json["key"] = cell.key;
  Json values;
  for (const FactorValue& v : cell.values) values[v.factor] = v.value;
  json["values"] = values;
  try {
    const RunReport report = RunPipeline(request, nullptr);
    json["failed"] = false;
    // A lost track is a result of the cell (the tracker broke at these settings), not a failure
    // to compute it: recorded, and every ranking counts as disagreeing.
    json["tracks_lost"] = report.lost;
    Json agreement;
    for (const auto& [preset, ranking] : report.truth.rankings) {
      const std::vector<std::string>* tracked = FindRanking(report.tracked, preset);
      const bool whole = report.lost.empty() && tracked != nullptr;
      Json entry = {{"agrees", whole && *tracked == report.tracked.expected_order},
                    {"matches_truth", whole && *tracked == ranking}};
      for (const auto& [name, a] : report.tracked.agreement) {
        if (name == preset) {
          entry["kendall_tau"] = a.kendall_tau;
          entry["spearman_rho"] = a.spearman_rho;
        }
      }
      agreement[preset] = entry;
    }
    json["agreement"] = agreement;
    // The stated probability of each neighbour order from pixels, beside whether the truth's
    // scores order the two skiers the same way: a wrong order stated as likely, on tracks that
    // were all "ok", is a confidence that lied (tools/realism_study.py counts them).
    Json orders = Json::object();
    for (const auto& preset_orders : report.tracked.order_probability) {
      // Named, not a structured binding: the lambda below uses the preset, and clang 14 does not
      // let a lambda capture a structured binding.
      const std::string& preset = preset_orders.first;
      Json list = Json::array();
      for (const EvaluationReport::NeighbourOrder& order : preset_orders.second) {
        const auto truth_score = [&](const std::string& name) {
          for (const SkierScores& s : report.truth.skiers) {
            if (s.name == name) return PresetScore(s, preset);
          }
          return std::numeric_limits<double>::quiet_NaN();
        };
        const double better = truth_score(order.better), worse = truth_score(order.worse);
        list.push_back(
            {{"better", order.better},
             {"worse", order.worse},
             {"probability", order.probability},
             {"rests_on_weak_track", order.rests_on_weak_track},
             {"right_in_truth", std::isfinite(better) && std::isfinite(worse) ? Json(better > worse)
                                                                              : Json(nullptr)}});
      }
      orders[preset] = list;
    }
    json["order_probability"] = orders;
    Json skiers = Json::array();
    for (size_t i = 0; i < report.skiers.size(); ++i) {
      const SkierRun& run = report.skiers[i];
      if (run.lost) {
        skiers.push_back({{"name", run.name}, {"lost", true}, {"message", run.message}});
        continue;
      }
      Json correlation, rmse;
      for (std::string_view dof : kSmoothnessMotions) {
        const int d = DofIndexOrDie(dof);
        correlation[std::string(dof)] = run.accuracy.velocity_correlation[d]
                                            ? Json(*run.accuracy.velocity_correlation[d])
                                            : Json(nullptr);
        rmse[std::string(dof)] = run.accuracy.velocity_rmse[d];
      }
      auto named = [&](const EvaluationReport& r) -> const SkierScores& {
        return *std::find_if(r.skiers.begin(), r.skiers.end(),
                             [&](const SkierScores& s) { return s.name == run.name; });
      };
      const SkierScores& tracked = named(report.tracked);
      const SkierScores& truth = named(report.truth);
      auto mean = [](const std::array<std::optional<double>, 11>& values) {
        double sum = 0;
        int count = 0;
        for (const auto& v : values) {
          if (v) sum += *v, ++count;
        }
        return count ? sum / count : 0.0;
      };
      // Each interval preset's score from pixels, the truth's, and (with noise draws) the
      // de-biased score and its interval: how far the scores are off, and whether the intervals
      // cover the truth, under the cell's conditions (tools/real_camera_study.py).
      Json scores = Json::object();
      for (size_t p = 0; p < kIntervalPresets.size(); ++p) {
        const std::string preset(kIntervalPresets[p]);
        Json entry = {{"tracked", PresetScore(tracked, preset)},
                      {"truth", PresetScore(truth, preset)},
                      {"debiased", nullptr},
                      {"lower", nullptr},
                      {"upper", nullptr}};
        if (tracked.uncertainty) {
          entry["debiased"] = tracked.uncertainty->debiased_score[p];
          entry["lower"] = tracked.uncertainty->interval[p].lower;
          entry["upper"] = tracked.uncertainty->interval[p].upper;
        }
        // Non-finite values (an undefined score) are written as null, never as a number.
        for (auto& [key, value] : entry.items()) {
          if (value.is_number() && !std::isfinite(value.get<double>())) value = nullptr;
        }
        scores[preset] = entry;
      }
      skiers.push_back(
          {{"name", run.name},
           {"status", run.status},
           {"frames_weak", run.frames_weak},
           {"reacquired_frames", run.reacquired_frames},
           {"undetermined_by_silhouette",
            run.undetermined_by_silhouette ? Json(*run.undetermined_by_silhouette) : Json(nullptr)},
           {"mean_joint_rmse_deg", run.accuracy.mean_joint_rmse_rad * 180 / M_PI},
           {"max_joint_rmse_deg", run.accuracy.max_joint_rmse_rad * 180 / M_PI},
           {"pelvis_rmse_m", run.accuracy.pelvis_rmse_m},
           {"frames_any_joint_off_10deg", run.accuracy.frames_any_joint_off},
           {"joints_off_10deg_over_10_frames", JointsOffLong(run.accuracy)},
           {"velocity_correlation", correlation},
           {"velocity_rmse", rmse},
           {"smoothness_tracked", PresetScore(tracked, "smoothness")},
           {"smoothness_truth", PresetScore(truth, "smoothness")},
           {"smoothness_resampled_tracked", mean(tracked.smoothness_resampled)},
           {"smoothness_resampled_truth", mean(truth.smoothness_resampled)},
           {"weak_track", tracked.weak_track},
           {"brightness_change_p90",
            run.brightness.frames_measured > 0 ? Json(run.brightness.p90_abs) : Json(nullptr)},
           {"frames_unlike_calibration", !tracked.frames_not_as_calibrated.empty()},
           {"scores", scores}});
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

}  // namespace

namespace {

// A cell.json of `sweep`, parsed and checked; InputError naming the file when it is not one.
Json ReadCellFile(const fs::path& file, const Sweep& sweep) {
  return ParseCellJson(ReadFileOrThrow(file), file.string(), sweep.factors);
}

// The finished cells of `sweep` in `dir` (cell.json whose key is the cell's key now), by index;
// a missing or stale cell is null.
std::vector<Json> ReadCells(const Sweep& sweep, const fs::path& dir) {
  std::vector<Json> cells(sweep.cells.size());
  for (const SweepCell& cell : sweep.cells) {
    const fs::path file = dir / "cells" / cell.id / "cell.json";
    // Missing: not computed yet. Anything else (unreadable, a folder) is refused, naming it.
    if (RegularFileProblem(file) == kNoSuchFile) continue;
    Json json = ReadCellFile(file, sweep);
    if (json["key"] == cell.key && json["id"] == cell.id) cells[cell.index] = std::move(json);
  }
  return cells;
}

std::vector<Json> Present(const std::vector<Json>& cells) {
  std::vector<Json> present;
  for (const Json& cell : cells) {
    if (!cell.is_null()) present.push_back(cell);
  }
  return present;
}

// What WriteResults() writes, tools/plot_sweep.py's figures included.
std::vector<std::string> ResultFiles(const Sweep& sweep) {
  std::vector<std::string> files = {"sweep.csv", "timings.csv", "summary.json",
                                    "figures/heatmaps.png"};
  for (const std::string& factor : sweep.factors)
    files.push_back("figures/curve_" + factor + ".png");
  return files;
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
    tidy << prefix << ",*,tracks_lost," << cell.value("tracks_lost", Json::array()).size() << "\n";
    for (const Json& skier : cell["skiers"]) {
      const std::string name = skier["name"].get<std::string>();
      if (skier.value("lost", false)) {
        tidy << prefix << "," << name << ",lost,1\n";
        continue;
      }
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
      if (skier.contains("weak_track"))
        tidy << prefix << "," << name << ",weak_track," << (skier["weak_track"].get<bool>() ? 1 : 0)
             << "\n";
      if (skier.contains("brightness_change_p90") && skier["brightness_change_p90"].is_number()) {
        tidy << prefix << "," << name << ",brightness_change_p90,"
             << Number(skier["brightness_change_p90"].get<double>()) << "\n";
      }
      if (skier.contains("frames_unlike_calibration")) {
        tidy << prefix << "," << name << ",frames_unlike_calibration,"
             << (skier["frames_unlike_calibration"].get<bool>() ? 1 : 0) << "\n";
      }
      if (skier.contains("scores")) {
        for (std::string_view preset : kIntervalPresets) {
          const Json& entry = skier["scores"][std::string(preset)];
          for (const char* key : kCellScoreKeys) {
            const Json& value = entry[key];
            tidy << prefix << "," << name << ",score_" << key << "." << preset << ","
                 << (value.is_null() ? "" : Number(value.get<double>())) << "\n";
          }
        }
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
  int failed = 0, lost = 0;
  Json failed_ids = Json::array();
  for (const Json& cell : cells) {
    failed += cell["failed"].get<bool>();
    if (cell["failed"].get<bool>()) failed_ids.push_back(cell["id"]);
    lost += !cell["failed"].get<bool>() && !cell.value("tracks_lost", Json::array()).empty();
  }
  summary["cells_failed"] = failed;
  summary["failed_cells"] = failed_ids;
  summary["cells_with_lost_tracks"] = lost;
  WriteFileAtomically(out / "summary.json", summary.dump(2) + "\n");
  if (figures) {
    const std::string command = "/usr/bin/python3 '" +
                                (DataDir() / "tools" / "plot_sweep.py").string() + "' '" +
                                out.string() + "'";
    if (std::system(command.c_str()) != 0 && progress) {
      progress->Message(
          "warning: the sweep figures could not be drawn (needs /usr/bin/python3 with matplotlib)");
    }
  }
}

}  // namespace

namespace {

// A sweep's folder holds one study: a folder whose summary.json names another sweep is refused
// without --force, so that a slip in --out neither mixes two studies' cells nor replaces one.
void RefuseAnotherSweepsFolder(const fs::path& out, const std::string& name, bool force) {
  std::error_code error;
  const fs::path summary = out / "summary.json";
  if (force || !fs::is_regular_file(summary, error)) return;
  const std::optional<OutputMarker> marker = ReadOutputMarker(out);
  if (!marker || marker->command != "sweep") return;  // the output rules judge it
  const Json written = Json::parse(ReadFileOrThrow(summary.string()), nullptr, false);
  if (!written.is_object() || !written.contains("name") || !written["name"].is_string()) return;
  const std::string other = written["name"].get<std::string>();
  if (other == name) return;
  throw InputError(out.string(), "--out",
                   "holds the results of sweep '" + other + "' (its summary.json), not of '" +
                       name +
                       "': choose another folder (--force writes into it, keeping that sweep's "
                       "cells)");
}

}  // namespace

SweepSummary RunSweep(const SweepRequest& request, ProgressReporter* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (request.shard_count < 1 || request.shard_index < 0 ||
      request.shard_index >= request.shard_count) {
    throw InputError("", "--shard", "expected i/N with 0 <= i < N");
  }
  const Sweep sweep = LoadSweep(request.sweep_path, request.body_path);
  if (request.out_dir.empty()) throw InputError("", "--out", "an output folder is required");
  std::vector<fs::path> inputs(sweep.inputs.begin(), sweep.inputs.end());
  RefuseAnotherSweepsFolder(request.out_dir, sweep.name, request.force);
  OutputStore store(request.out_dir, {"sweep", inputs, request.force});
  const fs::path out = store.path();
  // Cells are found by content: a cell is reused only when its key (factor values, version and
  // every input file) is unchanged and it did not fail; a failed cell is always run again.
  const std::vector<Json> previous = ReadCells(sweep, out);
  std::vector<const SweepCell*> todo;
  SweepSummary summary;
  for (const SweepCell& cell : sweep.cells) {
    if (cell.index % request.shard_count != request.shard_index) continue;
    const Json& done = previous[cell.index];
    if (!done.is_null() && !done["failed"].get<bool>()) {
      ++summary.cells_skipped;
    } else {
      todo.push_back(&cell);
    }
  }
  std::atomic<int> done{0};
  std::mutex mutex;
  std::exception_ptr error;
  std::vector<std::string> cell_folders;
  for (const SweepCell* cell : todo) cell_folders.push_back("cells/" + cell->id + "/");
  store.BeginWriting(std::move(cell_folders));
  try {
    ParallelFor(static_cast<int>(todo.size()), request.jobs, [&](int i) {
      const SweepCell& cell = *todo[i];
      const fs::path cell_dir = out / "cells" / cell.id;
      CreateDirectories(cell_dir);
      const Json json = RunCell(sweep, cell, cell_dir);
      WriteFileAtomically(cell_dir / "cell.json", json.dump(2) + "\n");
      const int finished = ++done;
      std::lock_guard<std::mutex> lock(mutex);
      if (json["failed"].get<bool>()) {
        summary.failed.push_back({cell.id, json["message"].get<std::string>()});
      } else if (!json["tracks_lost"].empty()) {
        ++summary.cells_with_lost_tracks;
      }
      if (progress) {
        std::string line = "sweep " + sweep.name + ": cell " + cell.id + " (" +
                           std::to_string(finished) + "/" + std::to_string(todo.size()) + ")";
        for (const FactorValue& v : cell.values) line += " " + v.factor + "=" + Number(v.value);
        if (json["failed"].get<bool>()) {
          line += "  FAILED: " + json["message"].get<std::string>();
        } else {
          line += "  combined agrees: " +
                  std::string(json["agreement"]["combined"]["agrees"].get<bool>() ? "yes" : "no");
          if (!json["tracks_lost"].empty()) line += " (a track was lost)";
        }
        progress->Message(line + " (" + Number(std::round(json["wall_s"].get<double>() * 10) / 10) +
                          " s)");
      }
    });
  } catch (...) {
    error = std::current_exception();  // the marker is updated first: finished cells are kept
  }
  store.UpdateMarker();
  if (error) std::rethrow_exception(error);
  std::sort(summary.failed.begin(), summary.failed.end(),
            [](const FailedCell& a, const FailedCell& b) { return a.id < b.id; });
  summary.cells_run = done;
  summary.cells_failed = static_cast<int>(summary.failed.size());
  store.BeginWriting(ResultFiles(sweep));
  WriteResults(sweep, Present(ReadCells(sweep, out)), out,
               request.figures && request.shard_count == 1, progress);
  store.UpdateMarker();
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

void MergeSweep(const std::string& sweep_path, const std::vector<std::string>& shard_dirs,
                const std::string& out_dir, bool figures, bool force, ProgressReporter* progress,
                const std::string& body_path) {
  const Sweep sweep = LoadSweep(sweep_path, body_path);
  // Every cell must come from exactly one shard, with the key this sweep file gives it now.
  std::vector<Json> cells(sweep.cells.size());
  std::vector<std::string> from(sweep.cells.size());
  std::vector<fs::path> inputs(sweep.inputs.begin(), sweep.inputs.end());
  for (const std::string& dir : shard_dirs) {
    inputs.push_back(dir);
    const std::optional<OutputMarker> marker = ReadOutputMarker(dir);
    if (!marker || marker->command != "sweep") {
      throw InputError(dir, "", "is not the output folder of a 'skiskill sweep' shard");
    }
    if (marker->version != SkiskillVersion()) {
      throw InputError(dir, "",
                       "was written by skiskill " + marker->version + ", this is " +
                           SkiskillVersion() + ": rerun the shard");
    }
    if (!fs::is_directory(fs::path(dir) / "cells")) continue;
    for (const auto& entry : fs::directory_iterator(fs::path(dir) / "cells")) {
      const fs::path file = entry.path() / "cell.json";
      if (RegularFileProblem(file) == kNoSuchFile) continue;
      const Json json = ReadCellFile(file, sweep);
      const std::string id = json["id"].get<std::string>();
      const auto cell = std::find_if(sweep.cells.begin(), sweep.cells.end(),
                                     [&](const SweepCell& c) { return c.id == id; });
      if (cell == sweep.cells.end() || json["key"] != cell->key) {
        throw InputError(file.string(), "field key",
                         "cell " + id +
                             " belongs to another sweep file, ladder, scenario or "
                             "version than " +
                             sweep_path + ": rerun that shard");
      }
      if (!cells[cell->index].is_null()) {
        throw InputError(file.string(), "",
                         "cell " + id + " is in two shards (" + from[cell->index] + " and " + dir +
                             "): give each shard once");
      }
      cells[cell->index] = json;
      from[cell->index] = dir;
    }
  }
  std::vector<std::string> missing, failed;
  for (const SweepCell& cell : sweep.cells) {
    if (cells[cell.index].is_null())
      missing.push_back(cell.id);
    else if (cells[cell.index]["failed"].get<bool>())
      failed.push_back(cell.id);
  }
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 8; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 8) list += ", ...";
    throw InputError(sweep_path, "",
                     "the shards hold " + std::to_string(sweep.cells.size() - missing.size()) +
                         " of the sweep's " + std::to_string(sweep.cells.size()) +
                         " cells (missing: " + list + "): run the missing shards first");
  }
  if (!failed.empty()) {
    std::string list;
    for (const std::string& id : failed) list += " " + id;
    throw RunError("cells failed in their shards:" + list + ": rerun those shards first");
  }
  RefuseAnotherSweepsFolder(out_dir, sweep.name, force);
  StagedDirectory out(out_dir, {"sweep", inputs, force});
  for (const Json& cell : cells) {
    const fs::path dir = out.path() / "cells" / cell["id"].get<std::string>();
    CreateDirectories(dir);
    WriteFileAtomically(dir / "cell.json", cell.dump(2) + "\n");
  }
  WriteResults(sweep, cells, out.path(), figures, progress);
  out.Commit();
}

}  // namespace skiskill
