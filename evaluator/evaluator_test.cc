#include "evaluator/evaluator.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/trajectory.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// A skier whose every evaluated DOF moves as a sinusoid of the slalom phase (period 1.6 s at
// 30 fps, 91 frames), plus `jerk` times a 5th harmonic, and the left leg `lag` radians behind.
// Velocities are analytic unless `differentiate`.
SkierMotion Synthetic(const std::string& name, double jerk, double lag, int frames = 91,
                      bool differentiate = true) {
  Trajectory position;
  position.values = Eigen::MatrixXd::Zero(frames, kNumDofs);
  Eigen::MatrixXd velocity = Eigen::MatrixXd::Zero(frames, kNumDofs);
  const double omega = 2 * M_PI / 1.6;
  for (int i = 0; i < frames; ++i) {
    const double t = i / 30.0, theta = omega * t;
    position.t_s.push_back(t);
    auto set = [&](std::string_view dof, double amplitude, int order, double phase_lag) {
      const double th = theta - phase_lag;
      position.values(i, DofIndexOrDie(dof)) =
          amplitude * (std::sin(order * th) + jerk * std::sin(5 * th));
      velocity(i, DofIndexOrDie(dof)) =
          amplitude * omega * (order * std::cos(order * th) + 5 * jerk * std::cos(5 * th));
    };
    set("trunk.ty", 0.45, 1, 0);
    set("trunk.tz", 0.02, 2, 0);
    set("trunk.rz", 0.1, 1, 0);
    position.values(i, DofIndexOrDie("trunk.tz")) += 0.8;
    for (const char* side : {"r", "l"}) {
      const double phase = side[0] == 'l' ? lag : 0;
      const std::string p = side;
      set(p + "_upper_leg.rx", 0.25, 1, phase);
      set(p + "_upper_leg.ry", 0.1, 2, phase);
      set(p + "_upper_leg.rz", 0.15, 1, phase);
      set(p + "_lower_leg.ry", 0.15, 2, phase);
      position.values(i, DofIndexOrDie(p + "_upper_leg.ry")) -= 0.5;
      position.values(i, DofIndexOrDie(p + "_lower_leg.ry")) += 0.7;
    }
  }
  SkierMotion motion = MotionFromTrajectory(position.t_s, position.values, name, name + ".csv");
  if (!differentiate) motion.velocity = velocity;
  return motion;
}

std::string WriteCsv(const Trajectory& trajectory, const std::string& name) {
  const fs::path path = fs::temp_directory_path() / name;
  WriteTrajectoryCsv(path, trajectory);
  return path.string();
}

}  // namespace

TEST_CASE("a smooth symmetric skier scores similarity 1 and ratio 1", "[evaluator]") {
  const SkierScores s = ScoreSkier(Synthetic("smooth", 0, 0), EvaluationOptions());
  CHECK(s.period_estimated);
  CHECK(s.period_s == Approx(1.6).margin(0.02));
  CHECK(s.periods_scored == 1);
  for (const auto& similarity : s.similarity) CHECK(*similarity == Approx(1).margin(1e-9));
  // Central differences of a pure sinusoid are a pure sinusoid; the period estimate is within
  // a fraction of a frame of 48, so leakage is small.
  for (const auto& ratio : s.smoothness) CHECK(*ratio > 0.97);
  CHECK(*s.criteria[0] == Approx(1).margin(1e-9));
  CHECK(*s.criteria[6] > 0.95);  // left turn mirrors right turn
}

TEST_CASE("a given period is used as it is", "[evaluator]") {
  EvaluationOptions options;
  options.period_s = 1.6;
  const SkierScores s = ScoreSkier(Synthetic("smooth", 0, 0, 91, false), options);
  CHECK_FALSE(s.period_estimated);
  for (const auto& ratio : s.smoothness) CHECK(*ratio == Approx(1).margin(1e-9));
}

TEST_CASE("jerk lowers smoothness and a lag lowers similarity, and the ranking follows",
          "[evaluator]") {
  EvaluationOptions options;
  options.period_s = 1.6;
  const std::vector<SkierMotion> skiers = {Synthetic("jerky", 0.2, 0.6), Synthetic("smooth", 0, 0),
                                           Synthetic("lagging", 0.05, 0.6)};
  const EvaluationReport report = Evaluate(skiers, options, {"smooth", "lagging", "jerky"});
  CHECK(*FindRanking(report, "smoothness") ==
        std::vector<std::string>{"smooth", "lagging", "jerky"});
  CHECK(*FindRanking(report, "combined") == std::vector<std::string>{"smooth", "lagging", "jerky"});
  const SkierScores& lagging = report.skiers[2];
  // The lag-aware similarity sees through the lag: 0.6 rad of a 48-frame period is 4.58 frames.
  // Velocity cos(th) + 0.25 cos(5 th) against its copy 0.6 rad later: (cos 0.6 + 0.0625 cos 3)
  // / 1.0625.
  CHECK(*lagging.similarity[0] ==
        Approx((std::cos(0.6) + 0.0625 * std::cos(3.0)) / 1.0625).margin(0.01));
  CHECK(*lagging.lagged_similarity[0].correlation > 0.99);
  CHECK(lagging.lagged_similarity[0].lag_s == Approx(0.6 / (2 * M_PI) * 1.6).margin(0.01));
  const nlohmann::ordered_json json = ReportToJson(report);
  CHECK(json["agreement"]["combined"]["kendall_tau"] == 1.0);
  CHECK(json["skiers"][0]["scores"].contains("similarity"));
  CHECK(json["skiers"][0]["smoothness"].size() == 11);
  CHECK(json["ranking"]["smoothness"][0] == "smooth");
}

TEST_CASE("a constant series is reported as null with a warning, never NaN", "[evaluator]") {
  SkierMotion motion = Synthetic("still", 0, 0);
  motion.velocity.col(DofIndexOrDie("r_upper_leg.rz")).setZero();
  motion.velocity.col(DofIndexOrDie("l_upper_leg.rz")).setZero();
  EvaluationReport report = Evaluate({motion}, EvaluationOptions());
  const SkierScores& s = report.skiers[0];
  CHECK_FALSE(s.similarity[2].has_value());
  CHECK_FALSE(s.smoothness[2].has_value());
  CHECK(s.warnings.size() >= 2);
  const std::string text = ReportToJson(report).dump();
  CHECK(text.find("NaN") == std::string::npos);
  CHECK(text.find("\"hip_twist\":null") != std::string::npos);
  CHECK(std::isfinite(PresetScore(s, "combined")));
}

TEST_CASE("less than one period is an error, not a guess", "[evaluator]") {
  EvaluationOptions options;
  options.period_s = 1.6;
  CHECK_THROWS_WITH(ScoreSkier(Synthetic("short", 0, 0, 40), options),
                    Catch::Contains("less than one slalom period") && Catch::Contains("short.csv"));
  CHECK_THROWS_WITH(ScoreSkier(Synthetic("short", 0, 0, 40), EvaluationOptions()),
                    Catch::Contains("no slalom period found"));
}

TEST_CASE("velocity files: non-uniform t is refused, a missing column named", "[evaluator]") {
  Trajectory velocity;
  velocity.values = Synthetic("v", 0, 0).velocity;
  for (int i = 0; i < velocity.values.rows(); ++i) velocity.t_s.push_back(i / 30.0);
  const SkierMotion read = MotionFromVelocityCsv(WriteCsv(velocity, "skiskill_v.csv"), "v");
  CHECK(read.fps() == Approx(30));
  velocity.t_s[40] += 0.01;
  CHECK_THROWS_WITH(MotionFromVelocityCsv(WriteCsv(velocity, "skiskill_v2.csv"), "v"),
                    Catch::Contains("not uniformly sampled") && Catch::Contains("line 42"));
  const fs::path path = fs::temp_directory_path() / "skiskill_v3.csv";
  std::ofstream(path) << "t,trunk.tx\n0,1\n0.1,2\n";
  CHECK_THROWS_WITH(MotionFromVelocityCsv(path.string(), "v"),
                    Catch::Contains("missing column 'trunk.ty'"));
}

TEST_CASE("presets weigh eq. 12 as the paper does", "[evaluator]") {
  SkierScores s;
  s.similarity = {0.8, 0.6, 0.4, 0.2};
  for (auto& r : s.smoothness) r = 0.9;
  CHECK(PresetScore(s, "similarity") == Approx(0.5));
  CHECK(PresetScore(s, "smoothness") == Approx(0.9));
  CHECK(PresetScore(s, "combined") == Approx((2.0 + 9.9) / 15));
  s.criteria = {0.5, 0.7, 0.9, std::nullopt, 0.1, 0.2, 0.3};
  CHECK(PresetScore(s, "beginner_observer") == Approx(0.5));
  CHECK(PresetScore(s, "intermediate_observer") == Approx(0.7));
  CHECK(PresetScore(s, "expert_observer") == Approx((0.5 + 0.7 + 0.9 + 0.1 + 0.2 + 0.3) / 6));
}

TEST_CASE("a weights file sets alpha and beta by name", "[evaluator]") {
  const fs::path path = fs::temp_directory_path() / "skiskill_weights.yaml";
  std::ofstream(path) << "alpha: {knee_flexion: 1.0}\nbeta: {trunk.rz: 0.5}\n";
  const Weights w = ReadWeightsFile(path.string());
  CHECK(w.alpha[3] == 1.0);
  CHECK(w.beta[10] == 0.5);
  std::ofstream(path) << "alpha: {knee: 1.0}\n";
  CHECK_THROWS_WITH(ReadWeightsFile(path.string()), Catch::Contains("unknown motion"));
}
