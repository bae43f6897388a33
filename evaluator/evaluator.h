// Skill scores from motion series (section 8 of the paper, and the criteria of its Table 2 that it
// left out), rankings and their agreement with an expected order. Knows nothing but
// docs/contracts.md's DOF names: the series may come from the truth, a tracker or motion capture.
#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/dof.h"
#include "evaluator/ranking.h"
#include "evaluator/uncertainty.h"

namespace skiskill {

// One skier's motion: velocities always, positions when they are known.
struct SkierMotion {
  std::string name;
  std::string source;        // the file it came from, for messages
  std::vector<double> t_s;   // uniformly sampled
  Eigen::MatrixXd velocity;  // frames x kNumDofs: m/s, rad/s
  Eigen::MatrixXd position;  // frames x kNumDofs, or empty when only velocities are known
  // Optional: samples of the error of `velocity` (each frames x kNumDofs, m/s, rad/s, zero-mean),
  // drawn by whoever knows the tracker's noise. When present, the scores gain de-biased values,
  // intervals and order probabilities (SkierScores::uncertainty).
  std::vector<Eigen::MatrixXd> velocity_noise_draws;
  // With the draws: what `velocity` keeps of a motion at each frequency (its smoother's
  // attenuation), undone in the de-biased eq. 11. Empty: not known, taken as 1 (nothing lost);
  // the intervals then claim no measured coverage, which was measured with the gain undone.
  VelocityGain velocity_gain;
  // The track behind it had weak frames (the silhouette disagreed with the pose, docs/tracker.md):
  // its error can be far larger than the noise draws and the model error allow for, so its
  // intervals and the order probabilities it enters are not calibrated ones (they were measured
  // on tracks without weak frames) and are reported as such.
  bool weak_track = false;
  // Non-empty: the track was made with tracker options other than those the intervals' coverage
  // was measured with (the defaults), named here ("region_weight 4, fixed_dofs ..."): its
  // intervals claim no measured coverage, and say why.
  std::string tracker_not_as_calibrated;
  // Non-empty: the track measured that its frames are not like those the coverage was measured
  // on, and says how here (a part's brightness moved from its first-frame appearance: shading or
  // exposure, where the tracking noise's draws were measured to understate the error): its
  // intervals claim no measured coverage, and say why.
  std::string frames_not_as_calibrated;
  double fps() const;
};

// The largest magnitude accepted for a position (m, rad) or a velocity (m/s, rad/s) of a DOF the
// evaluator reads (kSmoothnessMotions, trunk.rx, trunk.ry). A value beyond it is no skier's motion
// (1e6 m/s), and squares of values far beyond it overflow to inf: refused, never scored.
inline constexpr double kMaxAbsMotionValue = 1e6;

// Throws InputError(motion.source, "column DOF", ...) naming the row and time of the first value
// of a DOF the evaluator reads that is not finite or beyond kMaxAbsMotionValue, in the velocities
// and then the positions (when present); and when the matrices' shapes do not match t_s.
void CheckMotionValues(const SkierMotion& motion);

// velocity.csv as a motion. Throws InputError (the file, the line): see ReadTrajectoryCsv, plus
// non-uniform t, which is refused (resample first), not silently resampled, and values that
// CheckMotionValues refuses.
SkierMotion MotionFromVelocityCsv(const std::string& path, const std::string& name);
// Velocities given in memory (frames x kNumDofs, kDofNames order), checked as the CSV's are;
// `source` names them in messages.
SkierMotion MotionFromVelocity(const std::vector<double>& t_s, const Eigen::MatrixXd& velocity,
                               const std::string& name, const std::string& source);
// A trajectory CSV: velocities by central differences (second-order one-sided at the ends). The
// positions, and the velocities they give, are checked by CheckMotionValues.
SkierMotion MotionFromTrajectoryCsv(const std::string& path, const std::string& name);
SkierMotion MotionFromTrajectory(const std::vector<double>& t_s, const Eigen::MatrixXd& position,
                                 const std::string& name, const std::string& source);

struct EvaluationOptions {
  double period_s = 0;           // slalom period, s; 0: found in the data
  int harmonic_threshold = 3;    // main components k <= this (eq. 11)
  int resampled_samples = 64;    // robust smoothness: samples per resampled period
  int resampled_max_order = 10;  // robust smoothness: harmonics counted
  double sparc_cutoff_hz = 10;   // SPARC fc, Hz
  double sparc_amplitude_threshold = 0.05;
  int sparc_padding = 4;           // SPARC zero-padding level (nfft = 2^(ceil(log2 n) + this))
  UncertaintyOptions uncertainty;  // used only for motions with velocity_noise_draws

  bool Check(std::string* why) const;
};

inline constexpr int kNumCriteria = 7;
// Table 2 of the paper, in order; each a score where higher is better (see evaluator/README.md).
inline constexpr std::array<std::string_view, kNumCriteria> kCriterionNames = {
    "legs_alike",          "upper_body_stable",      "body_axis_centred",
    "stance_constant",     "smooth_weight_transfer", "continuous_smooth",
    "left_right_symmetric"};

struct LaggedSimilarity {
  std::optional<double> correlation;
  double lag_s = 0;  // positive: the left leg lags the right
};

// One complete slalom period as scored (see SkierScores::periods).
struct PeriodScores {
  double start_s = 0;   // from the first frame
  double length_s = 0;  // this period's own length (the speed may drift)
  std::array<std::optional<double>, 11> smoothness;  // eq. 11 per kSmoothnessMotions
  std::optional<double> mean_smoothness;             // mean of the non-null ratios
};

// The presets that get de-biased values and intervals: those of eq. 12.
inline constexpr std::array<std::string_view, 3> kIntervalPresets = {"similarity", "smoothness",
                                                                     "combined"};

// What the tracking noise does to one skier's scores (evaluator/README.md, "Noise, de-biased scores
// and intervals"), beside the paper's values, never in place of them.
struct ScoreUncertainty {
  int draws = 0;             // noise draws used
  ComponentScores debiased;  // eq. 7 and eq. 11 with the noise's expected share removed
  // kIntervalPresets order: eq. 12 of the de-biased components, and its intervals.
  std::array<double, 3> debiased_score{};
  // The interval to read: the noise's widened by UncertaintyOptions::model_error_sd.
  std::array<ScoreInterval, 3> interval;
  // The noise draws alone: NOT an interval of the true score at the nominal level (it covered
  // 32-74% of held-out truths; UncertaintyOptions::MeasuredCoverage::noise_only).
  std::array<ScoreInterval, 3> noise_only_interval;
  std::array<double, 3> model_error_sd{};  // the model error's sd `interval` was widened by
  std::array<std::vector<double>, 3> reflected_draws;  // ReflectedDraws, for order probabilities
  bool velocity_gain_undone = false;  // SkierMotion::velocity_gain was given (and undone)
  // Eq. 11's harmonics were decided on the periods' pooled power (UncertaintyOptions::
  // PoolsPeriods): which measured coverage the intervals report.
  bool periods_pooled = false;
};

struct SkierScores {
  std::string name;
  bool weak_track = false;  // SkierMotion::weak_track: its intervals' coverage is not measured
  std::string tracker_not_as_calibrated;  // SkierMotion's: the same, for other tracker options
  std::string
      frames_not_as_calibrated;  // SkierMotion's: the same, for frames unlike the calibration's
  double fps = 0;           // SkierMotion::fps(): which measured coverage its intervals report
  double period_s = 0;
  bool period_estimated = false;
  // How sure the estimate is: the autocorrelation at the period's lag (<= 1); nullopt when given.
  std::optional<double> period_confidence;
  // "given", "autocorrelation: highest peak" or "autocorrelation: first near-highest peak"
  // (a multiple of the period had the highest peak), plus ", periodogram agrees" when it does,
  // plus ", refined to the mean of N zero-crossing periods" when period_s is that mean (N >= 2).
  std::string period_method;
  std::optional<double> period_autocorrelation_s;  // the autocorrelation's period, s
  std::optional<double> period_spectral_s;         // the periodogram's period, s
  // "zero crossings": periods between upward zero crossings of trunk.ty's velocity; "uniform":
  // none found, periods of exactly period_s from frame 0.
  std::string period_segmentation;
  int periods_scored = 0;
  std::vector<PeriodScores> periods;                 // every complete period, in time order
  std::array<std::optional<double>, 4> similarity;   // kLegPairs order (eq. 7)
  std::array<std::optional<double>, 11> smoothness;  // kSmoothnessMotions order, mean over periods
  std::array<double, 11> smoothness_spread{};        // standard deviation over periods
  // Mean and standard deviation over the periods of PeriodScores::mean_smoothness.
  std::optional<double> period_smoothness_mean;
  double period_smoothness_spread = 0;
  std::array<LaggedSimilarity, 4> lagged_similarity;           // within +-T/4
  std::array<std::optional<double>, 11> smoothness_resampled;  // frame-rate independent
  std::array<std::optional<double>, 11> sparc;
  std::array<std::optional<double>, 11> ldlj;
  std::array<std::optional<double>, kNumCriteria> criteria;
  std::optional<ScoreUncertainty> uncertainty;  // when the motion came with noise draws
  std::vector<std::string> warnings;
};

// Weights of eq. 12: total = sum alpha_i similarity_i + sum beta_i ratio_i.
struct Weights {
  std::array<double, 4> alpha{};
  std::array<double, 11> beta{};
};

// "similarity" (alpha = 1/4), "smoothness" (beta = 1/11), "combined" (alpha = beta = 1/15).
Weights PresetWeights(std::string_view preset);
// ReadWeightsFile (evaluator/weights_file.h) reads custom weights from a file.

// The presets every report ranks by.
// smoothness_resampled ranks by the mean frame-rate-independent ratio (a robust variant, beside
// the paper's presets).
inline constexpr std::array<std::string_view, 7> kPresetNames = {"similarity",
                                                                 "smoothness",
                                                                 "combined",
                                                                 "beginner_observer",
                                                                 "intermediate_observer",
                                                                 "expert_observer",
                                                                 "smoothness_resampled"};

// Eq. 12. A null term (undefined correlation or ratio) counts 0; the skier's warnings say so.
double TotalScore(const SkierScores& scores, const Weights& weights);
// Mean of the criteria an observer preset names (Table 2): beginner 1, intermediate 1-3, expert
// all 7. Null criteria are left out of the mean.
double ObserverScore(const SkierScores& scores, std::string_view preset);
// Any preset by name (the seven above).
double PresetScore(const SkierScores& scores, std::string_view preset);

// Scores one skier. Throws InputError naming motion.source when the sequence holds less than one
// slalom period, or no period can be found in it (give EvaluationOptions::period_s), or its values
// are refused by CheckMotionValues. A score that would not be finite is null, with a warning.
SkierScores ScoreSkier(const SkierMotion& motion, const EvaluationOptions& options);

struct EvaluationReport {
  std::vector<SkierScores> skiers;
  std::vector<std::pair<std::string, std::vector<std::string>>> rankings;  // preset -> best first
  std::vector<std::string> expected_order;                                 // empty when none
  std::vector<std::pair<std::string, RankAgreement>> agreement;            // preset -> agreement
  std::optional<Weights> custom_weights;                                   // ranked as "custom"
  std::optional<FittedWeights> fitted;  // criteria weights fitted to expected_order (>= 2 skiers)
  // preset -> the skiers whose score is not finite, ranked last (by name); presets with none are
  // left out. Finite inputs (CheckMotionValues) give finite scores: this is a guard, never a rank.
  std::vector<std::pair<std::string, std::vector<std::string>>> unranked;
  // kIntervalPresets -> for each pair of neighbours in that preset's ranking (best first), the
  // share of noise draws that keep their order; only when every skier has ScoreUncertainty.
  struct NeighbourOrder {
    std::string better, worse;
    double probability = 0;
    // Either skier's track was weak (SkierMotion::weak_track): the probability is not calibrated.
    bool rests_on_weak_track = false;
  };
  std::vector<std::pair<std::string, std::vector<NeighbourOrder>>> order_probability;
  double interval_level = 0.95;                     // EvaluationOptions::uncertainty.level
  std::array<double, 3> interval_model_error_sd{};  // EvaluationOptions::uncertainty's
  std::array<double, 3> interval_model_error_per_correction{};  // the same
  // EvaluationOptions::uncertainty's measured coverages (per frame rate), empty when its settings
  // are not those they were measured at (UncertaintyOptions::MeasuredSettings).
  std::vector<MeasuredCoverage> interval_measured_coverage;
};

// Scores every skier, ranks by each preset (and custom weights; RankByScore: a non-finite score
// ranks last and is listed in `unranked`), compares with expected_order when given (it must name
// exactly the skiers), and fits criteria weights to it.
EvaluationReport Evaluate(const std::vector<SkierMotion>& motions, const EvaluationOptions& options,
                          const std::vector<std::string>& expected_order = {},
                          const std::optional<Weights>& custom_weights = std::nullopt);

const std::vector<std::string>* FindRanking(const EvaluationReport& report,
                                            std::string_view preset);

// docs/contracts.md's report shape (extra fields beside the required ones). Nulls, never NaN.
nlohmann::ordered_json ReportToJson(const EvaluationReport& report);
// One row per skier: name, the presets' scores, the 4 similarities, the 11 ratios, the 7 criteria.
std::string ReportToCsv(const EvaluationReport& report);

}  // namespace skiskill
