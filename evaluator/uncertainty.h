// The tracking noise in the scores (issue #14): eq. 7 and eq. 11 with the expected noise removed
// (de-biased), and intervals and order probabilities from draws of the noise. The draws are data
// (samples of the error of the velocity scored), made by whoever knows the tracker's noise; nothing
// here knows the tracker. Definitions: evaluator/README.md, "Noise, de-biased scores and
// intervals".
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace skiskill {

// The share of held-out skier-runs at one frame rate whose truth's score an interval covered
// (UncertaintyOptions::measured_coverage), kIntervalPresets order, in [0, 1].
struct MeasuredCoverage {
  double fps = 0;      // the frame rate the skier-runs were tracked at, frames/s
  int skier_runs = 0;  // how many held-out skier-runs it was measured on
  std::array<double, 3> with_model_error{};  // the interval to read
  std::array<double, 3> noise_only{};        // the noise draws' interval alone: far from `level`
  // Measured on clips whose periods were pooled (UncertaintyOptions::PoolsPeriods), or not.
  bool periods_pooled = false;
};

// The coverages measured with UncertaintyOptions' defaults (results/score_intervals): at 15, 30
// and 60 fps, on 35, 38 and 37 held-out skier-runs of one period each, and on 20, 26 and 26 of
// 3-12 periods, whose periods were pooled (results/score_intervals/long/pooled).
std::vector<MeasuredCoverage> DefaultMeasuredCoverage();

// How far a clip's frame rate may lie from a measured one for that row's coverage to be reported:
// a factor of sqrt(2) either way, so that rows an octave apart (15, 30, 60 fps) tile the range.
inline constexpr double kMeasuredCoverageFpsFactor = 1.4142135623730951;

// The row of `rows` for a clip at `fps` whose periods were pooled or not (`periods_pooled`): among
// the rows measured so, the nearest frame rate in ratio, when within kMeasuredCoverageFpsFactor of
// it (10.6-84.9 fps for the defaults); nullptr otherwise (not measured there).
const MeasuredCoverage* MeasuredCoverageAt(const std::vector<MeasuredCoverage>& rows, double fps,
                                           bool periods_pooled = false);

struct UncertaintyOptions {
  double level = 0.95;  // the intervals' nominal coverage, in (0, 1)
  int min_draws = 20;   // fewer noise draws than this: no de-biased scores, no intervals
  // A harmonic above the threshold keeps sqrt(S_k² − N_k) only when S_k² > gate x N_k (>= 1,
  // unitless), else 0: with 1 it is plain power subtraction, which leaves a noise-only harmonic
  // 37% of its amplitude on average; with 3, 9% (a noise-only harmonic passes 5% of the time),
  // and it drops true harmonics weaker than about the noise (evaluator/README.md).
  double noise_gate = 3;
  // ... and only when its neighbourhood holds more than the noise: the harmonics within this many
  // of it above the threshold (it included; unitless, >= 0) must exceed their noise power in sum by
  // noise_band_z standard deviations of that sum under the noise alone, sqrt(sum N_j²) (with z =
  // 2 a noise-only neighbourhood passes 4-5% of the time). A noise-only harmonic then passes both
  // 0.9% of the time and keeps 2% of its amplitude on average (the gate alone: 5% and 9%); true
  // jerkiness, whose harmonics come in bands, passes as before. -1: no neighbourhood test (the
  // gate alone). Chosen on the 24 noise-free tracks of the paper and four knob ladders at 30 fps
  // among half widths 1-3 and z 1-2, where under a known noise model (tools/debias_budget.py) it
  // cuts the estimator's own bias by 40% (results/score_intervals/README.md).
  int noise_band_half_width = 3;  // harmonics either side, >= 0; -1: no neighbourhood test
  double noise_band_z = 2;        // standard deviations of the sum under the noise alone
  // A clip of at least this many periods (>= 0; 0: never) decides each harmonic above the
  // threshold once, on the periods' pooled power, instead of in each period on its own: harmonic
  // k is kept in every period, at sqrt(max(0, S_k² − N_k)) there, when the neighbourhood test
  // passes on the excess power and the noise's variance summed over the periods as well as over
  // the neighbourhood, and in none when it fails; no per-period gate. Per period, a harmonic as
  // strong as the noise passes the gate only when the noise adds to it, so a skier's faint true
  // tremor is dropped and the score comes out too smooth, however long the clip; pooled over P
  // periods the test's noise falls as 1/sqrt(P) and the tremor is kept (results/error_budget:
  // expert A over 12 periods +0.028 -> +0.009). Needs the neighbourhood test
  // (noise_band_half_width >= 0); with -1 each period is decided on its own.
  // Off by default (0), and 2 when asked for: on noise-free frames it is better (held out, 72
  // long-clip skier-runs: de-biased smoothness mean |error| 0.0152 -> 0.0109), but where the
  // tracking error outgrows the noise model (shading, a plain suit, JPEG at 15 fps) the pooled test
  // takes that error for jerk, and each period's gate, too strict for faint tremor, is the safer
  // of the two there (the paper's skiers over 8 s under shading: mean |error| 0.006 -> 0.015;
  // evaluator/README.md, "Pooling the periods"). Coverage was measured both ways.
  int pool_min_periods = 0;
  // The de-biased eq. 11 divides each harmonic by the velocity's gain there (VelocityGain), but by
  // no less than this (in (0, 1], unitless): near the Nyquist frequency the smoother keeps almost
  // nothing, and dividing by almost nothing would make the noise there the score. 1: nothing is
  // undone (not even a gain above 1).
  double min_velocity_gain = 0.5;
  // What the noise draws cannot show: the de-biased score's own error (tracking error that is not
  // additive noise, true tremor below the gate), a standard deviation per kIntervalPresets entry
  // (similarity, smoothness, combined), added in quadrature to each side of the noise's interval.
  // Measured on the tuning set only (the smoothness and the symmetry knob ladders, 30 fps,
  // committed seeds: 10 skier-runs): the RMS error of the de-biased score against the truth's
  // (results/score_intervals). Zeros: the noise alone.
  std::array<double, 3> model_error_sd = {0.0039, 0.0212, 0.0157};
  // ... and at least this x the size of the de-biasing correction, |paper's score − de-biased
  // score| (unitless, kIntervalPresets order): the model error's standard deviation is
  // max(model_error_sd, model_error_per_correction x correction). Measured on the same tuning set:
  // sqrt(Σ error² / Σ correction²) over its 10 skier-runs. The correction is what the track knows
  // of its own error's size: it is largest where the error above the 3rd harmonic is (60 fps, the
  // smoothest skiers). Zeros: the constant alone.
  std::array<double, 3> model_error_per_correction = {0.503, 0.255, 0.256};
  // The share of held-out skier-runs whose truth's score each interval covered, measured with
  // these defaults (level, noise_gate and its neighbourhood test, pool_min_periods,
  // min_velocity_gain, model error; the tracker's se_scale 1.09, error_correlation 0.575 and fixed
  // smoother) on noise-free synthetic skier-runs without weak frames, per frame rate and whether
  // the clip's periods were pooled (results/score_intervals: 110 distinct skier-runs of one period,
  // runs at 20 and 45 fps in the 15 and 60 fps rows; results/score_intervals/long/pooled: 72 of
  // 3-12 periods), kIntervalPresets order, in [0, 1]. Each skier's intervals report the row of the
  // frame rate nearest its clip's among those pooled as it was (MeasuredCoverageAt), so that none
  // is read as covering `level` of the time when it does not: the similarity interval covered 86%
  // at 15 fps, 100% at 30 fps, 95% at 60 fps (pooled: 85%, 100%, 88%). Empty: not
  // measured (the evaluator reports null when its own settings are not these; callers clear it for
  // theirs).
  std::vector<MeasuredCoverage> measured_coverage = DefaultMeasuredCoverage();

  // Whether level, noise_gate, noise_band_half_width, noise_band_z, min_velocity_gain,
  // model_error_sd and model_error_per_correction are the defaults the coverages were measured at,
  // and pool_min_periods 0 or 2 (the coverage of pooled clips was measured at 2).
  bool MeasuredSettings() const;
  // Whether a clip of `periods` periods has its harmonics decided on the periods' pooled power.
  bool PoolsPeriods(int periods) const {
    return pool_min_periods > 0 && noise_band_half_width >= 0 && periods >= pool_min_periods;
  }
  bool Check(std::string* why) const;
};

// What the velocity scored keeps of a motion at each frequency, |H(f)| per DOF: a smoother's
// attenuation (the tracker's: tracker/smoother.h SmoothedVelocityGain), 1 where nothing is lost.
// The de-biased eq. 11 divides each harmonic (and the noise's) by it. Empty: 1 everywhere.
struct VelocityGain {
  std::vector<double> cycles_per_frame;  // increasing, in (0, 0.5]: frequency / frame rate
  Eigen::MatrixXd gain;                  // cycles_per_frame.size() x kNumDofs, unitless, >= 0

  bool empty() const { return cycles_per_frame.empty(); }
  // The gain of DOF column `dof` at f cycles per frame: linear between rows, and from (0, 1)
  // (a slow motion loses nothing) to the first row; the last row's above the last; 1 when empty.
  double At(int dof, double f) const;
  // Sizes that agree (kNumDofs columns), increasing frequencies in (0, 0.5], finite gains >= 0.
  bool Check(std::string* why) const;
};

// One period [start, start + length) of whole frames, as eq. 11 scores it.
struct FramePeriod {
  int start = 0;
  int length = 0;
};

// Eq. 11 over one period with the noise's expected power taken from each harmonic above the
// threshold: S'_k = sqrt(S_k² − N_k) for k > threshold where S_k² > gate x N_k and, when
// band_half_width >= 0, Σ_{j∈B_k} (S_j² − N_j) > band_z x sqrt(Σ_{j∈B_k} N_j²) over the
// neighbourhood B_k = {j : |j − k| <= band_half_width, threshold < j <= floor(n/2)}; else 0 (S_k
// itself at and below the threshold), ratio =
// Σ_{k≤threshold} S_k / (Σ_{k≤threshold} S_k + Σ_{k>threshold} S'_k). `spectrum` is
// HalfAmplitudeSpectrum (k = 0 .. floor(n/2)), `noise_power` N_k = E[S_k²] of the noise alone (the
// same length). nullopt when the main components are all zero.
std::optional<double> DebiasedMainComponentRatio(const Eigen::VectorXd& spectrum,
                                                 const Eigen::VectorXd& noise_power,
                                                 int threshold = 3, double gate = 1,
                                                 int band_half_width = -1, double band_z = 2);

// Eq. 11 of each of several periods of one motion, the harmonics above the threshold decided on
// the periods' pooled power (UncertaintyOptions::pool_min_periods): harmonic k is kept in every
// period p that holds it, at sqrt(max(0, S_{k,p}² − N_{k,p})), when Σ_p Σ_{j∈B_k} (S_{j,p}² −
// N_{j,p}) > band_z x sqrt(Σ_p Σ_{j∈B_k} N_{j,p}²), B_k the neighbourhood of
// DebiasedMainComponentRatio (a band_half_width below 0 counts as 0), and in none otherwise.
// `spectra` and `noise_power` as there, one per period (of each period's own length). One ratio per
// period, nullopt where its main components are all zero; empty when the two do not pair up.
std::vector<std::optional<double>> PooledDebiasedMainComponentRatios(
    const std::vector<Eigen::VectorXd>& spectra, const std::vector<Eigen::VectorXd>& noise_power,
    int threshold = 3, int band_half_width = 3, double band_z = 2);

// Eq. 7 with the noise's expected (co)variances removed: (c_ab − n_ab) / sqrt((v_a − n_a)(v_b −
// n_b)), clamped to [−1, 1], where c, v are the sample (co)variances of a and b and n those of the
// noise. nullopt when a variance less its noise is not positive (the noise explains all of it).
std::optional<double> DebiasedCorrelation(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                          double noise_var_a, double noise_var_b,
                                          double noise_cov_ab);

// The components of the paper's scores: eq. 7 per kLegPairs, eq. 11 per kSmoothnessMotions
// (mean over the periods).
struct ComponentScores {
  std::array<std::optional<double>, 4> similarity;
  std::array<std::optional<double>, 11> smoothness;
};

struct DebiasedComponents {
  // The velocity scored, the noise's expected share removed (DebiasedCorrelation,
  // DebiasedMainComponentRatio with the draws' mean power) and then the median of `errors` (what
  // the removal leaves of the bias, by the bootstrap).
  ComponentScores observed;
  // Per noise draw, the de-biased score's error in a world whose truth is known. Eq. 11: the truth
  // is the observed spectrum with each harmonic above the threshold shrunk to its de-biased
  // amplitude; a draw adds the noise draw's spectrum to it, is de-biased as the observation was,
  // and the error is its ratio less the truth's. Eq. 7: the velocity plus the noise draw, de-biased
  // for twice the power, less the observed de-biased correlation (basic bootstrap).
  std::vector<ComponentScores> errors;
};

// `velocity` (frames x kNumDofs) and `noise_draws` (each the same shape: a sample of the error of
// `velocity`, zero-mean). The noise's power per harmonic, motion and period (and its variances for
// eq. 7) is the mean over the draws. Eq. 11 first undoes `gain`: harmonic k >= 1 of a period of L
// frames, its noise power and each draw's are divided by G_k = max(gain.At(k / L),
// options.min_velocity_gain) (G_k²); eq. 7 undoes it over the whole clip, in each leg column of
// the velocity and of every draw (mirrored to twice its length, each DFT bin divided by G at its
// frequency), before the noise's (co)variances are measured and removed: a correlation is blind
// to a gain common to both legs, but a jerky leg loses more to the smoother than a smooth one, so
// the legs look more alike than they move. options.min_velocity_gain >= 1 undoes nothing. Fewer
// than options.min_draws draws, or a gain whose Check fails: nullopt.
std::optional<DebiasedComponents> DebiasComponents(const Eigen::MatrixXd& velocity,
                                                   const std::vector<Eigen::MatrixXd>& noise_draws,
                                                   const std::vector<FramePeriod>& periods,
                                                   int harmonic_threshold,
                                                   const UncertaintyOptions& options,
                                                   const VelocityGain& gain = {});

// An interval for the noise-free value of a score from draws of its estimate's error (the
// bootstrap's errors, DebiasedComponents::errors combined by the score's weights): `estimate` less
// the errors' quantiles at (1 ± level) / 2, each taken from their median (the estimate has been
// corrected by the median already): [estimate − (q_hi − m), estimate − (q_lo − m)].
struct ScoreInterval {
  double estimate = 0;
  double lower = 0;
  double upper = 0;
};
ScoreInterval BasicInterval(double estimate, std::vector<double> errors, double level);

// The model error's standard deviation of one score: max(floor_sd, per_correction x
// |paper_score − debiased_score|) (UncertaintyOptions::model_error_sd and
// model_error_per_correction); floor_sd when the correction is not finite.
double ModelErrorSd(double floor_sd, double per_correction, double paper_score,
                    double debiased_score);

// `interval` widened by a model error of standard deviation `sd`: each side's half-width h becomes
// sqrt(h² + (z sd)²), z the standard normal quantile at (1 + level) / 2 (1.960 for 0.95).
ScoreInterval WithModelError(const ScoreInterval& interval, double sd, double level);

// The values of a score the interval spans, one per error draw: estimate − (error − median). Empty
// in, empty out.
std::vector<double> ReflectedDraws(double estimate, const std::vector<double>& errors);

// How likely an order is right: the mean over draws i of P(better[i] + e_b > worse[i] + e_w),
// where e_b and e_w are each skier's model error, independent and normal with standard deviations
// better_model_sd and worse_model_sd (the score's error the noise draws do not carry): Φ((better[i]
// − worse[i]) / sqrt(sd_b² + sd_w²)). With both 0, the share of draws with better[i] > worse[i]
// (ties half). The vectors are paired by index (independent noise per skier); nullopt when empty
// or of different lengths.
std::optional<double> OrderProbability(const std::vector<double>& better,
                                       const std::vector<double>& worse, double better_model_sd = 0,
                                       double worse_model_sd = 0);

// The median (type 7 quantile 0.5) of values; 0 when empty.
double MedianOf(std::vector<double> values);

}  // namespace skiskill
