#include "scenarios/generator.h"

#include <catch2/catch.hpp>
#include <complex>
#include <limits>
#include <opencv2/core.hpp>

#include "common/error.h"
#include "scenarios/degrade.h"
#include "tests/test_support.h"

using namespace skiskill;

namespace {

// |DFT coefficient k| x 2 / n of a series: the amplitude of harmonic k over exactly one period.
double HarmonicAmplitude(const Eigen::VectorXd& x, int k) {
  std::complex<double> sum = 0;
  const int n = static_cast<int>(x.size());
  for (int j = 0; j < n; ++j) sum += x[j] * std::polar(1.0, -2 * M_PI * k * j / n);
  return 2 * std::abs(sum) / n;
}

Scenario Busy() {
  Scenario s = DefaultScenario();
  s.jerkiness.tremor = {0.01, 0.004, 3, 8};
  s.jerkiness.jitter = {0.004, 0.002, 0, 0};
  s.jerkiness.hesitation = {0.6, 0.2};
  s.jerkiness.extra_harmonics = {{5, 0.1, 0.2}};
  s.trunk = {0.02, 0.01};
  s.stance = {0.05, 0.02};
  s.asymmetry = {0.3, 0.2, {3, 0.03, 0.1}};
  s.arms = "moving";
  return s;
}

}  // namespace

TEST_CASE("the velocity is the derivative of the position", "[scenarios]") {
  const MotionModel motion(Busy());
  const double h = 1e-5;
  for (double t = 0.0; t < 3.0; t += 0.0731) {
    DofVector q, q_dot;
    motion.Evaluate(t, &q, &q_dot);
    const DofVector numeric = (motion.Position(t + h) - motion.Position(t - h)) / (2 * h);
    INFO("t = " << t);
    CHECK((q_dot - numeric).norm() <= 1e-6 * std::max(1.0, numeric.norm()));
  }
}

TEST_CASE("a symmetric scenario gives identical left and right leg series", "[scenarios]") {
  const GeneratedMotion motion = Generate(DefaultScenario(), DefaultModelForTests());
  for (const LegPair& pair : kLegPairs) {
    CHECK(motion.position.Column(pair.right) == motion.position.Column(pair.left));
    CHECK(motion.velocity.Column(pair.right) == motion.velocity.Column(pair.left));
  }
}

TEST_CASE("an asymmetric scenario has the lag it asked for", "[scenarios]") {
  Scenario s = DefaultScenario();
  s.asymmetry.phase_lag_rad = 0.5;
  const MotionModel motion(s);
  const double lag_s = 0.5 / (2 * M_PI) * s.slalom.period_s;
  for (double t = 0.5; t < 3.0; t += 0.1) {
    const DofVector now = motion.Position(t), before = motion.Position(t - lag_s);
    for (const LegPair& pair : kLegPairs) {
      CHECK(now[DofIndexOrDie(pair.left)] ==
            Approx(before[DofIndexOrDie(pair.right)]).margin(1e-12));
    }
  }
}

TEST_CASE("a jerky scenario has the spectrum it asked for", "[scenarios]") {
  Scenario s = DefaultScenario();
  s.fps = 30;
  s.slalom.period_s = 1.6;  // exactly 48 frames
  s.jerkiness.extra_harmonics = {{5, 0.2, 0.0}, {7, 0.1, 1.0}};
  const GeneratedMotion motion = Generate(s, DefaultModelForTests());
  const Eigen::VectorXd knee = motion.position.Column("r_lower_leg.ry").head(48);
  const double own = 0.15;  // the default knee amplitude, at twice the turn frequency
  CHECK(HarmonicAmplitude(knee, 2) == Approx(own).margin(1e-9));
  CHECK(HarmonicAmplitude(knee, 5) == Approx(0.2 * own).margin(1e-9));
  CHECK(HarmonicAmplitude(knee, 7) == Approx(0.1 * own).margin(1e-9));
  CHECK(HarmonicAmplitude(knee, 3) == Approx(0).margin(1e-9));
}

TEST_CASE("the same seed gives the same bytes and another seed another motion", "[scenarios]") {
  Scenario s = Busy();
  const std::string a = TrajectoryToCsv(Generate(s, DefaultModelForTests()).position);
  CHECK(TrajectoryToCsv(Generate(s, DefaultModelForTests()).position) == a);
  s.seed = 2;
  CHECK(TrajectoryToCsv(Generate(s, DefaultModelForTests()).position) != a);
}

TEST_CASE("hesitations slow the motion at each turn change", "[scenarios]") {
  Scenario s = DefaultScenario();
  s.jerkiness.hesitation = {1.0, 0.2};
  const MotionModel motion(s);
  DofVector q, q_dot;
  // The slowest moment of the first hesitation: T/2 - d/4 + d/2 = 0.85 s.
  motion.Evaluate(0.85, &q, &q_dot);
  CHECK(std::abs(q_dot[DofIndexOrDie("trunk.ty")]) < 1e-9);
  CHECK(q_dot[DofIndexOrDie("trunk.tx")] == Approx(s.slalom.speed_mps));  // the glide goes on
}

TEST_CASE("a scenario that exceeds a joint limit is an error, not a clamp", "[scenarios]") {
  Scenario s = DefaultScenario();
  s.path = "too_straight.yaml";
  s.dofs[DofIndexOrDie("l_lower_leg.ry")].mean = 0.1;  // the knee swings to -0.05: hyper-extended
  try {
    Generate(s, DefaultModelForTests());
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("l_lower_leg.ry") != std::string::npos);
    CHECK(e.file() == "too_straight.yaml");
  }
}

TEST_CASE(
    "the skier stands on the snow: the clip's lowest point touches z = 0, no velocity changes",
    "[scenarios]") {
  const BodyModel& model = DefaultModelForTests();
  for (const Scenario& s : {DefaultScenario(), Busy()}) {
    const GeneratedMotion motion = Generate(s, model);
    // The scenario's trunk.tz (0.78 m mean) leaves the boots 5-10 cm in the snow: lifted out.
    CHECK(motion.ground_lift_m > 0.02);
    CHECK(motion.ground_lift_m < 0.2);
    BodyData data;
    double lowest = std::numeric_limits<double>::infinity(), highest_lowest = -lowest;
    for (int i = 0; i < motion.position.values.rows(); ++i) {
      ForwardKinematics(model, motion.position.values.row(i).transpose(), &data);
      const double frame_lowest = LowestSurfaceHeight(model, data);
      lowest = std::min(lowest, frame_lowest);
      highest_lowest = std::max(highest_lowest, frame_lowest);
    }
    CHECK(lowest == Approx(0).margin(1e-9));  // touches, at the deepest frame
    // The lift is one constant, so the lowest point still moves with the scenario's own trunk.tz
    // and knees (the busy skier's by 6.9 cm), but never far above the snow.
    CHECK(highest_lowest < 0.08);
    // The lift is one constant: the motion's own trunk.tz plus it, and the same velocities.
    const MotionModel motion_model(s);
    for (int i : {0, 17, static_cast<int>(motion.position.values.rows()) - 1}) {
      DofVector q, q_dot;
      motion_model.Evaluate(motion.position.t_s[i], &q, &q_dot);
      q[DofIndexOrDie("trunk.tz")] += motion.ground_lift_m;
      CHECK((motion.position.values.row(i).transpose() - q).norm() < 1e-12);
      CHECK((motion.velocity.values.row(i).transpose() - q_dot).norm() == 0);
    }
  }
}

TEST_CASE("the initial-fit error is the one asked for", "[scenarios]") {
  Scenario s = DefaultScenario();
  s.init_error.offsets[DofIndexOrDie("trunk.rz")] = 0.05;
  const GeneratedMotion exact = Generate(DefaultScenario(), DefaultModelForTests());
  const GeneratedMotion off = Generate(s, DefaultModelForTests());
  const DofVector difference = off.initial_pose - exact.position.values.row(0).transpose();
  CHECK(difference[DofIndexOrDie("trunk.rz")] == Approx(0.05));
  CHECK(difference.norm() == Approx(0.05));
  CHECK((exact.initial_pose - exact.position.values.row(0).transpose()).norm() == 0);
}

TEST_CASE("sensor noise has the sigma it asked for", "[scenarios]") {
  DegradeOptions options;
  options.noise_sigma_grey = 5;
  cv::Mat grey(480, 640, CV_8U, cv::Scalar(128));
  DegradeFrame(options, 0, &grey);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  // Rounding to 8 bits adds 1/12 grey level² of variance.
  CHECK(stddev[0] == Approx(std::sqrt(25 + 1.0 / 12)).epsilon(0.02));
  CHECK(mean[0] == Approx(128).margin(0.05));
  // Shot noise: variance grey / gain on top.
  options.noise_sigma_grey = 0;
  options.poisson_gain = 2;
  cv::Mat bright(480, 640, CV_8U, cv::Scalar(200));
  DegradeFrame(options, 1, &bright);
  cv::meanStdDev(bright, mean, stddev);
  CHECK(stddev[0] == Approx(std::sqrt(100 + 1.0 / 12)).epsilon(0.02));
  // Deterministic per frame.
  cv::Mat a(64, 64, CV_8U, cv::Scalar(100)), b = a.clone();
  DegradeFrame(options, 3, &a);
  DegradeFrame(options, 3, &b);
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0);
}
