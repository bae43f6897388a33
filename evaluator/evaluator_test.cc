#include "evaluator/evaluator.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

#include "common/error.h"
#include "common/trajectory.h"
#include "evaluator/signal.h"
#include "tests/temp_folder.h"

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
  const fs::path path = TestTemp() / name;
  WriteTrajectoryCsv(path, trajectory);
  return path.string();
}

}  // namespace

TEST_CASE("evaluator/a_smooth_symmetric_skier_scores_similarity_1_and_ratio_1", "[evaluator]") {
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

TEST_CASE("evaluator/a_given_period_is_used_as_it_is", "[evaluator]") {
  EvaluationOptions options;
  options.period_s = 1.6;
  const SkierScores s = ScoreSkier(Synthetic("smooth", 0, 0, 91, false), options);
  CHECK_FALSE(s.period_estimated);
  for (const auto& ratio : s.smoothness) CHECK(*ratio == Approx(1).margin(1e-9));
}

TEST_CASE("evaluator/jerk_lowers_smoothness_and_a_lag_lowers_similarity_and_the_ranking_follows",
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

TEST_CASE("evaluator/a_constant_series_is_reported_as_null_with_a_warning_never_NaN",
          "[evaluator]") {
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

TEST_CASE("evaluator/less_than_one_period_is_an_error_not_a_guess", "[evaluator]") {
  EvaluationOptions options;
  options.period_s = 1.6;
  CHECK_THROWS_WITH(ScoreSkier(Synthetic("short", 0, 0, 40), options),
                    Catch::Contains("less than one slalom period") && Catch::Contains("short.csv"));
  CHECK_THROWS_WITH(ScoreSkier(Synthetic("short", 0, 0, 40), EvaluationOptions()),
                    Catch::Contains("no slalom period found"));
}

TEST_CASE("evaluator/velocity_files_non_uniform_t_is_refused_a_missing_column_named",
          "[evaluator]") {
  Trajectory velocity;
  velocity.values = Synthetic("v", 0, 0).velocity;
  for (int i = 0; i < velocity.values.rows(); ++i) velocity.t_s.push_back(i / 30.0);
  const SkierMotion read = MotionFromVelocityCsv(WriteCsv(velocity, "skiskill_v.csv"), "v");
  CHECK(read.fps() == Approx(30));
  velocity.t_s[40] += 0.01;
  CHECK_THROWS_WITH(MotionFromVelocityCsv(WriteCsv(velocity, "skiskill_v2.csv"), "v"),
                    Catch::Contains("not uniformly sampled") && Catch::Contains("line 42"));
  const fs::path path = TestTemp() / "skiskill_v3.csv";
  std::ofstream(path) << "t,trunk.tx\n0,1\n0.1,2\n";
  CHECK_THROWS_WITH(MotionFromVelocityCsv(path.string(), "v"),
                    Catch::Contains("missing column 'trunk.ty'"));
}

TEST_CASE("evaluator/presets_weigh_eq_12_as_the_paper_does", "[evaluator]") {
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

namespace {

// A synthetic lateral (trunk.ty) velocity with a known period, for the period estimate and the
// segmentation. Position p = sin φ + 0.1 sin 3φ + 0.05 sin(2φ + 0.3) of the phase φ = θ − (h/2)
// sin 2θ (hesitation h at every turn change), θ advancing by 2π per local period T(t), which runs
// linearly from (1 − drift) T to (1 + drift) T over the clip.
struct ClipOptions {
  int periods = 4;         // whole periods
  double partial = 0.3;    // extra periods, split between the two ends
  double period_s = 1.55;  // mean of the local period (exactly the period when drift is 0)
  double fps = 30;
  double drift = 0;            // share of the period, ±
  double hesitation = 0;       // 0..1
  double tremor = 0;           // RMS of 3-8 Hz tremor, share of the velocity's RMS
  double start_transient = 0;  // a decaying lateral push at the start, share of the peak velocity
  double end_fade = 0;         // share of the motion faded out over the last half period
  unsigned seed = 1;
};

struct Clip {
  Eigen::VectorXd velocity;
  std::vector<double> theta;  // θ at each frame
  double duration_s = 0;
  double mean_period_s = 0;  // duration / cycles of θ
  ClipOptions options;
  // The local period from time t: the time θ takes to advance 2π from θ(t).
  double LocalPeriodFrom(double t) const;
  double Theta(double t) const;
  // The times of the upward zero crossings of the velocity without tremor or transients.
  std::vector<double> TrueCrossingTimes() const;
};

std::vector<double> Clip::TrueCrossingTimes() const {
  // The upward zero of dp/dφ = cos φ + 0.3 cos 3φ + 0.1 cos(2φ + 0.3), found on a fine grid.
  auto g = [](double phi) {
    return std::cos(phi) + 0.3 * std::cos(3 * phi) + 0.1 * std::cos(2 * phi + 0.3);
  };
  double phi_c = 0;
  for (int i = 0; i < 200000; ++i) {
    const double a = 2 * M_PI * i / 200000, b = 2 * M_PI * (i + 1) / 200000;
    if (g(a) <= 0 && g(b) > 0) phi_c = a;
  }
  const double h = options.hesitation;
  auto solve = [](const std::function<double(double)>& f, double target, double lo, double hi) {
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (f(mid) < target ? lo : hi) = mid;
    }
    return lo;
  };
  const double theta_begin = Theta(0), theta_end = Theta(duration_s);
  std::vector<double> times;
  for (int m = -2;; ++m) {
    const double phi = phi_c + 2 * M_PI * m;
    const double theta =
        solve([&](double th) { return th - 0.5 * h * std::sin(2 * th); }, phi, phi - 2, phi + 2);
    if (theta > theta_end) break;
    if (theta < theta_begin) continue;
    times.push_back(solve([&](double t) { return Theta(t); }, theta, 0, duration_s));
  }
  return times;
}

double Clip::Theta(double t) const {
  const double theta0 = 2 * M_PI * 0.37;
  const double a = options.period_s * (1 - options.drift),
               b = 2 * options.period_s * options.drift / duration_s;
  if (options.drift == 0) return theta0 + 2 * M_PI * t / options.period_s;
  return theta0 + 2 * M_PI * std::log((a + b * t) / a) / b;
}

double Clip::LocalPeriodFrom(double t) const {
  const double target = Theta(t) + 2 * M_PI;
  double lo = t, hi = t + 3 * options.period_s;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (Theta(mid) < target ? lo : hi) = mid;
  }
  return lo - t;
}

Clip MakeClip(const ClipOptions& options) {
  Clip clip;
  clip.options = options;
  // The duration holds periods + partial cycles of θ: solve for it (θ's rate depends on it).
  const double cycles = options.periods + options.partial;
  clip.duration_s = cycles * options.period_s;
  if (options.drift != 0) {
    // cycles = ln((1 + d)/(1 − d)) D / (2 d T): D = cycles 2 d T / ln((1 + d)/(1 − d)).
    const double d = options.drift;
    clip.duration_s = cycles * 2 * d * options.period_s / std::log((1 + d) / (1 - d));
  }
  clip.mean_period_s = clip.duration_s / cycles;
  const int n = static_cast<int>(std::floor(clip.duration_s * options.fps)) + 1;
  clip.velocity.resize(n);
  const double h = options.hesitation;
  for (int i = 0; i < n; ++i) {
    const double t = i / options.fps, theta = clip.Theta(t);
    const double local =
        options.period_s * (1 + options.drift * (2 * t / clip.duration_s - 1));  // T(t)
    const double phi = theta - 0.5 * h * std::sin(2 * theta);
    const double dp_dphi = std::cos(phi) + 0.3 * std::cos(3 * phi) + 0.1 * std::cos(2 * phi + 0.3);
    clip.velocity[i] = dp_dphi * (1 - h * std::cos(2 * theta)) * 2 * M_PI / local;
    clip.theta.push_back(theta);
  }
  const double rms = std::sqrt(clip.velocity.squaredNorm() / n),
               peak = clip.velocity.cwiseAbs().maxCoeff();
  std::mt19937 rng(options.seed);
  if (options.tremor > 0) {
    std::uniform_real_distribution<double> frequency(3, 8), phase(0, 2 * M_PI);
    Eigen::VectorXd tremor = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < 16; ++j) {
      const double f = frequency(rng), p = phase(rng);
      for (int i = 0; i < n; ++i) tremor[i] += std::sin(2 * M_PI * f * i / options.fps + p);
    }
    clip.velocity += tremor * (options.tremor * rms / std::sqrt(tremor.squaredNorm() / n));
  }
  for (int i = 0; i < n; ++i) {
    const double t = i / options.fps;
    clip.velocity[i] += options.start_transient * peak * std::exp(-t / (0.15 * options.period_s));
    const double to_end = clip.duration_s - t;
    if (to_end < 0.5 * options.period_s)
      clip.velocity[i] *= 1 - options.end_fade * (1 - to_end / (0.5 * options.period_s));
  }
  return clip;
}

// The conditions every period test runs under.
std::vector<std::pair<std::string, ClipOptions>> Conditions() {
  std::vector<std::pair<std::string, ClipOptions>> conditions;
  ClipOptions clean;
  conditions.emplace_back("clean with a partial period", clean);
  ClipOptions tremor;
  tremor.tremor = 0.1;
  tremor.hesitation = 0.6;
  tremor.seed = 3;
  conditions.emplace_back("hesitations 0.6 and tremor 10%", tremor);
  ClipOptions faster;
  faster.drift = -0.15;  // the period shrinks from 1.15 T to 0.85 T
  faster.tremor = 0.05;
  conditions.emplace_back("period drifting 1.15 T to 0.85 T, tremor 5%", faster);
  ClipOptions slower;
  slower.drift = 0.15;
  slower.hesitation = 0.3;
  slower.tremor = 0.05;
  slower.seed = 5;
  conditions.emplace_back("period drifting 0.85 T to 1.15 T, hesitations, tremor", slower);
  ClipOptions transients;
  transients.start_transient = 0.8;
  transients.end_fade = 0.8;
  transients.partial = 0.45;
  transients.tremor = 0.05;
  transients.seed = 9;
  conditions.emplace_back("start-up push and fade-out at the ends, tremor", transients);
  return conditions;
}

}  // namespace

TEST_CASE("evaluator/period_is_the_fundamental_for_1_to_20_periods", "[evaluator]") {
  for (const auto& [label, base] : Conditions()) {
    for (int periods = 1; periods <= 20; ++periods) {
      ClipOptions options = base;
      options.periods = periods;
      const Clip clip = MakeClip(options);
      INFO(label << ", " << periods << " periods, " << clip.velocity.size() << " frames");
      const std::optional<PeriodEstimate> found = EstimatePeriod(clip.velocity);
      REQUIRE(found.has_value());
      const double found_s = found->samples / options.fps;
      INFO("found " << found_s << " s, built in " << clip.mean_period_s << " s (mean)");
      // Within 3% of the period; 10% of the mean period when it drifts by +-15%; 8% when the
      // overlap at lag T (under 1.5 periods) is all start-up push and fade-out. Never a multiple.
      const bool short_with_transients = options.start_transient > 0 && periods <= 2;
      const double tolerance = options.drift != 0 ? 0.10 : short_with_transients ? 0.08 : 0.03;
      CHECK(std::abs(found_s / clip.mean_period_s - 1) < tolerance);
      CHECK(found->confidence > 0.3);
      CHECK(found->confidence <= 1.0);
    }
  }
}

TEST_CASE("evaluator/period_prefers_the_first_of_equal_peaks_over_a_multiple", "[evaluator]") {
  // Four clean periods with a little tremor: the peaks at T, 2T and 3T are all near 1, and which
  // is highest is chance. The first is the period; the highest-peak rule found 2T here (3.10 s
  // against 1.55 s for expert A over 6 s).
  int not_highest = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    ClipOptions options;
    options.periods = 4;
    options.tremor = 0.03;
    options.seed = seed;
    const Clip clip = MakeClip(options);
    const std::optional<PeriodEstimate> found = EstimatePeriod(clip.velocity);
    REQUIRE(found.has_value());
    CHECK(found->samples / options.fps == Approx(1.55).margin(0.03));
    CHECK(found->spectral_agrees);
    not_highest += !found->highest_peak;
  }
  // The sub-harmonic rule mattered in some of the 20 clips (else this test proves nothing).
  CHECK(not_highest >= 1);
}

TEST_CASE("evaluator/segments_are_every_complete_period_with_its_own_length", "[evaluator]") {
  for (const auto& [label, base] : Conditions()) {
    for (int periods : {1, 2, 5, 12, 20}) {
      ClipOptions options = base;
      options.periods = periods;
      const Clip clip = MakeClip(options);
      INFO(label << ", " << periods << " periods");
      const std::vector<PeriodSegment> segments =
          SegmentPeriods(clip.velocity, clip.mean_period_s * options.fps);
      // Every complete period between true crossings: those within 0.1 T of an end may be missed
      // (the trigger needs the rise past +0.25 RMS), one more where the start-up push moves the
      // first crossing; never a partial period.
      const std::vector<double> crossings = clip.TrueCrossingTimes();
      int inner = 0;
      for (double t : crossings) {
        inner += t > 0.1 * options.period_s && t < clip.duration_s - 0.1 * options.period_s;
      }
      const int most = static_cast<int>(crossings.size()) - 1,
                least = inner - 1 - (options.start_transient > 0 ? 1 : 0);
      CHECK(static_cast<int>(segments.size()) <= most);
      CHECK(static_cast<int>(segments.size()) >= least);
      for (const PeriodSegment& segment : segments) {
        CHECK(segment.start >= 0);
        CHECK(segment.start + segment.length <= clip.velocity.size() - 1);
        // Where the start-up push (time constant 0.15 T) still moves the crossing, a period's
        // length is not defined: only its bounds are checked.
        if (options.start_transient > 0 && segment.start / options.fps < 0.6 * options.period_s)
          continue;
        const double truth = clip.LocalPeriodFrom(segment.start / options.fps);
        // Each period's own length (drifting +-15%) within 6% of the period: tremor of 5% of the
        // RMS moves each crossing by up to ~2% of T.
        CHECK(segment.length / options.fps == Approx(truth).margin(0.06 * options.period_s));
      }
    }
  }
}

namespace {

// A skier like Synthetic whose slalom phase θ(t) advances at a drifting rate: the local period
// runs linearly from (1 − drift) T to (1 + drift) T over the clip. From `jerk_from_s` on, a 5th
// harmonic of relative amplitude `jerk` is added to every motion. Exact analytic velocities.
struct DriftingSkier {
  SkierMotion motion;
  std::function<double(double)> theta;  // θ(t)
  double duration_s = 0;
};

DriftingSkier MakeDriftingSkier(double period_s, double drift, int frames, double fps, double jerk,
                                double jerk_from_s) {
  DriftingSkier skier;
  skier.duration_s = (frames - 1) / fps;
  const double a = period_s * (1 - drift), b = 2 * period_s * drift / skier.duration_s;
  skier.theta = [=](double t) {
    return drift == 0 ? 2 * M_PI * t / period_s : 2 * M_PI * std::log((a + b * t) / a) / b;
  };
  Trajectory position;
  position.values = Eigen::MatrixXd::Zero(frames, kNumDofs);
  Eigen::MatrixXd velocity = Eigen::MatrixXd::Zero(frames, kNumDofs);
  for (int i = 0; i < frames; ++i) {
    const double t = i / fps, th = skier.theta(t), omega = 2 * M_PI / (a + b * t);
    const double j = t >= jerk_from_s ? jerk : 0.0;
    position.t_s.push_back(t);
    auto set = [&](std::string_view dof, double amplitude, int order, double mean) {
      position.values(i, DofIndexOrDie(dof)) =
          mean + amplitude * (std::sin(order * th) + j * std::sin(5 * th));
      velocity(i, DofIndexOrDie(dof)) =
          amplitude * omega * (order * std::cos(order * th) + 5 * j * std::cos(5 * th));
    };
    set("trunk.ty", 0.45, 1, 0);
    set("trunk.tz", 0.02, 2, 0.8);
    set("trunk.rz", 0.1, 1, 0);
    for (const std::string p : {"r", "l"}) {
      set(p + "_upper_leg.rx", 0.25, 1, 0);
      set(p + "_upper_leg.ry", 0.1, 2, -0.5);
      set(p + "_upper_leg.rz", 0.15, 1, 0);
      set(p + "_lower_leg.ry", 0.15, 2, 0.7);
    }
  }
  skier.motion = MotionFromTrajectory(position.t_s, position.values, "drifting", "drifting.csv");
  skier.motion.velocity = velocity;
  return skier;
}

}  // namespace

TEST_CASE("evaluator/every_complete_period_is_scored_with_its_own_length", "[evaluator]") {
  // 10 s at 30 fps, the period drifting from 1.36 s to 1.84 s (T = 1.6 s, +-15%), smooth for 5 s
  // and then with a 5th harmonic of 0.2.
  const DriftingSkier skier = MakeDriftingSkier(1.6, 0.15, 301, 30, 0.2, 5.0);
  const SkierScores s = ScoreSkier(skier.motion, EvaluationOptions());
  CHECK(s.period_estimated);
  // The mean period: 10 s over the 6.30 cycles θ runs (below), 1.587 s; refined from the
  // autocorrelation's lag to the mean length of the complete periods.
  CHECK(s.period_s == Approx(10.0 / 6.30).margin(0.05));
  REQUIRE(s.period_autocorrelation_s.has_value());
  CHECK(*s.period_autocorrelation_s == Approx(1.6).margin(0.24));  // within 15%
  CHECK(s.period_method.find("refined to the mean of") != std::string::npos);
  REQUIRE(s.period_confidence.has_value());
  CHECK(*s.period_confidence > 0.5);
  CHECK(s.period_segmentation == "zero crossings");
  // θ runs 2π x (ln(1.15 / 0.85) / 0.3) x 10 / 1.6 = 6.30 cycles: 5 or 6 complete periods.
  const double cycles = skier.theta(skier.duration_s) / (2 * M_PI);
  CHECK(cycles == Approx(6.30).margin(0.01));
  CHECK(s.periods_scored >= 5);
  CHECK(s.periods_scored <= 6);
  REQUIRE(static_cast<int>(s.periods.size()) == s.periods_scored);
  double previous_length = 0;
  std::vector<double> clean, jerky;
  for (const PeriodScores& period : s.periods) {
    // Each period's own length: θ advances 2π over it.
    const double advance =
        skier.theta(period.start_s + period.length_s) - skier.theta(period.start_s);
    CHECK(advance == Approx(2 * M_PI).margin(0.02 * 2 * M_PI));
    CHECK(period.length_s > previous_length);  // the speed falls: every period longer
    previous_length = period.length_s;
    REQUIRE(period.mean_smoothness.has_value());
    if (period.start_s + period.length_s < 5.0) clean.push_back(*period.mean_smoothness);
    if (period.start_s >= 5.0) jerky.push_back(*period.mean_smoothness);
  }
  REQUIRE(clean.size() >= 2);
  REQUIRE(jerky.size() >= 2);
  // A pure harmonic over its own period (whole samples): ratio 1 but for the rounding of the
  // length and the drift within the period (the rate and the amplitude change ~5% over it, which
  // leaks). The 5th harmonic of 0.2 (velocity S_5 / S_1 = 1.0, or 0.5 for the order-2 motions)
  // lowers it.
  for (double r : clean) CHECK(r > 0.95);
  for (double r : jerky) CHECK(r < 0.9);
  // The mean and spread over periods are those of the per-period values.
  std::vector<double> all;
  for (const PeriodScores& period : s.periods) all.push_back(*period.mean_smoothness);
  const double mean = std::accumulate(all.begin(), all.end(), 0.0) / all.size();
  CHECK(*s.period_smoothness_mean == Approx(mean).margin(1e-12));
  CHECK(s.period_smoothness_spread > 0.03);
  // Each motion's smoothness is its mean over the periods.
  double trunk_ty = 0;
  for (const PeriodScores& period : s.periods) trunk_ty += *period.smoothness[8];
  CHECK(*s.smoothness[8] == Approx(trunk_ty / s.periods.size()).margin(1e-12));

  // The report: the new keys beside every existing one.
  const nlohmann::ordered_json json = ReportToJson(Evaluate({skier.motion}, EvaluationOptions()));
  const auto& skier_json = json["skiers"][0];
  for (const char* key : {"name", "similarity", "smoothness", "scores", "period_s",
                          "period_confidence", "period_method", "period_segmentation", "periods",
                          "period_smoothness", "smoothness_spread", "criteria"}) {
    INFO(key);
    CHECK(skier_json.contains(key));
  }
  for (const char* key : {"edging", "hip_flexion", "hip_twist", "knee_flexion"})
    CHECK(skier_json["similarity"].contains(key));
  for (const char* key : {"similarity", "smoothness", "combined"})
    CHECK(skier_json["scores"][key].is_number());
  for (const char* key : {"ranking", "expected_order", "agreement", "unranked"})
    CHECK(json.contains(key));
  REQUIRE(skier_json["periods"].size() == s.periods.size());
  CHECK(skier_json["periods"][0]["length_s"].get<double>() ==
        Approx(s.periods[0].length_s).margin(1e-12));
  CHECK(skier_json["periods"][0]["start_s"].is_number());
  CHECK(skier_json["periods"][0]["smoothness"].is_number());
  CHECK(skier_json["periods"][0]["smoothness_by_dof"].size() == 11);
}

TEST_CASE("evaluator/a_drifting_speed_scored_by_one_fixed_period_would_read_as_jerk",
          "[evaluator]") {
  // Why periods have their own lengths: the smooth skier above, tiled by the mean period from
  // frame 0 as before, loses a main-component share to leakage in every drifted period.
  const DriftingSkier skier = MakeDriftingSkier(1.6, 0.15, 301, 30, 0.0, 1e9);
  const SkierScores s = ScoreSkier(skier.motion, EvaluationOptions());
  const Eigen::VectorXd v = skier.motion.velocity.col(DofIndexOrDie("trunk.ty"));
  const double p = s.period_s * 30;
  double worst_fixed = 1;
  for (int k = 0; std::lround(k * p) + std::lround(p) <= v.size(); ++k) {
    worst_fixed =
        std::min(worst_fixed, *MainComponentRatio(v.segment(std::lround(k * p), std::lround(p))));
  }
  double worst_own = 1;
  for (const PeriodScores& period : s.periods)
    worst_own = std::min(worst_own, *period.smoothness[8]);
  CHECK(worst_own > 0.95);   // measured 0.958
  CHECK(worst_fixed < 0.9);  // measured 0.822
}

TEST_CASE("evaluator/non_finite_or_absurd_values_are_refused_naming_file_and_column",
          "[evaluator]") {
  const SkierMotion base = Synthetic("v", 0, 0, 91, false);
  Trajectory positions;
  positions.values = base.position;
  positions.t_s = base.t_s;
  Trajectory velocities = positions;
  velocities.values = base.velocity;
  auto expect_refused = [](const std::function<void()>& read, const std::string& file,
                           const std::string& column, const std::string& fragment) {
    try {
      read();
      FAIL("accepted");
    } catch (const InputError& error) {
      INFO(error.what());
      CHECK(error.file() == file);
      // The trajectory reader may refuse first (with the line too); either names the column.
      CHECK(error.where().find("column " + column) != std::string::npos);
      const std::string what = error.what();
      CHECK((what.find(fragment) != std::string::npos ||
             what.find("magnitude") != std::string::npos));
    }
  };
  // A position of 1e200 (its square is inf) in an evaluated DOF of a trajectory file.
  Trajectory huge = positions;
  huge.values(10, DofIndexOrDie("r_lower_leg.ry")) = 1e200;
  const std::string huge_path = WriteCsv(huge, "skiskill_huge_track.csv");
  expect_refused([&] { MotionFromTrajectoryCsv(huge_path, "x"); }, huge_path, "r_lower_leg.ry",
                 "position 1e+200 at t = 0.333333 s (data row 11)");
  // The same in a velocity file.
  Trajectory huge_velocity = velocities;
  huge_velocity.values(3, DofIndexOrDie("trunk.ty")) = -1e200;
  const std::string huge_velocity_path = WriteCsv(huge_velocity, "skiskill_huge_velocity.csv");
  expect_refused([&] { MotionFromVelocityCsv(huge_velocity_path, "x"); }, huge_velocity_path,
                 "trunk.ty", "velocity -1e+200");
  // Finite positions whose central differences exceed 1e6 m/s.
  Trajectory jump = positions;
  jump.values(40, DofIndexOrDie("trunk.rz")) = 9e5;
  expect_refused([&] { MotionFromTrajectory(jump.t_s, jump.values, "x", "jump.csv"); }, "jump.csv",
                 "trunk.rz", "velocity (by differences of the positions)");
  // A motion built in code with a NaN or an inf: ScoreSkier and Evaluate refuse it too.
  SkierMotion nan = base;
  nan.velocity(5, DofIndexOrDie("l_upper_leg.rz")) = std::numeric_limits<double>::quiet_NaN();
  expect_refused([&] { ScoreSkier(nan, EvaluationOptions()); }, "v.csv", "l_upper_leg.rz",
                 "not finite");
  SkierMotion inf = base;
  inf.name = "w";
  inf.velocity(5, DofIndexOrDie("trunk.rx")) = std::numeric_limits<double>::infinity();
  expect_refused(
      [&] {
        Evaluate({base, inf}, EvaluationOptions());
      },
      "v.csv", "trunk.rx", "not finite");
  // Columns the evaluator does not read (arms, the downhill position) are not its concern.
  Trajectory arms = positions;
  arms.values(10, DofIndexOrDie("r_upper_arm.rx")) = 1e200;
  const SkierMotion accepted = MotionFromTrajectory(arms.t_s, arms.values, "arms", "arms.csv");
  const EvaluationReport report = Evaluate({accepted}, EvaluationOptions());
  for (std::string_view preset : kPresetNames)
    CHECK(std::isfinite(PresetScore(report.skiers[0], preset)));
  CHECK(report.unranked.empty());
}

TEST_CASE("evaluator/central_differences_of_exact_positions_agree_with_analytic_velocity",
          "[evaluator]") {
  // The two routes of `evaluate` on exact data: --velocity with render's analytic velocity.csv,
  // --trajectory with central differences of truth.csv. Central differences damp harmonic k by
  // sin(w)/w, w = 2 pi k / (samples a period): 0.93 for k = 5 at 48 samples, so a jerky skier's
  // ratio rises a little.
  // A smooth skier (a 5th harmonic of 0 or 0.05) agrees within 0.01 in every preset.
  for (double jerk : {0.0, 0.05}) {
    for (int frames : {91, 301}) {
      INFO("jerk " << jerk << ", " << frames << " frames");
      const SkierScores analytic = ScoreSkier(Synthetic("a", jerk, 0.3, frames, false), {});
      const SkierScores differenced = ScoreSkier(Synthetic("a", jerk, 0.3, frames, true), {});
      for (std::string_view preset : {"similarity", "smoothness", "combined"}) {
        INFO(preset);
        CHECK(PresetScore(differenced, preset) ==
              Approx(PresetScore(analytic, preset)).margin(0.01));
      }
    }
  }
  // A jerky one (0.2) does not: differences rate it smoother and its legs more alike, by the
  // measured amounts (similarity +0.021, smoothness +0.016, combined +0.017).
  for (int frames : {91, 301}) {
    INFO(frames << " frames");
    const SkierScores analytic = ScoreSkier(Synthetic("a", 0.2, 0.3, frames, false), {});
    const SkierScores differenced = ScoreSkier(Synthetic("a", 0.2, 0.3, frames, true), {});
    auto gain = [&](std::string_view preset) {
      return PresetScore(differenced, preset) - PresetScore(analytic, preset);
    };
    CHECK(gain("similarity") == Approx(0.021).margin(0.003));
    CHECK(gain("smoothness") == Approx(0.016).margin(0.003));
    CHECK(gain("combined") == Approx(0.017).margin(0.003));
  }
}

TEST_CASE("evaluator/tracked_positions_differenced_rate_higher_than_the_trackers_velocity",
          "[evaluator]") {
  // Expert A of the paper ladder tracked from pixels (`skiskill run`, commit 4bd60e0's tracker):
  // track.csv (RTS-smoothed positions) and velocity.csv (the smoother's velocity state). The
  // reference is the velocity (what `run` scores); central differences of the positions damp the
  // tracking noise near Nyquist by sin(w)/w and rate the skier smoother, by the measured amounts.
  const std::string dir = std::string(SKISKILL_SOURCE_DIR) + "/evaluator/testdata/";
  const SkierScores velocity =
      ScoreSkier(MotionFromVelocityCsv(dir + "expert_a_tracked_velocity.csv", "a"), {});
  const SkierScores trajectory =
      ScoreSkier(MotionFromTrajectoryCsv(dir + "expert_a_tracked_track.csv", "a"), {});
  CHECK(velocity.period_s == Approx(1.55).margin(0.02));
  CHECK(trajectory.period_s == Approx(1.55).margin(0.02));
  CHECK(PresetScore(velocity, "combined") == Approx(0.839).margin(0.002));
  CHECK(PresetScore(trajectory, "combined") - PresetScore(velocity, "combined") ==
        Approx(0.030).margin(0.003));
  CHECK(PresetScore(trajectory, "smoothness") - PresetScore(velocity, "smoothness") ==
        Approx(0.041).margin(0.003));
  CHECK(PresetScore(trajectory, "similarity") - PresetScore(velocity, "similarity") ==
        Approx(0.002).margin(0.002));
}
