// The sweep reader: LoadSweep, ParseCellJson and the factor table (sweep_factors.h). In
// skiskill_pipeline_files with the ladder reader: what a sweep file says, without the tracker.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/data_dir.h"
#include "common/error.h"
#include "common/files.h"
#include "common/output_folder.h"
#include "common/yaml_reader.h"
#include "pipeline/ladder.h"
#include "pipeline/sweep.h"
#include "pipeline/sweep_factors.h"
#include "scenarios/scenario.h"
#include "tracker/tracker.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace sweep_internal {

const std::vector<SweepFactor>& FactorTable() {
  static const std::vector<SweepFactor> table = {
      {"noise_sigma_grey", 0, 100, false, false,
       [](double v, Scenario* s, TrackerOptions*) { s->degrade.noise_sigma_grey = v; }},
      {"poisson_gain", 0, 1000, false, false,
       [](double v, Scenario* s, TrackerOptions*) { s->degrade.poisson_gain = v; }},
      {"blur_sigma_px", 0, 20, false, false,
       [](double v, Scenario* s, TrackerOptions*) { s->degrade.blur_sigma_px = v; }},
      {"jpeg_quality", 0, 100, true, false,
       [](double v, Scenario* s, TrackerOptions*) {
         s->degrade.jpeg_quality = static_cast<int>(std::lround(v));
       }},
      {"motion_blur_samples", 1, 64, true, false,
       [](double v, Scenario* s, TrackerOptions*) {
         s->degrade.motion_blur_samples = static_cast<int>(std::lround(v));
       }},
      {"frame_step", 1, 100, true, false,
       [](double v, Scenario* s, TrackerOptions*) {
         s->degrade.frame_step = static_cast<int>(std::lround(v));
       }},
      {"fps", 1, 1000, false, false, [](double v, Scenario* s, TrackerOptions*) { s->fps = v; }},
      {"image_scale", 0.05, 4, false, false,
       [](double v, Scenario* s, TrackerOptions*) {
         const double focal =
             s->render.focal_px > 0 ? s->render.focal_px : DefaultFocalPx(s->render.width);
         s->render.width = static_cast<int>(std::lround(s->render.width * v));
         s->render.height = static_cast<int>(std::lround(s->render.height * v));
         s->render.focal_px = focal * v;
       }},
      {"texture_contrast_grey", 0, 128, false, false,
       [](double v, Scenario* s, TrackerOptions*) { s->render.texture_contrast_grey = v; }},
      {"texture_feature_size_m", 0.005, 1, false, false,
       [](double v, Scenario* s, TrackerOptions*) { s->render.texture_feature_size_m = v; }},
      {"lighting", 0, 1, true, false,
       [](double v, Scenario* s, TrackerOptions*) { s->render.lighting = v > 0.5; }},
      {"init_error_rad", 0, 1, false, false,
       [](double v, Scenario* s, TrackerOptions*) { s->init_error.sigma_rad = v; }},
      {"init_error_m", 0, 1, false, false,
       [](double v, Scenario* s, TrackerOptions*) { s->init_error.sigma_m = v; }},
      {"init_error_seed", 0, 1 << 30, true, false,
       [](double v, Scenario* s, TrackerOptions*) {
         s->init_error.seed = static_cast<int>(std::lround(v));
       }},
      {"degrade_seed", 0, 1 << 30, true, false,
       [](double v, Scenario* s, TrackerOptions*) {
         s->degrade.seed = static_cast<int>(std::lround(v));
       }},
      {"camera_x_m", -1000, 1000, false, false,
       [](double v, Scenario* s, TrackerOptions*) { s->render.camera_position_m[0] = v; }},
      {"smoothing_strength", 1e-3, 1e3, false, true,
       [](double v, Scenario*, TrackerOptions* t) { t->smoother.strength = v; }},
      {"kalman_accel_sigma", 1e-3, 1e4, false, true,
       [](double v, Scenario*, TrackerOptions* t) { t->smoother.accel_sigma_rad = v; }},
      {"region_weight", 0, 100, false, true,
       [](double v, Scenario*, TrackerOptions* t) { t->region_weight = v; }},
      {"anchor_weight", 0, 100, false, true,
       [](double v, Scenario*, TrackerOptions* t) { t->anchor_weight = v; }},
      {"refine_hand_fit", 0, 1, true, true,
       [](double v, Scenario*, TrackerOptions* t) { t->refine_initial_pose = v > 0.5; }},
      {"brightness", 0, 1, true, true,
       [](double v, Scenario*, TrackerOptions* t) { t->compensate_brightness = v > 0.5; }},
      {"shading", 0, 2, true, true,
       [](double v, Scenario*, TrackerOptions* t) {
         t->SetShadingOrderOrOff(static_cast<int>(std::lround(v)));
       }},
      {"limb_search", 0, 1, true, true,
       [](double v, Scenario*, TrackerOptions* t) { t->search_limbs_each_frame = v > 0.5; }},
      {"occlusion_recheck", 0, 1, true, true,
       [](double v, Scenario*, TrackerOptions* t) { t->recheck_occlusion = v > 0.5; }},
      {"max_reacquisitions", 0, 100, true, true,
       [](double v, Scenario*, TrackerOptions* t) {
         t->max_reacquisitions = static_cast<int>(std::lround(v));
       }},
  };
  return table;
}

const SweepFactor* FindFactor(const std::string& name) {
  for (const SweepFactor& factor : FactorTable()) {
    if (name == factor.name) return &factor;
  }
  return nullptr;
}

std::string Number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

}  // namespace sweep_internal

namespace {

using Json = nlohmann::ordered_json;
using sweep_internal::FactorTable;
using sweep_internal::FindFactor;
using sweep_internal::Number;
using sweep_internal::SweepFactor;

// Throws InputError when `value` is outside `factor`'s range or not a whole number where one is
// needed.
void CheckFactorValue(const SweepFactor& factor, double value, const std::string& path,
                      const std::string& where) {
  std::ostringstream range;
  range << "[" << factor.lower << ", " << factor.upper << "]";
  if (!(value >= factor.lower && value <= factor.upper)) {
    std::ostringstream what;
    what << factor.name << " = " << value << " is outside its range " << range.str();
    throw InputError(path, where, what.str());
  }
  if (factor.integer && value != std::round(value)) {
    std::ostringstream what;
    what << factor.name << " = " << value << " must be a whole number";
    throw InputError(path, where, what.str());
  }
}

// 64-bit FNV-1a: a stable digest of a cell's inputs (the same on every machine and run).
uint64_t Fnv1a(const std::string& bytes, uint64_t hash = 1469598103934665603ull) {
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string Hex(uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string CellId(int index) {
  char id[16];
  std::snprintf(id, sizeof(id), "c%03d", index);
  return id;
}

}  // namespace

Json ParseCellJson(const std::string& text, const std::string& path,
                   const std::vector<std::string>& factors) {
  Json json = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) throw InputError(path, "", "is not JSON (a sweep cell.json)");
  auto fail = [&](const std::string& field, const std::string& what) -> void {
    throw InputError(path, "field " + field, what);
  };
  auto need = [&](const Json& object, const std::string& where, const char* key,
                  bool (Json::*is)() const noexcept, const char* kind) -> const Json& {
    if (!object.is_object()) fail(where, "expected an object");
    const auto it = object.find(key);
    const std::string field = where.empty() ? key : where + "." + key;
    if (it == object.end()) fail(field, std::string("missing (expected ") + kind + ")");
    if (!((*it).*is)()) fail(field, std::string("expected ") + kind);
    return *it;
  };
  auto finite = [&](const Json& value, const std::string& field) {
    if (!std::isfinite(value.get<double>())) fail(field, "expected a finite number");
  };
  need(json, "", "id", &Json::is_string, "text");
  need(json, "", "key", &Json::is_string, "text");
  need(json, "", "index", &Json::is_number_integer, "a whole number");
  const bool failed = need(json, "", "failed", &Json::is_boolean, "true or false").get<bool>();
  finite(need(json, "", "wall_s", &Json::is_number, "a number"), "wall_s");
  const Json& values = need(json, "", "values", &Json::is_object, "an object");
  for (const std::string& factor : factors)
    finite(need(values, "values", factor.c_str(), &Json::is_number, "a number"),
           "values." + factor);
  if (failed) {
    need(json, "", "message", &Json::is_string, "text");
    return json;
  }
  const Json& lost = need(json, "", "tracks_lost", &Json::is_array, "a list");
  for (const Json& name : lost) {
    if (!name.is_string()) fail("tracks_lost", "expected a list of names");
  }
  const Json& agreement = need(json, "", "agreement", &Json::is_object, "an object");
  for (std::string_view preset : kPresetNames) {
    const std::string where = "agreement." + std::string(preset);
    const Json& entry =
        need(agreement, "agreement", std::string(preset).c_str(), &Json::is_object, "an object");
    need(entry, where, "agrees", &Json::is_boolean, "true or false");
    need(entry, where, "matches_truth", &Json::is_boolean, "true or false");
    if (entry.contains("kendall_tau")) {
      finite(need(entry, where, "kendall_tau", &Json::is_number, "a number"),
             where + ".kendall_tau");
      finite(need(entry, where, "spearman_rho", &Json::is_number, "a number"),
             where + ".spearman_rho");
    }
  }
  for (const Json& skier : need(json, "", "skiers", &Json::is_array, "a list")) {
    need(skier, "skiers[]", "name", &Json::is_string, "text");
    if (skier.contains("lost")) {
      need(skier, "skiers[]", "lost", &Json::is_boolean, "true or false");
      if (skier["lost"].get<bool>()) continue;
    }
    for (const auto& [dof, value] :
         need(skier, "skiers[]", "velocity_correlation", &Json::is_object, "an object").items()) {
      if (!value.is_null() && !value.is_number())
        fail("skiers[].velocity_correlation." + dof, "expected a number or null");
    }
    for (const auto& [dof, value] :
         need(skier, "skiers[]", "velocity_rmse", &Json::is_object, "an object").items()) {
      if (!value.is_number()) fail("skiers[].velocity_rmse." + dof, "expected a number");
    }
    for (const char* metric : {"smoothness_tracked", "smoothness_truth",
                               "smoothness_resampled_tracked", "smoothness_resampled_truth"})
      need(skier, "skiers[]", metric, &Json::is_number, "a number");
    // Cells written before the scores were recorded lack these two; when present they are checked.
    if (skier.contains("weak_track"))
      need(skier, "skiers[]", "weak_track", &Json::is_boolean, "true or false");
    // Cells written before the brightness change was measured lack these; checked when present.
    if (skier.contains("frames_unlike_calibration")) {
      need(skier, "skiers[]", "frames_unlike_calibration", &Json::is_boolean, "true or false");
    }
    if (skier.contains("brightness_change_p90") && !skier["brightness_change_p90"].is_null() &&
        !skier["brightness_change_p90"].is_number()) {
      fail("skiers[].brightness_change_p90", "expected a number or null");
    }
    if (skier.contains("scores")) {
      const Json& scores = need(skier, "skiers[]", "scores", &Json::is_object, "an object");
      for (std::string_view preset : kIntervalPresets) {
        const std::string where = "skiers[].scores." + std::string(preset);
        const Json& entry = need(scores, "skiers[].scores", std::string(preset).c_str(),
                                 &Json::is_object, "an object");
        for (const char* key : kCellScoreKeys) {
          const auto it = entry.find(key);
          if (it == entry.end()) fail(where + "." + key, "missing (expected a number or null)");
          if (!it->is_null() && !(it->is_number() && std::isfinite(it->get<double>())))
            fail(where + "." + key, "expected a finite number or null");
        }
      }
    }
  }
  return json;
}

const std::vector<std::string>& SweepFactorNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const SweepFactor& factor : FactorTable()) list.push_back(factor.name);
    return list;
  }();
  return names;
}

Sweep LoadSweep(const std::string& path, const std::string& body_path) {
  const YamlMap root(LoadYamlFile(path), path, "");
  root.AllowOnly({"name", "ladder", "grid", "cells", "description"});
  Sweep sweep;
  sweep.path = path;
  sweep.body_path = body_path;
  sweep.name = root.String("name", fs::path(path).stem().string());
  const std::string ladder = root.String("ladder", "");
  if (ladder.empty())
    throw InputError(path, "field ladder",
                     "a sweep needs a ladder (a path relative to the sweep file)");
  sweep.ladder_path = ResolveRelativeTo(path, ladder);
  if (const std::string problem = RegularFileProblem(sweep.ladder_path); !problem.empty()) {
    throw InputError(path, root.Where("ladder"),
                     problem == kNoSuchFile ? "no such ladder " + sweep.ladder_path
                                            : "ladder " + sweep.ladder_path + ": " + problem);
  }
  // The ladder is read now: a file that is not a ladder (a sweep, a scenario) is refused here, not
  // found out cell by cell.
  Ladder loaded;
  try {
    loaded = LoadLadder(sweep.ladder_path);
  } catch (const InputError& e) {
    throw InputError(path, root.Where("ladder"),
                     "'" + sweep.ladder_path + "' is not a usable ladder: " + e.what());
  }
  if (root.Has("grid") == root.Has("cells"))
    throw InputError(path, "", "give either grid: or cells:");
  auto check_factor = [&](const std::string& name, const std::string& where) -> const SweepFactor& {
    const SweepFactor* factor = FindFactor(name);
    if (factor == nullptr) {
      std::string list;
      for (const std::string& n : SweepFactorNames()) list += (list.empty() ? "" : ", ") + n;
      throw InputError(path, where, "unknown factor '" + name + "' (allowed: " + list + ")");
    }
    return *factor;
  };
  if (root.Has("grid")) {
    const YamlMap grid = root.Map("grid");
    for (const std::string& name : grid.Keys()) {
      const SweepFactor& factor = check_factor(name, grid.Where(name.c_str()));
      std::vector<double> levels = grid.Numbers(name.c_str(), {}, 0, -1e6, 1e6);
      if (levels.empty())
        throw InputError(path, grid.Where(name.c_str()), "a factor needs at least one value");
      for (double level : levels) CheckFactorValue(factor, level, path, grid.Where(name.c_str()));
      for (size_t a = 0; a < levels.size(); ++a) {
        for (size_t b = a + 1; b < levels.size(); ++b) {
          if (levels[a] == levels[b])
            throw InputError(path, grid.Where(name.c_str()),
                             "lists the value " + Number(levels[a]) + " twice");
        }
      }
      if (std::find(sweep.factors.begin(), sweep.factors.end(), name) != sweep.factors.end())
        throw InputError(path, grid.Where(name.c_str()), "names factor '" + name + "' twice");
      sweep.factors.push_back(name);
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
      for (const std::string& name : item.Keys()) {
        const SweepFactor& factor = check_factor(name, item.Where(name.c_str()));
        if (cell.index > 0 &&
            std::find(sweep.factors.begin(), sweep.factors.end(), name) == sweep.factors.end()) {
          // Otherwise the cells before it would silently take this cell's value as theirs.
          throw InputError(path, item.Where(name.c_str()),
                           "cell " + std::to_string(cell.index + 1) + " names '" + name +
                               "', which the first cell does not: the first cell is the "
                               "baseline and gives every factor's value, which a later cell that "
                               "does not name the factor takes");
        }
        cell.values.push_back({name, item.Number(name.c_str(), 0, -1e6, 1e6)});
        CheckFactorValue(factor, cell.values.back().value, path, item.Where(name.c_str()));
        if (std::find(sweep.factors.begin(), sweep.factors.end(), name) == sweep.factors.end()) {
          sweep.factors.push_back(name);
          sweep.levels.emplace_back();
        }
        auto& levels = sweep.levels[std::find(sweep.factors.begin(), sweep.factors.end(), name) -
                                    sweep.factors.begin()];
        if (std::find(levels.begin(), levels.end(), cell.values.back().value) == levels.end())
          levels.push_back(cell.values.back().value);
      }
      sweep.cells.push_back(cell);
    }
    // A list names factors per cell: a factor a cell does not name takes the first cell's value.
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
  if (sweep.cells.size() > kMaxSweepCells) {
    throw InputError(path, "",
                     "has " + std::to_string(sweep.cells.size()) +
                         " cells, more than the limit of " + std::to_string(kMaxSweepCells) +
                         ": split it into several sweeps");
  }
  // What a cell's result depends on besides its factor values: the program itself (its version
  // and build ID: any change to the code) and every file the pipeline reads. A change to any of
  // them recomputes the cell; nothing else does.
  sweep.inputs = {path, sweep.ladder_path};
  std::string digest_text =
      std::string("skiskill ") + SkiskillVersion() + " build " + SkiskillBuildId() + "\n";
  digest_text += "ladder\n" + ReadFileOrThrow(sweep.ladder_path) + "\n";
  for (const LadderSkier& skier : loaded.skiers) {
    const std::string& file =
        skier.scenario_path.empty() ? skier.trajectory_path : skier.scenario_path;
    const std::string body = SkierBodyPath(skier, body_path);
    sweep.inputs.push_back(file);
    if (std::find(sweep.inputs.begin(), sweep.inputs.end(), body) == sweep.inputs.end())
      sweep.inputs.push_back(body);
    digest_text += skier.name + "\n" + ReadFileOrThrow(file) + "\n";
    digest_text += "body\n" + ReadFileOrThrow(body) + "\n";
  }
  const uint64_t inputs_digest = Fnv1a(digest_text);
  for (SweepCell& cell : sweep.cells) {
    std::string values;
    for (const FactorValue& v : cell.values) values += v.factor + "=" + Number(v.value) + ";";
    cell.key = Hex(Fnv1a(values, inputs_digest));
  }
  return sweep;
}

}  // namespace skiskill
