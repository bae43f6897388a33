#include "evaluator/evaluator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/body_geometry.h"
#include "common/error.h"
#include "common/trajectory.h"
#include "evaluator/signal.h"

namespace skiskill {
namespace {

// Scales of the criteria that are ratios to a reference (see evaluator/README.md).
constexpr double kCentringScale_m = 0.10;

int Dof(std::string_view name) { return DofIndexOrDie(name); }

void CheckUniform(const std::vector<double>& t, const std::string& path) {
  if (t.size() < 2) return;
  std::vector<double> dt(t.size() - 1);
  for (size_t i = 0; i + 1 < t.size(); ++i) dt[i] = t[i + 1] - t[i];
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (size_t i = 0; i < dt.size(); ++i) {
    if (std::abs(dt[i] - median) > 0.01 * median) {
      throw InputError(path, "line " + std::to_string(i + 3),
                       "t is not uniformly sampled (step " + std::to_string(dt[i]) + " s against " +
                           std::to_string(median) +
                           " s): resample the series to a constant frame rate first");
    }
  }
}

// A sole in the pelvis frame, by the forward kinematics of the default skier's leg (kDefaultLegs),
// for the stance and centring criteria.
Eigen::Vector3d SoleInPelvis(const Eigen::RowVectorXd& q, bool right) {
  const std::string side = right ? "r" : "l";
  const LegDimensions& legs = kDefaultLegs;
  const Eigen::Matrix3d hip =
      RotationZyx(q[Dof(side + "_upper_leg.rz")], q[Dof(side + "_upper_leg.ry")],
                  q[Dof(side + "_upper_leg.rx")]);
  const Eigen::Matrix3d knee = RotationZyx(0, q[Dof(side + "_lower_leg.ry")], 0);
  return Eigen::Vector3d(0, right ? -legs.hip_half_width_m : legs.hip_half_width_m, 0) +
         hip * Eigen::Vector3d(0, 0, -legs.thigh_m) +
         hip * knee * Eigen::Vector3d(0, 0, -legs.shank_m);
}

// The first value of a DOF the evaluator reads that is not finite or beyond kMaxAbsMotionValue:
// an InputError naming the column, the row and the time.
void CheckReadValues(const Eigen::MatrixXd& values, const std::vector<double>& t_s,
                     const std::string& source, const char* what, const char* unit) {
  std::vector<std::string_view> read(kSmoothnessMotions.begin(), kSmoothnessMotions.end());
  read.push_back("trunk.rx");
  read.push_back("trunk.ry");
  for (std::string_view dof : read) {
    const int column = Dof(dof);
    for (Eigen::Index i = 0; i < values.rows(); ++i) {
      const double v = values(i, column);
      if (std::isfinite(v) && std::abs(v) <= kMaxAbsMotionValue) continue;
      std::ostringstream message;
      message << what << " " << v << " at t = " << t_s[i] << " s (data row " << i + 1 << ") is "
              << (std::isfinite(v) ? "beyond" : "not finite, nor within") << " +-"
              << kMaxAbsMotionValue << " " << unit
              << ": not a skier's motion (its square overflows the scores), refused";
      throw InputError(source, "column " + std::string(dof), message.str());
    }
  }
}

double Rms(const Eigen::VectorXd& x) {
  return x.size() ? std::sqrt(x.squaredNorm() / x.size()) : 0.0;
}

std::optional<double> Mean(const std::vector<std::optional<double>>& values) {
  double sum = 0;
  int count = 0;
  for (const auto& v : values) {
    if (v) {
      sum += *v;
      ++count;
    }
  }
  return count ? std::optional<double>(sum / count) : std::nullopt;
}

std::optional<double> Finite(const std::optional<double>& value) {
  return value && std::isfinite(*value) ? value : std::nullopt;
}

nlohmann::ordered_json Nullable(const std::optional<double>& value) {
  return value && std::isfinite(*value) ? nlohmann::ordered_json(*value)
                                        : nlohmann::ordered_json(nullptr);
}

// A share as a percentage, "95%".
std::string Percent(double share) {
  std::ostringstream out;
  out << share * 100 << "%";
  return out.str();
}

// A frame rate as people write it: "15", "29.97".
std::string FpsText(double fps) {
  std::ostringstream out;
  out << std::setprecision(4) << fps;
  return out.str();
}

// The de-biased scores and intervals of kIntervalPresets from the motion's noise draws (evaluator/
// README.md); nullopt when it has too few.
std::optional<ScoreUncertainty> UncertaintyOf(const SkierMotion& motion,
                                              const std::vector<FramePeriod>& periods,
                                              const SkierScores& paper,
                                              const EvaluationOptions& options) {
  const std::optional<DebiasedComponents> components =
      DebiasComponents(motion.velocity, motion.velocity_noise_draws, periods,
                       options.harmonic_threshold, options.uncertainty, motion.velocity_gain);
  if (!components) return std::nullopt;
  auto total = [](const ComponentScores& c, std::string_view preset) {
    SkierScores scores;
    scores.similarity = c.similarity;
    scores.smoothness = c.smoothness;
    return TotalScore(scores, PresetWeights(preset));
  };
  ScoreUncertainty u;
  u.draws = static_cast<int>(components->errors.size());
  u.velocity_gain_undone = !motion.velocity_gain.empty();
  u.periods_pooled = options.uncertainty.PoolsPeriods(static_cast<int>(periods.size()));
  u.debiased = components->observed;
  for (size_t p = 0; p < kIntervalPresets.size(); ++p) {
    std::vector<double> errors;
    for (const ComponentScores& error : components->errors)
      errors.push_back(total(error, kIntervalPresets[p]));
    // At most 1 like the paper's score: a weighted mean of values at most 1 can round above it.
    u.debiased_score[p] = std::min(total(components->observed, kIntervalPresets[p]), 1.0);
    u.noise_only_interval[p] =
        BasicInterval(u.debiased_score[p], errors, options.uncertainty.level);
    u.model_error_sd[p] = ModelErrorSd(
        options.uncertainty.model_error_sd[p], options.uncertainty.model_error_per_correction[p],
        PresetScore(paper, kIntervalPresets[p]), u.debiased_score[p]);
    u.interval[p] =
        WithModelError(u.noise_only_interval[p], u.model_error_sd[p], options.uncertainty.level);
    // Each of the three presets is at most 1 (a correlation, a ratio, their weighted mean).
    for (ScoreInterval* interval : {&u.interval[p], &u.noise_only_interval[p]})
      interval->upper = std::min(interval->upper, 1.0);
    u.reflected_draws[p] = ReflectedDraws(u.debiased_score[p], errors);
  }
  return u;
}

}  // namespace

void CheckMotionValues(const SkierMotion& motion) {
  const Eigen::Index n = static_cast<Eigen::Index>(motion.t_s.size());
  if (motion.velocity.rows() != n || motion.velocity.cols() != kNumDofs ||
      (motion.position.size() > 0 &&
       (motion.position.rows() != n || motion.position.cols() != kNumDofs))) {
    throw InputError(motion.source, "",
                     "the motion's velocities (and positions) need one row per time and " +
                         std::to_string(kNumDofs) + " columns");
  }
  if (motion.position.size() > 0) {
    CheckReadValues(motion.position, motion.t_s, motion.source, "position", "m or rad");
    CheckReadValues(motion.velocity, motion.t_s, motion.source,
                    "velocity (by differences of the positions)", "m/s or rad/s");
  } else {
    CheckReadValues(motion.velocity, motion.t_s, motion.source, "velocity", "m/s or rad/s");
  }
}

double SkierMotion::fps() const {
  return t_s.size() >= 2 ? (t_s.size() - 1) / (t_s.back() - t_s.front()) : 0.0;
}

SkierMotion MotionFromVelocityCsv(const std::string& path, const std::string& name) {
  const Trajectory velocity = ReadTrajectoryCsv(path);
  return MotionFromVelocity(velocity.t_s, velocity.values, name, path);
}

SkierMotion MotionFromVelocity(const std::vector<double>& t_s, const Eigen::MatrixXd& velocity,
                               const std::string& name, const std::string& source) {
  CheckUniform(t_s, source);
  SkierMotion motion;
  motion.name = name;
  motion.source = source;
  motion.t_s = t_s;
  motion.velocity = velocity;
  CheckMotionValues(motion);
  return motion;
}

SkierMotion MotionFromTrajectory(const std::vector<double>& t_s, const Eigen::MatrixXd& position,
                                 const std::string& name, const std::string& source) {
  CheckUniform(t_s, source);
  const int n = static_cast<int>(t_s.size());
  if (n < 3) throw InputError(source, "", "at least 3 rows are needed to differentiate positions");
  const double dt = (t_s.back() - t_s.front()) / (n - 1);
  SkierMotion motion;
  motion.name = name;
  motion.source = source;
  motion.t_s = t_s;
  motion.position = position;
  if (position.rows() != n || position.cols() != kNumDofs) {
    throw InputError(
        source, "", "positions need one row per time and " + std::to_string(kNumDofs) + " columns");
  }
  // Positions first: a huge position is named as such, not as the velocity it gives.
  CheckReadValues(position, t_s, source, "position", "m or rad");
  motion.velocity.resize(n, position.cols());
  for (int i = 1; i + 1 < n; ++i)
    motion.velocity.row(i) = (position.row(i + 1) - position.row(i - 1)) / (2 * dt);
  motion.velocity.row(0) =
      (-3 * position.row(0) + 4 * position.row(1) - position.row(2)) / (2 * dt);
  motion.velocity.row(n - 1) =
      (3 * position.row(n - 1) - 4 * position.row(n - 2) + position.row(n - 3)) / (2 * dt);
  CheckMotionValues(motion);
  return motion;
}

SkierMotion MotionFromTrajectoryCsv(const std::string& path, const std::string& name) {
  const Trajectory trajectory = ReadTrajectoryCsv(path, 3);
  return MotionFromTrajectory(trajectory.t_s, trajectory.values, name, path);
}

bool EvaluationOptions::Check(std::string* why) const {
  // NaN and infinity too: NaN would silently mean "found in the data", and a period beyond a day
  // of frames would overflow the count of frames it spans.
  if (!(period_s >= 0 && period_s <= 86400))
    return *why = "period_s must be in [0, 86400] s (0: found in the data)", false;
  if (harmonic_threshold < 1) return *why = "harmonic_threshold must be >= 1", false;
  if (resampled_max_order < harmonic_threshold)
    return *why = "resampled_max_order must be >= harmonic_threshold", false;
  if (resampled_samples < 2 * resampled_max_order + 1)
    return *why = "resampled_samples must exceed 2 x resampled_max_order", false;
  if (!uncertainty.Check(why)) return false;
  if (sparc_cutoff_hz <= 0 || sparc_amplitude_threshold <= 0 || sparc_amplitude_threshold >= 1 ||
      sparc_padding < 0) {
    return *why = "SPARC needs cutoff > 0, 0 < threshold < 1, padding >= 0", false;
  }
  return true;
}

Weights PresetWeights(std::string_view preset) {
  Weights w;
  if (preset == "similarity") {
    w.alpha.fill(1.0 / 4);
  } else if (preset == "smoothness") {
    w.beta.fill(1.0 / 11);
  } else if (preset == "combined") {
    w.alpha.fill(1.0 / 15);
    w.beta.fill(1.0 / 15);
  } else {
    throw InputError(
        "", "preset",
        "'" + std::string(preset) + "' has no eq. 12 weights (similarity, smoothness, combined)");
  }
  return w;
}

double TotalScore(const SkierScores& s, const Weights& w) {
  double total = 0;
  for (int i = 0; i < 4; ++i) total += w.alpha[i] * s.similarity[i].value_or(0.0);
  for (int i = 0; i < 11; ++i) total += w.beta[i] * s.smoothness[i].value_or(0.0);
  return total;
}

double ObserverScore(const SkierScores& s, std::string_view preset) {
  int count = 0;
  if (preset == "beginner_observer") count = 1;
  if (preset == "intermediate_observer") count = 3;
  if (preset == "expert_observer") count = kNumCriteria;
  if (count == 0)
    throw InputError("", "preset", "unknown observer preset '" + std::string(preset) + "'");
  return Mean(std::vector<std::optional<double>>(s.criteria.begin(), s.criteria.begin() + count))
      .value_or(0.0);
}

double PresetScore(const SkierScores& s, std::string_view preset) {
  if (preset.ends_with("_observer")) return ObserverScore(s, preset);
  if (preset == "smoothness_resampled") {
    return Mean(std::vector<std::optional<double>>(s.smoothness_resampled.begin(),
                                                   s.smoothness_resampled.end()))
        .value_or(0.0);
  }
  return TotalScore(s, PresetWeights(preset));
}

SkierScores ScoreSkier(const SkierMotion& motion, const EvaluationOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw InputError("", "evaluation options", why);
  SkierScores s;
  s.name = motion.name;
  s.fps = motion.fps();
  s.weak_track = motion.weak_track;
  s.tracker_not_as_calibrated = motion.tracker_not_as_calibrated;
  s.frames_not_as_calibrated = motion.frames_not_as_calibrated;
  const int n = static_cast<int>(motion.t_s.size());
  const double fps = s.fps;
  if (n < 4 || fps <= 0)
    throw InputError(motion.source, "", "too few frames to score (" + std::to_string(n) + ")");
  auto velocity = [&](std::string_view dof) {
    return Eigen::VectorXd(motion.velocity.col(Dof(dof)));
  };

  CheckMotionValues(motion);
  const Eigen::VectorXd lateral = velocity("trunk.ty");

  // The slalom period: given, or the autocorrelation of the trunk's lateral velocity.
  double period_samples = 0;
  if (options.period_s > 0) {
    period_samples = options.period_s * fps;
    s.period_method = "given";
  } else {
    const std::optional<PeriodEstimate> estimated = EstimatePeriod(lateral);
    if (!estimated) {
      throw InputError(
          motion.source, "column trunk.ty",
          "no slalom period found in the lateral velocity (the sequence may hold less than one "
          "period, or no lateral motion): give the period explicitly");
    }
    period_samples = estimated->samples;
    s.period_estimated = true;
    s.period_confidence = estimated->confidence;
    s.period_autocorrelation_s = estimated->samples / fps;
    s.period_method = estimated->highest_peak ? "autocorrelation: highest peak"
                                              : "autocorrelation: first near-highest peak";
    if (estimated->spectral_samples > 0) {
      s.period_spectral_s = estimated->spectral_samples / fps;
      if (estimated->spectral_agrees) s.period_method += ", periodogram agrees";
    }
  }
  s.period_s = period_samples / fps;
  const int period_n = static_cast<int>(std::lround(period_samples));
  if (period_n > n) {
    std::ostringstream message;
    message << "the sequence holds " << n << " frames, less than one slalom period ("
            << period_samples << " frames = " << s.period_s
            << " s): smoothness needs a whole period";
    throw InputError(motion.source, "", message.str());
  }
  if (period_n < 2 * options.harmonic_threshold + 1) {
    throw InputError(motion.source, "",
                     "a slalom period of " + std::to_string(period_n) +
                         " frames is too short to resolve " +
                         std::to_string(options.harmonic_threshold) + " harmonics");
  }
  // The complete periods: between upward zero crossings of the lateral velocity (their lengths
  // follow a drifting speed), or, when none is found, exactly P frames each from frame 0.
  std::vector<PeriodSegment> segments = SegmentPeriods(lateral, period_samples);
  s.period_segmentation = "zero crossings";
  if (segments.empty()) {
    s.period_segmentation = "uniform";
    for (int k = 0; std::lround(k * period_samples) + period_n <= n; ++k)
      segments.push_back({k * period_samples, period_samples});
  }
  // The paper's ratio takes whole samples: period k starts at frame round(start) and holds
  // round(length) frames; the resampled variant takes the exact start and length.
  std::vector<int> starts, lengths;
  for (const PeriodSegment& segment : segments) {
    const int start = static_cast<int>(std::lround(segment.start));
    const int length = std::min(static_cast<int>(std::lround(segment.length)), n - start);
    starts.push_back(start);
    lengths.push_back(length);
    PeriodScores period;
    period.start_s = segment.start / fps;
    period.length_s = segment.length / fps;
    s.periods.push_back(period);
  }
  s.periods_scored = static_cast<int>(segments.size());
  // An estimated period is refined to the mean length of the complete periods, when there are
  // two or more: the mean period of a drifting speed, which one autocorrelation lag can only
  // approximate.
  if (s.period_estimated && segments.size() >= 2 && s.period_segmentation == "zero crossings") {
    double total = 0;
    for (const PeriodSegment& segment : segments) total += segment.length;
    period_samples = total / segments.size();
    s.period_s = period_samples / fps;
    s.period_method +=
        ", refined to the mean of " + std::to_string(segments.size()) + " zero-crossing periods";
  }

  // Leg similarity (eq. 7) and its lag-aware variant.
  const int max_lag = std::max(1, static_cast<int>(std::floor(period_samples / 4)));
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd right = velocity(kLegPairs[i].right), left = velocity(kLegPairs[i].left);
    s.similarity[i] = PearsonCorrelation(right, left);
    if (!s.similarity[i]) {
      s.warnings.push_back("similarity." + std::string(kLegPairs[i].motion) +
                           ": a leg's velocity is constant, the correlation is undefined (null; "
                           "counts 0 in totals)");
    }
    if (const auto lagged = MaxCrossCorrelation(right, left, max_lag)) {
      s.lagged_similarity[i] = {lagged->correlation, lagged->lag_samples / fps};
    }
  }

  for (int m = 0; m < 11; ++m) {
    const Eigen::VectorXd v = velocity(kSmoothnessMotions[m]);
    std::vector<double> ratios, resampled;
    for (size_t k = 0; k < segments.size(); ++k) {
      if (auto r = Finite(
              MainComponentRatio(v.segment(starts[k], lengths[k]), options.harmonic_threshold))) {
        ratios.push_back(*r);
        s.periods[k].smoothness[m] = r;
      }
      if (auto r = Finite(ResampledMainComponentRatio(
              v, segments[k].start, segments[k].length, options.resampled_samples,
              options.resampled_max_order, options.harmonic_threshold))) {
        resampled.push_back(*r);
      }
    }
    if (!ratios.empty()) {
      const Eigen::Map<const Eigen::VectorXd> r(ratios.data(),
                                                static_cast<Eigen::Index>(ratios.size()));
      s.smoothness[m] = r.mean();
      s.smoothness_spread[m] = std::sqrt((r.array() - r.mean()).square().sum() / r.size());
    } else {
      s.warnings.push_back(
          "smoothness." + std::string(kSmoothnessMotions[m]) +
          ": no motion within the period, the ratio is undefined (null; counts 0 in totals)");
    }
    if (!resampled.empty()) {
      s.smoothness_resampled[m] =
          Eigen::Map<const Eigen::VectorXd>(resampled.data(), resampled.size()).mean();
    }
    s.sparc[m] = Sparc(v, fps, options.sparc_cutoff_hz, options.sparc_amplitude_threshold,
                       options.sparc_padding);
    s.ldlj[m] = LogDimensionlessJerk(v, fps);
  }
  {
    std::vector<double> means;
    for (PeriodScores& period : s.periods) {
      period.mean_smoothness = Mean(
          std::vector<std::optional<double>>(period.smoothness.begin(), period.smoothness.end()));
      if (period.mean_smoothness) means.push_back(*period.mean_smoothness);
    }
    if (!means.empty()) {
      const Eigen::Map<const Eigen::VectorXd> r(means.data(),
                                                static_cast<Eigen::Index>(means.size()));
      s.period_smoothness_mean = r.mean();
      s.period_smoothness_spread = std::sqrt((r.array() - r.mean()).square().sum() / r.size());
    }
  }

  // The criteria of Table 2.
  s.criteria[0] =
      Mean(std::vector<std::optional<double>>(s.similarity.begin(), s.similarity.end()));
  {
    Eigen::VectorXd trunk(3 * n), legs(8 * n);
    int k = 0;
    for (const char* dof : {"trunk.rx", "trunk.ry", "trunk.rz"})
      trunk.segment(n * k++, n) = velocity(dof);
    k = 0;
    for (const LegPair& pair : kLegPairs) {
      legs.segment(n * k++, n) = velocity(pair.right);
      legs.segment(n * k++, n) = velocity(pair.left);
    }
    const double r_trunk = Rms(trunk), r_legs = Rms(legs);
    if (r_trunk + r_legs > 0) s.criteria[1] = 1 - r_trunk / (r_trunk + r_legs);
  }
  if (motion.position.rows() == n) {
    Eigen::VectorXd distance(n), offset(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::RowVectorXd q = motion.position.row(i);
      const Eigen::Vector3d right = SoleInPelvis(q, true), left = SoleInPelvis(q, false);
      distance[i] = (right - left).norm();
      const Eigen::Matrix3d world_r_pelvis =
          RotationZyx(q[Dof("trunk.rz")], q[Dof("trunk.ry")], q[Dof("trunk.rx")]);
      offset[i] =
          -(world_r_pelvis * (0.5 * (right + left))).y();  // pelvis minus feet midpoint, lateral
    }
    s.criteria[2] = 1 / (1 + Rms(offset) / kCentringScale_m);
    const double mean_distance = distance.mean();
    if (mean_distance > 0) {
      const double spread = std::sqrt((distance.array() - mean_distance).square().mean());
      s.criteria[3] = std::clamp(1 - spread / mean_distance, 0.0, 1.0);
    }
  } else {
    s.warnings.push_back(
        "criteria body_axis_centred and stance_constant need positions (a trajectory), not "
        "velocities only");
  }
  {
    // Share of the lateral velocity's energy (k >= 1) in the turn frequency, per period.
    std::vector<std::optional<double>> shares;
    for (size_t k = 0; k < starts.size(); ++k) {
      const int length = lengths[k];
      if (length < 2) continue;
      const Eigen::VectorXd spectrum =
          HalfAmplitudeSpectrum(lateral.segment(starts[k], length), length / 2);
      const double energy = spectrum.tail(length / 2).squaredNorm();
      if (energy > 0) shares.push_back(spectrum[1] * spectrum[1] / energy);
    }
    s.criteria[4] = Mean(shares);
  }
  s.criteria[5] =
      Mean(std::vector<std::optional<double>>(s.smoothness.begin(), s.smoothness.end()));
  {
    // Left turn against the mirrored right turn: the first half of each period against the
    // second, with y mirrored (right and left legs swap; rx, rz, ty change sign), per motion
    // standardised, all motions stacked.
    std::vector<double> first, mirrored;
    for (int m = 0; m < 11; ++m) {
      const std::string_view dof = kSmoothnessMotions[m];
      std::string partner(dof);
      if (dof.starts_with("r_"))
        partner[0] = 'l';
      else if (dof.starts_with("l_"))
        partner[0] = 'r';
      const bool flips = dof.ends_with(".rx") || dof.ends_with(".rz") || dof == "trunk.ty";
      const Eigen::VectorXd a = velocity(dof), b = velocity(partner);
      const double scale = std::max(Rms(a), 1e-12);
      for (size_t k = 0; k < starts.size(); ++k) {
        const int start = starts[k], half = lengths[k] / 2;
        for (int j = 0; j < half; ++j) {
          first.push_back(a[start + j] / scale);
          mirrored.push_back((flips ? -1 : 1) * b[start + half + j] / scale);
        }
      }
    }
    if (!first.empty()) {
      s.criteria[6] =
          PearsonCorrelation(Eigen::Map<Eigen::VectorXd>(first.data(), first.size()),
                             Eigen::Map<Eigen::VectorXd>(mirrored.data(), mirrored.size()));
    }
  }
  // Non-finite values never reach a score: null, with a warning (a guard; checked inputs give
  // finite values).
  auto sanitize = [&](std::optional<double>& value, const std::string& what) {
    if (value && !std::isfinite(*value)) {
      value.reset();
      s.warnings.push_back(what + ": not finite, reported null (counts 0 in totals)");
    }
  };
  for (int i = 0; i < 4; ++i) {
    const std::string motion_name(kLegPairs[i].motion);
    sanitize(s.similarity[i], "similarity." + motion_name);
    sanitize(s.lagged_similarity[i].correlation, "lagged_similarity." + motion_name);
    if (!std::isfinite(s.lagged_similarity[i].lag_s)) s.lagged_similarity[i] = {};
  }
  for (int m = 0; m < 11; ++m) {
    const std::string dof(kSmoothnessMotions[m]);
    sanitize(s.smoothness[m], "smoothness." + dof);
    if (!std::isfinite(s.smoothness_spread[m])) s.smoothness_spread[m] = 0;
    sanitize(s.smoothness_resampled[m], "smoothness_resampled." + dof);
    sanitize(s.sparc[m], "sparc." + dof);
    sanitize(s.ldlj[m], "ldlj." + dof);
  }
  for (int c = 0; c < kNumCriteria; ++c)
    sanitize(s.criteria[c], "criterion." + std::string(kCriterionNames[c]));
  if (!motion.velocity_noise_draws.empty()) {
    std::vector<FramePeriod> periods;
    for (size_t k = 0; k < starts.size(); ++k) periods.push_back({starts[k], lengths[k]});
    s.uncertainty = UncertaintyOf(motion, periods, s, options);
    if (s.uncertainty && motion.weak_track) {
      s.warnings.push_back(
          "the track has weak frames: its intervals and the order probabilities it enters were "
          "not calibrated on such tracks, whose error can be far larger than the noise draws and "
          "the model error allow for (measured_coverage null; rests_on_weak_track)");
    }
    if (s.uncertainty && !motion.tracker_not_as_calibrated.empty()) {
      s.warnings.push_back(
          "tracked with options other than those its intervals' coverage was "
          "measured with (" +
          motion.tracker_not_as_calibrated + "): measured_coverage null");
    }
    if (s.uncertainty && !motion.frames_not_as_calibrated.empty()) {
      s.warnings.push_back(
          "its frames are not like those its intervals' coverage was measured "
          "on (" +
          motion.frames_not_as_calibrated + "): measured_coverage null");
    }
    if (!s.uncertainty) {
      s.warnings.push_back("too few noise draws (" +
                           std::to_string(motion.velocity_noise_draws.size()) + ", at least " +
                           std::to_string(options.uncertainty.min_draws) +
                           ") or none of the velocity's shape, or a velocity gain of the wrong "
                           "shape: no de-biased scores or intervals");
    }
  }
  return s;
}

EvaluationReport Evaluate(const std::vector<SkierMotion>& motions, const EvaluationOptions& options,
                          const std::vector<std::string>& expected_order,
                          const std::optional<Weights>& custom_weights) {
  EvaluationReport report;
  std::vector<std::string> names;
  for (const SkierMotion& motion : motions) {
    if (std::find(names.begin(), names.end(), motion.name) != names.end()) {
      throw InputError(motion.source, "name", "two skiers are named '" + motion.name + "'");
    }
    names.push_back(motion.name);
    report.skiers.push_back(ScoreSkier(motion, options));
  }
  if (!expected_order.empty()) {
    std::vector<std::string> a = expected_order, b = names;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b)
      throw InputError("", "expected_order", "must name exactly the skiers evaluated, once each");
    report.expected_order = expected_order;
  }
  report.custom_weights = custom_weights;
  report.interval_level = options.uncertainty.level;
  report.interval_model_error_sd = options.uncertainty.model_error_sd;
  report.interval_model_error_per_correction = options.uncertainty.model_error_per_correction;
  if (options.uncertainty.MeasuredSettings())
    report.interval_measured_coverage = options.uncertainty.measured_coverage;
  std::vector<std::string> presets(kPresetNames.begin(), kPresetNames.end());
  if (custom_weights) presets.push_back("custom");
  for (const std::string& preset : presets) {
    std::vector<double> scores;
    for (const SkierScores& s : report.skiers) {
      scores.push_back(preset == "custom" ? TotalScore(s, *custom_weights)
                                          : PresetScore(s, preset));
    }
    report.rankings.emplace_back(preset, RankByScore(names, scores));
    const std::vector<std::string> unrankable = UnrankableNames(names, scores);
    if (!unrankable.empty()) {
      report.unranked.emplace_back(preset, unrankable);
      for (const std::string& name : unrankable) {
        const auto it = std::find(names.begin(), names.end(), name);
        report.skiers[it - names.begin()].warnings.push_back("score." + preset +
                                                             " is not finite: ranked last");
      }
    }
    if (!report.expected_order.empty()) {
      if (const auto agreement =
              CompareRankings(report.rankings.back().second, report.expected_order)) {
        report.agreement.emplace_back(preset, *agreement);
      }
    }
  }
  const bool all_uncertain =
      !report.skiers.empty() && std::all_of(report.skiers.begin(), report.skiers.end(),
                                            [](const SkierScores& s) { return s.uncertainty; });
  for (size_t p = 0; p < kIntervalPresets.size() && all_uncertain; ++p) {
    const std::vector<std::string>& ranking = *FindRanking(report, kIntervalPresets[p]);
    auto skier_of = [&](const std::string& name) -> const SkierScores& {
      return report.skiers[std::find(names.begin(), names.end(), name) - names.begin()];
    };
    std::vector<EvaluationReport::NeighbourOrder> orders;
    for (size_t i = 0; i + 1 < ranking.size(); ++i) {
      // The noise draws and each skier's model error (the interval's), so that an order the
      // intervals cannot tell apart is not stated as certain.
      const SkierScores& better_skier = skier_of(ranking[i]);
      const SkierScores& worse_skier = skier_of(ranking[i + 1]);
      const ScoreUncertainty& better = *better_skier.uncertainty;
      const ScoreUncertainty& worse = *worse_skier.uncertainty;
      const bool weak = better_skier.weak_track || worse_skier.weak_track;
      if (const auto probability =
              OrderProbability(better.reflected_draws[p], worse.reflected_draws[p],
                               better.model_error_sd[p], worse.model_error_sd[p]))
        orders.push_back({ranking[i], ranking[i + 1], *probability, weak});
    }
    report.order_probability.emplace_back(std::string(kIntervalPresets[p]), orders);
  }
  if (report.expected_order.size() >= 2) {
    Eigen::MatrixXd features(report.expected_order.size(), kNumCriteria);
    for (size_t i = 0; i < report.expected_order.size(); ++i) {
      const auto it = std::find(names.begin(), names.end(), report.expected_order[i]);
      const SkierScores& s = report.skiers[it - names.begin()];
      for (int c = 0; c < kNumCriteria; ++c) features(i, c) = s.criteria[c].value_or(0.0);
    }
    report.fitted = FitWeights(features);
  }
  return report;
}

const std::vector<std::string>* FindRanking(const EvaluationReport& report,
                                            std::string_view preset) {
  for (const auto& [name, ranking] : report.rankings) {
    if (name == preset) return &ranking;
  }
  return nullptr;
}

nlohmann::ordered_json ReportToJson(const EvaluationReport& report) {
  using Json = nlohmann::ordered_json;
  Json skiers = Json::array();
  for (const SkierScores& s : report.skiers) {
    Json skier;
    skier["name"] = s.name;
    Json similarity, lagged, smoothness, spread, resampled, sparc, ldlj, criteria;
    for (int i = 0; i < 4; ++i) {
      const std::string motion(kLegPairs[i].motion);
      similarity[motion] = Nullable(s.similarity[i]);
      lagged[motion] = {{"correlation", Nullable(s.lagged_similarity[i].correlation)},
                        {"lag_s", s.lagged_similarity[i].lag_s}};
    }
    for (int m = 0; m < 11; ++m) {
      const std::string dof(kSmoothnessMotions[m]);
      smoothness[dof] = Nullable(s.smoothness[m]);
      spread[dof] = s.smoothness_spread[m];
      resampled[dof] = Nullable(s.smoothness_resampled[m]);
      sparc[dof] = Nullable(s.sparc[m]);
      ldlj[dof] = Nullable(s.ldlj[m]);
    }
    for (int c = 0; c < kNumCriteria; ++c)
      criteria[std::string(kCriterionNames[c])] = Nullable(s.criteria[c]);
    skier["similarity"] = similarity;
    skier["smoothness"] = smoothness;
    Json scores;
    for (std::string_view preset : kPresetNames)
      scores[std::string(preset)] = Nullable(PresetScore(s, preset));
    if (report.custom_weights) scores["custom"] = Nullable(TotalScore(s, *report.custom_weights));
    skier["scores"] = scores;
    skier["period_s"] = s.period_s;
    skier["period_estimated"] = s.period_estimated;
    skier["period_confidence"] = Nullable(s.period_confidence);
    skier["period_method"] = s.period_method;
    skier["period_autocorrelation_s"] = Nullable(s.period_autocorrelation_s);
    skier["period_spectral_s"] = Nullable(s.period_spectral_s);
    skier["period_segmentation"] = s.period_segmentation;
    skier["periods_scored"] = s.periods_scored;
    skier["smoothness_spread"] = spread;
    skier["period_smoothness"] = {{"mean", Nullable(s.period_smoothness_mean)},
                                  {"spread", s.period_smoothness_spread}};
    Json periods = Json::array();
    for (const PeriodScores& period : s.periods) {
      Json by_dof;
      for (int m = 0; m < 11; ++m)
        by_dof[std::string(kSmoothnessMotions[m])] = Nullable(period.smoothness[m]);
      periods.push_back({{"start_s", period.start_s},
                         {"length_s", period.length_s},
                         {"smoothness", Nullable(period.mean_smoothness)},
                         {"smoothness_by_dof", by_dof}});
    }
    skier["periods"] = periods;
    skier["robust"] = {{"lagged_similarity", lagged},
                       {"smoothness_resampled", resampled},
                       {"sparc", sparc},
                       {"ldlj", ldlj}};
    skier["criteria"] = criteria;
    if (s.uncertainty) {
      const ScoreUncertainty& u = *s.uncertainty;
      Json debiased_similarity, debiased_smoothness, debiased_scores, intervals, model_error;
      // The coverage measured at the frame rate nearest this clip's, when one is near enough.
      const MeasuredCoverage* measured =
          MeasuredCoverageAt(report.interval_measured_coverage, s.fps, u.periods_pooled);
      std::string measured_on;
      const bool as_calibrated =
          s.tracker_not_as_calibrated.empty() && s.frames_not_as_calibrated.empty();
      if (s.weak_track) {
        measured_on = "not measured on tracks with weak frames (measured_coverage null)";
      } else if (!s.tracker_not_as_calibrated.empty()) {
        measured_on = "not measured with these tracker options (" + s.tracker_not_as_calibrated +
                      "; measured_coverage null)";
      } else if (!s.frames_not_as_calibrated.empty()) {
        measured_on = "not measured on frames like these (" + s.frames_not_as_calibrated +
                      "; measured_coverage null)";
      } else if (report.interval_measured_coverage.empty()) {
        measured_on = "not measured at these settings (measured_coverage null)";
      } else if (!u.velocity_gain_undone) {
        measured_on = "not measured without the velocity's smoother gain (measured_coverage null)";
      } else if (!measured) {
        measured_on = "not measured at " + FpsText(s.fps) + " fps, nor within a factor of " +
                      FpsText(kMeasuredCoverageFpsFactor) + " of it" +
                      (u.periods_pooled ? ", on clips whose periods are pooled" : "") +
                      " (measured_coverage null)";
      } else {
        measured_on =
            "share of " + std::to_string(measured->skier_runs) +
            " held-out noise-free synthetic skier-runs at " + FpsText(measured->fps) +
            " fps, the measured frame rate nearest this clip's" +
            (u.periods_pooled ? ", of clips whose periods were pooled" : "") +
            ", whose truth's score the interval covered, at these settings "
            "(results/score_intervals), on noise-free frames; under JPEG 75, shading or a "
            "skier at 0.75 scale, intervals of tracks without weak frames held the truth 8 or "
            "9 times in 12 (results/sensitivity/realism): read it as an upper bound on a real "
            "clip";
      }
      for (int i = 0; i < 4; ++i)
        debiased_similarity[std::string(kLegPairs[i].motion)] = Nullable(u.debiased.similarity[i]);
      for (int m = 0; m < 11; ++m) {
        debiased_smoothness[std::string(kSmoothnessMotions[m])] =
            Nullable(u.debiased.smoothness[m]);
      }
      for (size_t p = 0; p < kIntervalPresets.size(); ++p) {
        const std::string preset(kIntervalPresets[p]);
        debiased_scores[preset] = Nullable(u.debiased_score[p]);
        auto coverage = [p, &s, &u, measured,
                         as_calibrated](const std::array<double, 3> MeasuredCoverage::*which) {
          return measured && !s.weak_track && as_calibrated && u.velocity_gain_undone
                     ? Json((measured->*which)[p])
                     : Json(nullptr);
        };
        // The interval to read first; the noise's alone last, named as what it is.
        intervals[preset] = {
            {"estimate", Nullable(u.interval[p].estimate)},
            {"lower", Nullable(u.interval[p].lower)},
            {"upper", Nullable(u.interval[p].upper)},
            {"measured_coverage", coverage(&MeasuredCoverage::with_model_error)},
            {"model_error_sd", u.model_error_sd[p]},
            {"noise_only",
             {{"lower", Nullable(u.noise_only_interval[p].lower)},
              {"upper", Nullable(u.noise_only_interval[p].upper)},
              {"measured_coverage", coverage(&MeasuredCoverage::noise_only)},
              {"note", "the tracking noise's draws alone, without the model error: not a " +
                           Percent(report.interval_level) +
                           " interval of the true score (see measured_coverage)"}}}};
        model_error[preset] = {{"floor", report.interval_model_error_sd[p]},
                               {"per_correction", report.interval_model_error_per_correction[p]}};
      }
      skier["debiased"] = {{"similarity", debiased_similarity},
                           {"smoothness", debiased_smoothness},
                           {"scores", debiased_scores}};
      skier["intervals"] = {
          {"nominal_level", report.interval_level},
          {"draws", u.draws},
          {"periods_pooled", u.periods_pooled},
          {"method",
           "de-biased score; basic bootstrap over the tracking noise's draws, each side widened in "
           "quadrature by z x the model error's sd: max(floor, per_correction x |paper's score - "
           "de-biased score|)"},
          {"model_error", model_error},
          {"measured_on", measured_on},
          {"scores", intervals}};
    }
    skier["warnings"] = s.warnings;
    skiers.push_back(skier);
  }
  Json json;
  json["skiers"] = skiers;
  Json rankings;
  for (const auto& [preset, ranking] : report.rankings) rankings[preset] = ranking;
  json["ranking"] = rankings;
  json["expected_order"] = report.expected_order;
  Json agreement = Json::object();
  for (const auto& [preset, a] : report.agreement) {
    agreement[preset] = {{"kendall_tau", a.kendall_tau},
                         {"spearman_rho", a.spearman_rho},
                         {"kendall_p", a.kendall_p},
                         {"spearman_p", a.spearman_p},
                         {"exact_p", a.exact}};
  }
  json["agreement"] = agreement;
  Json unranked = Json::object();
  for (const auto& [preset, names] : report.unranked) unranked[preset] = names;
  json["unranked"] = unranked;
  if (!report.order_probability.empty()) {
    Json orders = Json::object();
    for (const auto& [preset, pairs] : report.order_probability) {
      Json list = Json::array();
      for (const auto& pair : pairs) {
        list.push_back({{"better", pair.better},
                        {"worse", pair.worse},
                        {"probability", pair.probability},
                        {"rests_on_weak_track", pair.rests_on_weak_track}});
      }
      orders[preset] = list;
    }
    json["order_probability"] = orders;
  }
  if (report.fitted) {
    Json weights;
    for (int c = 0; c < kNumCriteria; ++c)
      weights[std::string(kCriterionNames[c])] = report.fitted->weights[c];
    json["fitted_criteria_weights"] = {
        {"weights", weights},
        {"margin", report.fitted->margin},
        {"reproduces_expected_order", report.fitted->reproduces_order},
        {"cross_validated_pair_accuracy", Nullable(report.fitted->cross_validated_pair_accuracy)}};
  }
  return json;
}

std::string ReportToCsv(const EvaluationReport& report) {
  std::ostringstream out;
  out.precision(10);
  out << "name";
  for (std::string_view preset : kPresetNames) out << ",score." << preset;
  for (const LegPair& pair : kLegPairs) out << ",similarity." << pair.motion;
  for (std::string_view dof : kSmoothnessMotions) out << ",smoothness." << dof;
  for (std::string_view criterion : kCriterionNames) out << ",criterion." << criterion;
  out << "\n";
  auto cell = [&](const std::optional<double>& v) {
    out << ",";
    if (v) out << *v;  // empty cell for null
  };
  for (const SkierScores& s : report.skiers) {
    out << s.name;
    for (std::string_view preset : kPresetNames) out << "," << PresetScore(s, preset);
    for (const auto& v : s.similarity) cell(v);
    for (const auto& v : s.smoothness) cell(v);
    for (const auto& v : s.criteria) cell(v);
    out << "\n";
  }
  return out.str();
}

}  // namespace skiskill
