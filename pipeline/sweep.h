// `skiskill sweep`: a sensitivity study. A grid (or list) of cells over scenario, render and
// tracker options, each cell the whole pipeline on a ladder; per cell the ranking agreement for
// each preset, per-DOF tracked-vs-true velocity correlation and RMSE, tracking failures and the
// time taken. Cells run in parallel, resume, and shard for a cluster scheduler.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/progress.h"

namespace skiskill {

// One factor's value in a cell.
struct FactorValue {
  std::string factor;
  double value = 0;
};

struct SweepCell {
  int index = 0;
  std::string id;  // "c007"
  std::vector<FactorValue> values;
  // Digest of the factor values, the program's version and every file the cell's pipeline reads
  // (ladder, scenarios, trajectories, body model): a finished cell is reused only under the same
  // key.
  std::string key;
};

// At most this many cells in one sweep file.
inline constexpr size_t kMaxSweepCells = 10000;

struct Sweep {
  std::string name;
  std::string path;
  std::string ladder_path;                  // absolute, or relative to the working folder
  std::string body_path;                    // --body for skiers without body: ("" the default)
  std::vector<std::string> factors;         // in the file's order
  std::vector<std::vector<double>> levels;  // per factor, in the file's order (grid)
  std::vector<SweepCell> cells;
  std::vector<std::string> inputs;  // the files a cell reads: sweep, ladder, body, skiers
};

// The factor names a sweep may vary (see scenarios/README.md, "Sweeps").
const std::vector<std::string>& SweepFactorNames();

// Reads a sweep file: `ladder:`, and `grid:` (factor: [values], every combination) or `cells:` (a
// list of {factor: value}). Throws InputError naming the file, line and what is allowed.
// body_path: --body (see Sweep::body_path); it and every skier's own body enter the cells' keys.
Sweep LoadSweep(const std::string& path, const std::string& body_path = "");

struct SweepRequest {
  std::string sweep_path;
  std::string out_dir;
  std::string body_path;  // --body (see Sweep::body_path)
  int jobs = 0;           // cells in parallel; 0: the number of cores
  int shard_index = 0;    // run cells with index % shard_count == shard_index
  int shard_count = 1;
  bool figures = true;
  bool force = false;  // --force: write into a folder holding other files (keeping them)
};

struct FailedCell {
  std::string id;
  std::string message;  // why
};

struct SweepSummary {
  int cells_run = 0, cells_skipped = 0, cells_failed = 0;
  int cells_with_lost_tracks = 0;  // finished, but a skier's track was lost (recorded in sweep.csv)
  std::vector<FailedCell> failed;  // cells that could not be computed; rerun on the next run
  double wall_s = 0;
};

// The fields of each skier's `scores.PRESET` in a cell.json (PRESET one of kIntervalPresets): the
// score from pixels, the truth's, and, when the track came with noise draws, the de-biased score
// and its interval (ScoreUncertainty); each a number or null.
inline constexpr const char* kCellScoreKeys[] = {"tracked", "truth", "debiased", "lower", "upper"};

// A sweep's cells/ID/cell.json from `text`, with every field the results are made of checked
// (types, finite numbers, every preset, each of `factors`). Throws InputError naming `path` and
// the field.
nlohmann::ordered_json ParseCellJson(const std::string& text, const std::string& path,
                                     const std::vector<std::string>& factors);

// Runs the sweep's cells into out_dir/cells/ID/ (a finished cell whose key is unchanged is not run
// again; a failed one is), then writes out_dir/sweep.csv (tidy: cell, factors, skier, metric,
// value), timings.csv, summary.json and, unless sharded, the figures (tools/plot_sweep.py).
SweepSummary RunSweep(const SweepRequest& request, ProgressReporter* progress);

// Joins shards: every cells/*/cell.json under the given folders into out_dir (whole or nothing, as
// RunSweep does after its cells). Throws InputError when a shard is not of this sweep file and
// version, when a cell is in two shards or in none, and RunError when a cell failed.
// body_path: the --body the shards ran with (it is part of each cell's key).
void MergeSweep(const std::string& sweep_path, const std::vector<std::string>& shard_dirs,
                const std::string& out_dir, bool figures, bool force, ProgressReporter* progress,
                const std::string& body_path = "");

}  // namespace skiskill
