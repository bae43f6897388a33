#include "tracker/tracker.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"
#include "common/files.h"
#include "render/sequence.h"
#include "scenarios/generator.h"
#include "tests/temp_folder.h"
#include "tests/test_support.h"
#include "tracker/frame_source.h"
#include "tracker/track_sequence.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// A short sequence of the default skier, with its truth and ground truth.
struct Short {
  fs::path dir;
  GeneratedMotion motion;
};

Short RenderShort(const std::string& name, int frames,
                  const RenderOptions& render_options = RenderOptions(), double focal_scale = 1,
                  Scenario scenario = DefaultScenario()) {
  scenario.duration_s = (frames - 1) / scenario.fps;
  // In the test process's own folder (tests/temp_folder.h), removed when the process exits.
  Short s{FreshTestDir("tracker_" + name), Generate(scenario, DefaultModelForTests())};
  Camera camera = DefaultCamera();
  camera.fps = scenario.fps;
  camera.fx *= focal_scale;
  camera.fy *= focal_scale;
  RenderSequence(DefaultModelForTests(), camera, render_options, s.motion.position, {},
                 SequenceOptions(), {}, s.dir);
  return s;
}

}  // namespace

TEST_CASE("tracking reads nothing of the ground truth", "[tracker]") {
  const Short s = RenderShort("no_truth", 12);
  TrackerOptions options;
  auto track = [&]() {
    auto source = OpenFramesFolder(s.dir.string());
    const TrackResult result =
        TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, options);
    REQUIRE_FALSE(result.lost);
    return TrajectoryToCsv(result.position) + TrajectoryToCsv(result.velocity);
  };
  const std::string with_truth = track();
  for (const char* extra : {"truth.csv", "parts", "depth", "flow"}) fs::remove_all(s.dir / extra);
  CHECK(track() == with_truth);
}

TEST_CASE("a track that loses the skier stops cleanly and keeps what was tracked", "[tracker]") {
  const Short s = RenderShort("lost", 10);
  // From frame 6 on the camera sees only snow: the skier is gone.
  for (int i = 6; i < 10; ++i) {
    cv::imwrite((s.dir / "frames" / FrameFileName(i, ".png")).string(),
                cv::Mat(480, 640, CV_8U, cv::Scalar(200)));
  }
  auto source = OpenFramesFolder(s.dir.string());
  // Without the silhouette check: four identical blank frames of ten would be the background's
  // mode over the snow (tracker/foreground.h), and the hand fit would be refused at frame 0.
  // This test is about the residual's loss.
  TrackerOptions options;
  options.use_foreground = false;
  const TrackResult result =
      TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, options);
  CHECK(result.lost);
  CHECK(result.message.find("frame 6") != std::string::npos);
  CHECK(result.position.num_frames() == 6);
  CHECK(result.frames.back().status == TrackStatus::kLost);
  CHECK(DiagnosticsCsv(result.frames).find(",lost,") != std::string::npos);
}

TEST_CASE("bad frames are refused with the file named", "[tracker]") {
  const Short s = RenderShort("bad", 3);
  SECTION("frames of different sizes") {
    cv::imwrite((s.dir / "frames" / "000001.png").string(),
                cv::Mat(240, 320, CV_8U, cv::Scalar(0)));
    auto source = OpenFramesFolder(s.dir.string());
    cv::Mat grey;
    CHECK(source->Next(&grey));
    CHECK_THROWS_WITH(source->Next(&grey),
                      Catch::Contains("000001.png") && Catch::Contains("320x240"));
  }
  SECTION("an unreadable image") {
    std::ofstream(s.dir / "frames" / "000001.png") << "not a png";
    auto source = OpenFramesFolder(s.dir.string());
    cv::Mat grey;
    source->Next(&grey);
    CHECK_THROWS_WITH(source->Next(&grey),
                      Catch::Contains("000001.png") && Catch::Contains("cannot read"));
  }
  SECTION("an empty folder, no camera, no video") {
    for (const auto& entry : fs::directory_iterator(s.dir / "frames")) fs::remove(entry.path());
    CHECK_THROWS_WITH(OpenFramesFolder(s.dir.string()), Catch::Contains("empty"));
    fs::remove(s.dir / "camera.json");
    CHECK_THROWS_WITH(OpenFramesFolder(s.dir.string()), Catch::Contains("camera.json"));
    CHECK_THROWS_AS(OpenFrames((s.dir / "missing.avi").string(), ""), InputError);
  }
  SECTION("a camera that does not see the model") {
    auto source = OpenFramesFolder(s.dir.string());
    cv::Mat grey;
    source->Next(&grey);
    Tracker tracker(DefaultModelForTests(), source->camera(), TrackerOptions());
    DofVector behind = s.motion.initial_pose;
    behind[DofIndexOrDie("trunk.tx")] = 30;  // behind the camera at x = 15
    CHECK_THROWS_WITH(tracker.Initialize(grey, behind), Catch::Contains("does not see the model"));
  }
}

TEST_CASE("a video file is tracked like a frames folder", "[tracker]") {
  const Short s = RenderShort("video", 8);
  const fs::path video = s.dir / "clip.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30,
                           cv::Size(640, 480), false);
    REQUIRE(writer.isOpened());
    for (int i = 0; i < 8; ++i)
      writer.write(
          cv::imread((s.dir / "frames" / FrameFileName(i, ".png")).string(), cv::IMREAD_GRAYSCALE));
  }
  auto folder = OpenFramesFolder(s.dir.string());
  auto clip = OpenFrames(video.string(), (s.dir / "camera.json").string());
  const TrackResult a =
      TrackFrames(DefaultModelForTests(), folder.get(), s.motion.initial_pose, TrackerOptions());
  const TrackResult b =
      TrackFrames(DefaultModelForTests(), clip.get(), s.motion.initial_pose, TrackerOptions());
  REQUIRE(b.position.num_frames() == 8);
  CHECK((a.position.values - b.position.values).cwiseAbs().maxCoeff() < 1e-9);  // FFV1 is lossless
}

TEST_CASE("bad tracker options are refused by name", "[tracker]") {
  TrackerOptions options;
  options.pyramid_levels = 9;
  std::string why;
  CHECK_FALSE(options.Check(&why));
  CHECK(why.find("pyramid_levels") != std::string::npos);
  // Infinite or absurd values that a ">= 0" test would let through, and that froze a track (an
  // infinite smoothing strength) or wrote NaN into track.csv (an accel sigma of 1e300).
  const struct {
    void (*set)(TrackerOptions*);
    const char* named;
  } cases[] = {
      {[](TrackerOptions* o) { o->region_weight = std::numeric_limits<double>::infinity(); },
       "region_weight"},
      {[](TrackerOptions* o) { o->anchor_weight = std::numeric_limits<double>::infinity(); },
       "anchor_weight"},
      {[](TrackerOptions* o) { o->region_weight = 1e3; }, "region_weight"},
      {[](TrackerOptions* o) { o->prior_accel_rad = std::numeric_limits<double>::infinity(); },
       "prior_accel_rad"},
      {[](TrackerOptions* o) { o->smoother.strength = std::numeric_limits<double>::infinity(); },
       "smoothing strength"},
      {[](TrackerOptions* o) { o->smoother.accel_sigma_rad = 1e300; }, "accel sigmas"},
      {[](TrackerOptions* o) { o->smoother.accel_sigma_m = 1e-9; }, "accel sigmas"},
  };
  for (const auto& c : cases) {
    TrackerOptions bad;
    c.set(&bad);
    CHECK_FALSE(bad.Check(&why));
    INFO(why);
    CHECK(why.find(c.named) != std::string::npos);
  }
}

TEST_CASE("tracker/a_frame_whose_solve_is_not_finite_is_lost_never_ok", "[tracker][solve]") {
  const Short s = RenderShort("non_finite", 3);
  auto source = OpenFramesFolder(s.dir.string());
  cv::Mat grey;
  REQUIRE(source->Next(&grey));
  Tracker tracker(DefaultModelForTests(), source->camera(), TrackerOptions());
  tracker.Initialize(grey, s.motion.initial_pose);
  REQUIRE(source->Next(&grey));
  const FrameSummary good = tracker.Track(grey);
  REQUIRE(good.status == TrackStatus::kOk);
  const DofVector before = tracker.pose();
  // A frame of NaNs where the skier is: every row of the solve is non-finite.
  REQUIRE(source->Next(&grey));
  cv::Mat poisoned;
  grey.convertTo(poisoned, CV_32F);
  poisoned(cv::Rect(200, 0, 240, 480)).setTo(std::numeric_limits<float>::quiet_NaN());
  const FrameSummary bad = tracker.Track(poisoned);
  CHECK(bad.status == TrackStatus::kLost);
  CHECK(bad.message.find("non-finite") != std::string::npos);
  // The pose stays the last accepted (finite) one.
  CHECK(tracker.pose().allFinite());
  CHECK((tracker.pose() - before).cwiseAbs().maxCoeff() < 0.5);
}

TEST_CASE("tracker/cost_tolerance_out_of_range_is_refused", "[tracker][solve]") {
  TrackerOptions options;
  options.cost_tolerance = -0.1;
  std::string why;
  CHECK_FALSE(options.Check(&why));
  CHECK(why.find("cost_tolerance") != std::string::npos);
}

TEST_CASE("tracker/the_true_first_pose_agrees_with_the_silhouette_in_every_frame",
          "[tracker][foreground]") {
  // 30 frames: the skier must leave most pixels free in the frames the background comes from.
  const Short s = RenderShort("silhouette_true", 30);
  auto source = OpenFramesFolder(s.dir.string());
  const TrackResult result =
      TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, TrackerOptions());
  REQUIRE_FALSE(result.lost);
  for (const FrameSummary& frame : result.frames) {
    INFO("frame " << frame.frame << ": " << frame.message);
    CHECK(frame.status == TrackStatus::kOk);
    REQUIRE(frame.silhouette_measured);
    CHECK(frame.silhouette_iou > 0.75);
    CHECK(frame.worst_part_foreground > 0.7);
  }
  const std::string csv = DiagnosticsCsv(result.frames);
  CHECK(csv.find(",silhouette_iou,worst_part_foreground,worst_part,") != std::string::npos);
}

TEST_CASE("tracker/a_hand_fit_15_cm_off_sideways_with_a_knee_off_is_refused",
          "[tracker][foreground]") {
  const Short s = RenderShort("silhouette_off", 12);
  DofVector off = s.motion.initial_pose;
  off[DofIndexOrDie("trunk.ty")] += 0.15;
  off[DofIndexOrDie("r_lower_leg.ry")] += 0.3;
  auto source = OpenFramesFolder(s.dir.string());
  CHECK_THROWS_WITH(TrackFrames(DefaultModelForTests(), source.get(), off, TrackerOptions()),
                    Catch::Contains("does not agree with the first frame's foreground"));
  // A clip too short for a background: not refused, and frame 0 says the silhouette is unchecked.
  const Short four = RenderShort("silhouette_four", 4);
  auto short_clip = OpenFramesFolder(four.dir.string());
  const TrackResult unchecked =
      TrackFrames(DefaultModelForTests(), short_clip.get(), off, TrackerOptions());
  CHECK_FALSE(unchecked.frames.front().silhouette_measured);
  CHECK(unchecked.frames.front().message.find("silhouette not checked: 4 frames are too few") !=
        std::string::npos);
  // Without the foreground nothing can tell: the track runs (the old behaviour, on request).
  TrackerOptions blind;
  blind.use_foreground = false;
  auto again = OpenFramesFolder(s.dir.string());
  const TrackResult result = TrackFrames(DefaultModelForTests(), again.get(), off, blind);
  CHECK_FALSE(result.frames.front().silhouette_measured);
}

TEST_CASE("tracker/frames_that_disagree_with_the_silhouette_are_weak_then_lost",
          "[tracker][foreground]") {
  const Short s = RenderShort("silhouette_run", 8);
  // A wrong background, the sky's grey everywhere: the snow is then foreground too, and the model
  // (tracked right) never agrees with it.
  const fs::path sky = s.dir / "sky.png";
  cv::imwrite(sky.string(), cv::Mat(480, 640, CV_8U, cv::Scalar(90)));
  TrackerOptions options;
  options.foreground.background_image = sky.string();
  options.refuse_initial_iou = 0;
  options.lost_after_weak_frames = 3;
  auto source = OpenFramesFolder(s.dir.string());
  const TrackResult result =
      TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, options);
  REQUIRE(result.frames.size() == 3);
  CHECK(result.frames[0].status == TrackStatus::kWeak);
  CHECK(result.frames[1].status == TrackStatus::kWeak);
  CHECK(result.frames[1].message.find("disagrees with the silhouette") != std::string::npos);
  CHECK(result.frames[2].status == TrackStatus::kLost);
  CHECK(result.lost);
  CHECK(result.message.find("disagreed with the silhouette for 3 frames") != std::string::npos);
  // A supplied background of the wrong size is refused by name.
  const fs::path small = s.dir / "small.png";
  cv::imwrite(small.string(), cv::Mat(10, 10, CV_8U, cv::Scalar(0)));
  options.foreground.background_image = small.string();
  auto again = OpenFramesFolder(s.dir.string());
  CHECK_THROWS_WITH(
      TrackFrames(DefaultModelForTests(), again.get(), s.motion.initial_pose, options),
      Catch::Contains("small.png") && Catch::Contains("10x10"));
}

TEST_CASE("tracker/refining_a_hand_fit_off_sideways_against_the_silhouette_pulls_it_back",
          "[tracker][foreground]") {
  const Short s = RenderShort("region_pull", 30);
  DofVector off = s.motion.initial_pose;
  const int ty = DofIndexOrDie("trunk.ty");
  off[ty] += 0.05;  // 5 cm: 4 px at 20 m, the frame-0 IoU still above the refusal
  auto last_error = [&](bool refine) {
    TrackerOptions options;
    options.refine_initial_pose = refine;
    options.lost_after_weak_frames = 0;  // run to the end either way
    auto source = OpenFramesFolder(s.dir.string());
    const TrackResult result = TrackFrames(DefaultModelForTests(), source.get(), off, options);
    const int n = result.raw.num_frames();
    REQUIRE(n == 30);
    return std::abs(result.raw.values(n - 1, ty) - s.motion.position.values(n - 1, ty));
  };
  const double without = last_error(false), with = last_error(true);
  INFO("pelvis lateral error at the last frame: " << without << " m unrefined, " << with
                                                  << " m refined");
  CHECK(without > 0.03);  // brightness alone keeps the error the hand fit baked into the anchor
  CHECK(with < 0.5 * without);
}

TEST_CASE("tracker/standard_errors_read_back_from_diagnostics_csv", "[tracker]") {
  std::vector<FrameSummary> frames(3);
  for (int i = 0; i < 3; ++i) {
    frames[i].frame = i;
    frames[i].message = i == 1 ? "a message, with a comma" : "";
    for (int d = 0; d < kNumDofs; ++d) frames[i].standard_error[d] = 0.001 * (i + 1) + 1e-5 * d;
  }
  const fs::path file = FreshTestDir("standard_errors") / "diagnostics.csv";
  WriteFileAtomically(file, DiagnosticsCsv(frames));
  const Eigen::MatrixXd read = ReadStandardErrors(file.string(), 3);
  CHECK((read - StandardErrors(frames, 3)).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(read(2, 21) == Approx(0.003 + 21e-5).margin(1e-10));
  CHECK_THROWS_WITH(ReadStandardErrors(file.string(), 4), Catch::Contains("line 5"));
  WriteFileAtomically(file, "frame,se.trunk.tx\n0,0\n");
  CHECK_THROWS_WITH(ReadStandardErrors(file.string(), 1), Catch::Contains("no column se.trunk.ty"));
  fs::remove(file);
}

TEST_CASE("tracker/brightness_change_reads_back_from_diagnostics_csv_and_a_bad_one_is_refused",
          "[tracker]") {
  // Ten frames: part 3 darker by 1..10% (frame i by i%), and one frame with no part measured.
  std::vector<FrameSummary> frames(11);
  for (int i = 0; i < 11; ++i) {
    frames[i].frame = i;
    frames[i].brightness_change_part = i == 0 ? -1 : 3;
    frames[i].brightness_change = i == 0 ? 0 : -0.01 * i;
  }
  const BrightnessChangeSummary summary = SummarizeBrightnessChange(frames);
  CHECK(summary.recorded);
  CHECK(summary.frames == 11);
  CHECK(summary.frames_measured == 10);
  CHECK(summary.p90_abs == Approx(0.09).margin(1e-12));  // nearest rank: the 9th of 10
  CHECK(summary.largest == Approx(-0.10).margin(1e-12));
  CHECK(summary.largest_frame == 10);
  CHECK(summary.largest_part == std::string(kPartNames[3]));
  const fs::path dir = FreshTestDir("brightness_change");
  const fs::path file = dir / "diagnostics.csv";
  WriteFileAtomically(file, DiagnosticsCsv(frames));
  const BrightnessChangeSummary read = ReadBrightnessChange(file.string());
  CHECK(read.recorded);
  CHECK(read.frames_measured == 10);
  CHECK(read.p90_abs == Approx(summary.p90_abs).margin(1e-9));
  CHECK(read.largest_frame == 10);
  CHECK(read.largest_part == summary.largest_part);
  // A file from before the column: not recorded, not refused.
  WriteFileAtomically(file, "frame,status\n0,ok\n");
  CHECK_FALSE(ReadBrightnessChange(file.string()).recorded);
  WriteFileAtomically(file, "frame,brightness_change,brightness_change_part\n0,nan,trunk\n");
  CHECK_THROWS_WITH(ReadBrightnessChange(file.string()),
                    Catch::Contains("line 2") && Catch::Contains("brightness_change 'nan'"));
  WriteFileAtomically(file, "frame,brightness_change,brightness_change_part\n0,0.1,tail\n");
  CHECK_THROWS_WITH(ReadBrightnessChange(file.string()), Catch::Contains("'tail' is no part"));
  fs::remove_all(dir);
}

TEST_CASE("tracker/the_silhouette_says_which_dofs_of_the_hand_fit_it_cannot_check",
          "[tracker][foreground]") {
  // The paper's frontal view: the skier comes toward the camera. Knee flexion and the pelvis's
  // distance move the body along the line of sight and hardly change its outline; the pelvis's
  // height, lateral place and the trunk's lateral lean do. (Measured here: knee 11 deg, depth
  // 30 cm, edging 4 deg, lean 2.4 deg, height 1.8 cm.)
  const Short s = RenderShort("silhouette_se", 30);
  auto frame0 = [&](const DofVector& pose) {
    auto source = OpenFramesFolder(s.dir.string());
    TrackerOptions options;
    options.lost_after_weak_frames = 0;
    return TrackFrames(DefaultModelForTests(), source.get(), pose, options).frames.front();
  };
  const FrameSummary truth = frame0(s.motion.initial_pose);
  REQUIRE(truth.silhouette_se_measured);
  auto se = [&](const char* dof) { return truth.silhouette_standard_error[DofIndexOrDie(dof)]; };
  auto undetermined = [&](const char* dof) {
    const std::vector<int>& u = truth.undetermined_dofs;
    return std::find(u.begin(), u.end(), DofIndexOrDie(dof)) != u.end();
  };
  INFO("standard errors: knee " << se("r_lower_leg.ry") << " rad, depth " << se("trunk.tx")
                                << " m, edging " << se("r_upper_leg.rx") << " rad, height "
                                << se("trunk.tz") << " m");
  CHECK(undetermined("r_lower_leg.ry"));
  CHECK(undetermined("trunk.tx"));
  CHECK_FALSE(undetermined("trunk.rx"));
  CHECK(se("r_upper_leg.rx") < 0.5 * se("r_lower_leg.ry"));
  CHECK_FALSE(undetermined("trunk.ty"));
  CHECK_FALSE(undetermined("trunk.tz"));
  CHECK(truth.message.find("not determined by the silhouette") != std::string::npos);
  CHECK(truth.message.find("r_lower_leg.ry ±" +
                           DofValueText(DofIndexOrDie("r_lower_leg.ry"), se("r_lower_leg.ry"))) !=
        std::string::npos);
  // What the standard errors claim, seen in the silhouette itself: the same 8 deg costs the knee
  // (standard error 11 deg) much less IoU than edging (4 deg).
  const double step = 8 * M_PI / 180;
  DofVector knee = s.motion.initial_pose, edging = s.motion.initial_pose;
  knee[DofIndexOrDie("r_lower_leg.ry")] += step;
  edging[DofIndexOrDie("r_upper_leg.rx")] += step;
  const double knee_drop = truth.silhouette_iou - frame0(knee).silhouette_iou;
  const double edging_drop = truth.silhouette_iou - frame0(edging).silhouette_iou;
  INFO("IoU " << truth.silhouette_iou << ": 8 deg of knee costs " << knee_drop << ", of edging "
              << edging_drop);
  CHECK(knee_drop < 0.5 * edging_drop);
}

TEST_CASE("tracker/undetermined_dofs_are_written_with_their_standard_error_in_deg_or_cm",
          "[tracker]") {
  CHECK(DofValueText(DofIndexOrDie("trunk.tx"), 0.2234) == "22.3 cm");
  CHECK(DofValueText(DofIndexOrDie("r_lower_leg.ry"), M_PI / 18) == "10.0 deg");
  CHECK(DofValueText(DofIndexOrDie("trunk.rz"), -0.01) == "-0.6 deg");
  FrameSummary frame;
  frame.undetermined_dofs = {DofIndexOrDie("trunk.tx"), DofIndexOrDie("l_lower_leg.ry")};
  frame.silhouette_standard_error[DofIndexOrDie("trunk.tx")] = 0.22;
  frame.silhouette_standard_error[DofIndexOrDie("l_lower_leg.ry")] = 0.1745;
  CHECK(UndeterminedDofsText(frame).empty());  // not measured: nothing to say
  frame.silhouette_se_measured = true;
  CHECK(UndeterminedDofsText(frame) == " trunk.tx ±22.0 cm l_lower_leg.ry ±10.0 deg");
  frame.undetermined_dofs.clear();
  CHECK(UndeterminedDofsText(frame).empty());
}

TEST_CASE("tracker/refinement_brings_back_a_limb_the_silhouette_misses", "[tracker][foreground]") {
  // The right arm of the hand fit swung 0.5 rad (29 deg) out to the side: it lies on the snow,
  // beyond the region term's reach of a few pixels. The limb search puts it back on the skier.
  const Short s = RenderShort("limb_search", 30);
  const int arm = DofIndexOrDie("r_upper_arm.rx");
  DofVector off = s.motion.initial_pose;
  off[arm] -= 0.5;
  auto source = OpenFramesFolder(s.dir.string());
  cv::Mat grey;
  REQUIRE(source->Next(&grey));
  Tracker tracker(DefaultModelForTests(), source->camera(), TrackerOptions());
  tracker.SetBackground(EstimateBackground(source->ReopenWholeClip().get(), ForegroundOptions()));
  const PoseRefinement refined = tracker.RefinePose(grey, off);
  INFO("IoU " << refined.before.silhouette_iou << " -> " << refined.after.silhouette_iou
              << "; worst part " << refined.before.worst_part_foreground << " -> "
              << refined.after.worst_part_foreground << "; arm error "
              << refined.pose[arm] - s.motion.initial_pose[arm] << " rad");
  CHECK(refined.before.worst_part_foreground < 0.3);  // the arm is off the skier ...
  CHECK(refined.after.worst_part_foreground > 0.6);   // ... and back on it
  CHECK(refined.after.silhouette_iou > refined.before.silhouette_iou + 0.02);
  CHECK(std::abs(refined.pose[arm] - s.motion.initial_pose[arm]) < 0.1);
}

TEST_CASE("tracker/a_track_lost_by_its_silhouette_is_reacquired_and_says_so",
          "[tracker][foreground]") {
  // The same arm off at the hand fit, not refined: its frames disagree with the silhouette, and
  // the 5th in a row is lost. Re-acquired against that frame's silhouette, the track goes on.
  const Short s = RenderShort("reacquire", 30);
  const int arm = DofIndexOrDie("r_upper_arm.rx");
  DofVector off = s.motion.initial_pose;
  off[arm] -= 0.5;
  auto track = [&](int max_reacquisitions) {
    TrackerOptions options;
    options.lost_after_weak_frames = 5;
    options.max_reacquisitions = max_reacquisitions;
    auto source = OpenFramesFolder(s.dir.string());
    return TrackFrames(DefaultModelForTests(), source.get(), off, options);
  };
  const TrackResult stops = track(0);
  CHECK(stops.lost);
  CHECK(stops.frames.back().frame == 4);
  const TrackResult goes_on = track(3);
  REQUIRE_FALSE(goes_on.lost);
  REQUIRE(goes_on.frames.size() == 30);
  const FrameSummary& again = goes_on.frames[4];
  INFO(again.message);
  CHECK(again.reacquired);
  CHECK(again.status == TrackStatus::kWeak);
  CHECK(again.message.find("re-acquired: the track was lost (the model has disagreed with the "
                           "silhouette for 5 frames") != std::string::npos);
  CHECK(again.message.find("r_upper_arm.rx") != std::string::npos);  // what moved
  int reacquired = 0, ok_after = 0;
  for (const FrameSummary& frame : goes_on.frames) reacquired += frame.reacquired;
  for (size_t i = 5; i < goes_on.frames.size(); ++i)
    ok_after += goes_on.frames[i].status == TrackStatus::kOk;
  CHECK(reacquired == 1);
  CHECK(ok_after == 25);
  const int last = goes_on.raw.num_frames() - 1;
  // Re-acquisition refines from the lost pose under the refinement's prior, which holds part of
  // the 0.5 rad error back: 8.5 deg is left from frame 4 to the end (0.4 deg of it at frame 4 when
  // the synthetic skier stood 8 cm in the snow, drifting to 3.8 deg). The frames after it may read
  // "ok" only with every joint within the 10 deg that issue #10's confidence rule allows.
  const double arm_error =
      std::abs(goes_on.raw.values(last, arm) - s.motion.position.values(last, arm));
  CHECK(arm_error < 10 * M_PI / 180);
}

TEST_CASE("tracker/a_refinement_that_moves_the_checked_angles_far_says_the_rest_is_suspect",
          "[tracker][foreground]") {
  // A longer lens (the skier 1.5x larger) than the default: at the default one, 2 or 3 angles are
  // checked (arm abduction's standard error 3-4 deg against the 3.3 deg threshold), and this test
  // is about how far the checked ones move, not about that threshold.
  const Short s = RenderShort("hand_fit_error", 30, RenderOptions(), 1.5);
  auto source = OpenFramesFolder(s.dir.string());
  cv::Mat grey;
  REQUIRE(source->Next(&grey));
  Tracker tracker(DefaultModelForTests(), source->camera(), TrackerOptions());
  tracker.SetBackground(EstimateBackground(source->ReopenWholeClip().get(), ForegroundOptions()));
  // From the true pose the refinement moves the checked angles by the foreground's bias only.
  const PoseRefinement good = tracker.RefinePose(grey, s.motion.initial_pose);
  INFO("from the truth: " << good.after.message << UndeterminedDofsText(good.after));
  REQUIRE(good.after.hand_fit_error_measured);
  INFO("from the truth: " << good.after.hand_fit_error_rms_rad * 180 / M_PI << " deg RMS");
  CHECK(good.after.hand_fit_error_rms_rad < 0.5 * TrackerOptions().undetermined_se_rad);
  CHECK(good.after.status == TrackStatus::kOk);
  // Both arms' abduction 15 deg off (determined angles): their moves are the error, and the
  // undetermined angles are said to be likely as far off.
  DofVector off = s.motion.initial_pose;
  off[DofIndexOrDie("r_upper_arm.rx")] -= 0.26;
  off[DofIndexOrDie("l_upper_arm.rx")] += 0.26;
  const PoseRefinement bad = tracker.RefinePose(grey, off);
  REQUIRE(bad.after.hand_fit_error_measured);
  INFO("from the arms off: " << bad.after.hand_fit_error_rms_rad * 180 / M_PI
                             << " deg RMS: " << bad.after.message);
  CHECK(bad.after.hand_fit_error_rms_rad > TrackerOptions().undetermined_se_rad);
  CHECK(bad.after.status == TrackStatus::kWeak);
  CHECK(bad.after.message.find("likely off as far or further") != std::string::npos);
}

TEST_CASE("tracker/a_refined_hand_fit_that_too_few_angles_check_is_weak", "[tracker][foreground]") {
  const Short s = RenderShort("hand_fit_unchecked", 30);
  auto source = OpenFramesFolder(s.dir.string());
  cv::Mat grey;
  REQUIRE(source->Next(&grey));
  Tracker tracker(DefaultModelForTests(), source->camera(), TrackerOptions());
  tracker.SetBackground(EstimateBackground(source->ReopenWholeClip().get(), ForegroundOptions()));
  // Frames this noisy widen the robust scales until the silhouette pins almost no joint angle:
  // the refinement cannot tell how far off the hand fit is, so frame 0 must not read as checked.
  cv::Mat noise(grey.size(), CV_16S);
  cv::theRNG().state = 7;
  cv::randn(noise, 0, 60);
  cv::Mat noisy;
  grey.convertTo(noisy, CV_16S);
  noisy += noise;
  noisy.convertTo(noisy, CV_8U);
  const PoseRefinement refined = tracker.RefinePose(noisy, s.motion.initial_pose);
  INFO(refined.after.message);
  CHECK(refined.after.undetermined_dofs.size() > 16);
  CHECK_FALSE(refined.after.hand_fit_error_measured);
  CHECK(refined.after.status == TrackStatus::kWeak);
  CHECK(refined.after.message.find("cannot be told, so nothing vouches for it") !=
        std::string::npos);
}

TEST_CASE("tracker/frames_not_ok_are_counted_from_diagnostics_csv_and_a_bad_status_is_refused",
          "[tracker]") {
  const fs::path dir = FreshTestDir("frames_not_ok");
  const fs::path good = dir / "diagnostics.csv", bad = dir / "bad.csv", none = dir / "none.csv";
  std::ofstream(good) << "frame,t,status,message\n0,0,ok,x\n1,0.03,weak,y\n2,0.07,ok,\n"
                      << "3,0.1,lost,z\n";
  std::ofstream(bad) << "frame,t,status,message\n0,0,ok,x\n1,0.03,fine,y\n";
  std::ofstream(none) << "frame,t,message\n0,0,x\n";
  CHECK(CountFramesNotOk(good.string()) == 2);
  const FrameStatusCounts counts = CountFrameStatuses(good.string());
  CHECK(counts.weak == 1);
  CHECK(counts.lost == 1);
  CHECK(counts.first_lost_frame == 3);
  CHECK(counts.first_lost_line == 5);
  CHECK_THROWS_WITH(CountFramesNotOk(bad.string()), Catch::Contains(bad.string()) &&
                                                        Catch::Contains("line 3") &&
                                                        Catch::Contains("'fine'"));
  CHECK_THROWS_WITH(CountFramesNotOk(none.string()), Catch::Contains("no column status"));
  fs::remove_all(dir);
}

TEST_CASE("tracker/a_track_does_not_depend_on_which_way_the_world_x_axis_points",
          "[tracker][solve]") {
  // The same frames, described in a world frame turned by theta about its vertical: camera.json
  // and the first pose turned with it. The track must be the same track, turned.
  const Short s = RenderShort("turned_world", 30);
  const double theta = 0.5;  // radians; the default skier's heading stays within its limit
  const Eigen::Isometry3d turned_from_world(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  const fs::path turned_dir = s.dir.string() + "_turned";
  fs::remove_all(turned_dir);
  fs::copy(s.dir, turned_dir, fs::copy_options::recursive);
  Camera camera = ReadCameraJson((s.dir / "camera.json").string());
  camera.cam_from_world = camera.cam_from_world * turned_from_world.inverse();
  WriteFileAtomically(turned_dir / "camera.json", CameraToJson(camera));
  auto turn_pose = [&](const DofVector& q) {
    DofVector turned = q;
    const Eigen::Vector3d position = turned_from_world * Eigen::Vector3d(q[0], q[1], q[2]);
    for (int c = 0; c < 3; ++c) turned[c] = position[c];
    turned[DofIndexOrDie("trunk.rz")] += theta;
    return turned;
  };

  auto source = OpenFramesFolder(s.dir.string());
  const TrackResult track =
      TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, TrackerOptions());
  auto turned_source = OpenFramesFolder(turned_dir.string());
  const TrackResult turned_track = TrackFrames(DefaultModelForTests(), turned_source.get(),
                                               turn_pose(s.motion.initial_pose), TrackerOptions());
  REQUIRE_FALSE(track.lost);
  REQUIRE_FALSE(turned_track.lost);
  REQUIRE(turned_track.raw.num_frames() == track.raw.num_frames());
  double worst_rad = 0, worst_m = 0;
  for (int f = 0; f < track.raw.num_frames(); ++f) {
    const DofVector q = track.raw.values.row(f).transpose();
    const DofVector turned = turned_track.raw.values.row(f).transpose();
    const DofVector expected = turn_pose(q);
    for (int d = 0; d < kNumDofs; ++d) {
      double& worst = IsTranslationDof(d) ? worst_m : worst_rad;
      worst = std::max(worst, std::abs(turned[d] - expected[d]));
    }
  }
  // Measured: 1.7e-5 rad and 1.1e-5 m (the renderer's rounding); with diag(A) damping of
  // trunk.tx and trunk.ty, 4.0e-3 rad and 1.6 cm.
  CHECK(worst_rad <= 2e-4);
  CHECK(worst_m <= 2e-4);
  fs::remove_all(turned_dir);
}

TEST_CASE("tracker/a_suit_too_plain_to_hold_the_unseen_dofs_makes_frame_0_weak", "[tracker]") {
  // The default skier's suit (texture SD 40 grey) and the same skier in a plain one (5 grey), from
  // the true first pose. The texture is measured on the first-frame templates, whatever the
  // background: TrackerOptions::plain_texture_std_grey (10) sits between the plain suits that
  // drift unseen (4 and 8 grey measured at contrast 5 and 10) and those that hold (12 and more).
  RenderOptions plain;
  plain.body_texture.contrast_grey = 5;
  for (const bool is_plain : {false, true}) {
    INFO("plain: " << is_plain);
    const Short s = RenderShort(is_plain ? "plain_suit" : "textured_suit", 12,
                                is_plain ? plain : RenderOptions());
    auto source = OpenFramesFolder(s.dir.string());
    const TrackResult result =
        TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, TrackerOptions());
    REQUIRE_FALSE(result.lost);
    const FrameSummary& first = result.frames[0];
    INFO(first.message);
    REQUIRE(first.texture_measured);
    CHECK(first.texture_plain == is_plain);
    if (is_plain) {
      CHECK(first.texture_std_grey < 6);  // the suit's 5 grey, a little less after rendering
      CHECK(first.status == TrackStatus::kWeak);
      CHECK(first.message.find("the suit is too plain") != std::string::npos);
    } else {
      CHECK(first.texture_std_grey > 20);
      CHECK(first.status == TrackStatus::kOk);
    }
    // Only frame 0 says so: the later frames are judged as before.
    CHECK(result.frames[1].message.find("too plain") == std::string::npos);
  }
  // Turned off, the plain suit's frame 0 is judged as before.
  TrackerOptions never;
  never.plain_texture_std_grey = 0;
  const Short s = RenderShort("plain_suit_unjudged", 12, plain);
  auto source = OpenFramesFolder(s.dir.string());
  const TrackResult result =
      TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, never);
  REQUIRE_FALSE(result.lost);
  CHECK_FALSE(result.frames[0].texture_plain);
  CHECK(result.frames[0].status == TrackStatus::kOk);
  std::string why;
  never.plain_texture_std_grey = -1;
  CHECK_FALSE(never.Check(&why));
  CHECK(why.find("plain_texture_std_grey") != std::string::npos);
}

TEST_CASE("tracker/a_fixed_dof_stays_at_the_first_pose_and_the_rest_still_track", "[tracker]") {
  // TrackerOptions::fixed_dofs: a DOF the clip cannot show is held at the hand fit's value by
  // every solve (and the limb search), exactly; the others are tracked as before.
  const Short s = RenderShort("fixed_dofs", 12);
  const int elbow = DofIndexOrDie("r_lower_arm.ry");
  const int knee = DofIndexOrDie("l_lower_leg.ry");
  TrackerOptions options;
  options.fixed_dofs[elbow] = true;
  options.search_limbs_each_frame = true;
  auto source = OpenFramesFolder(s.dir.string());
  const TrackResult result =
      TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, options);
  REQUIRE_FALSE(result.lost);
  REQUIRE(result.raw.num_frames() == 12);
  double knee_moved = 0, knee_error = 0;
  for (int i = 0; i < result.raw.num_frames(); ++i) {
    CHECK(result.raw.values(i, elbow) == s.motion.initial_pose[elbow]);
    knee_moved =
        std::max(knee_moved, std::abs(result.raw.values(i, knee) - result.raw.values(0, knee)));
    knee_error = std::max(knee_error,
                          std::abs(result.raw.values(i, knee) - s.motion.position.values(i, knee)));
  }
  INFO("knee moved " << knee_moved << " rad, worst error " << knee_error << " rad");
  CHECK(knee_moved > 0.01);
  CHECK(knee_error < 2 * M_PI / 180);
}

TEST_CASE("tracker/searching_limbs_each_frame_brings_back_a_limb_the_solve_left_off",
          "[tracker][foreground]") {
  // The hand fit's right arm 0.5 rad out, on the snow, not refined: without the search its frames
  // disagree with the silhouette and the 5th in a row is lost (no re-acquisition); with
  // TrackerOptions::search_limbs_each_frame frame 1's search puts it back and the track goes on,
  // past the frame where it was lost without (10 frames; the search draws only the limb).
  const Short s = RenderShort("limb_search_each_frame", 10);
  const int arm = DofIndexOrDie("r_upper_arm.rx");
  DofVector off = s.motion.initial_pose;
  off[arm] -= 0.5;
  auto track = [&](bool search) {
    TrackerOptions options;
    options.lost_after_weak_frames = 5;
    options.max_reacquisitions = 0;
    options.search_limbs_each_frame = search;
    auto source = OpenFramesFolder(s.dir.string());
    return TrackFrames(DefaultModelForTests(), source.get(), off, options);
  };
  CHECK(track(false).lost);
  const TrackResult searched = track(true);
  REQUIRE_FALSE(searched.lost);
  REQUIRE(searched.frames.size() == 10);
  INFO(searched.frames[1].message);
  CHECK(searched.frames[1].message.find("searched back onto it") != std::string::npos);
  // Put back by its outline alone: the frame is weak, not ok.
  CHECK(searched.frames[1].status == TrackStatus::kWeak);
  // After it every frame agrees with the silhouette, by the solve alone ("ok") or after another
  // search (weak, saying so); none disagrees.
  int ok_after = 0, searched_after = 0;
  for (size_t i = 2; i < searched.frames.size(); ++i) {
    const FrameSummary& frame = searched.frames[i];
    const bool by_search = frame.message.find("searched back onto it") != std::string::npos;
    ok_after += frame.status == TrackStatus::kOk && !by_search;
    searched_after += frame.status == TrackStatus::kWeak && by_search &&
                      frame.message.find("disagrees") == std::string::npos;
  }
  INFO("frames 2-9: " << ok_after << " ok, " << searched_after << " weak after a search");
  CHECK(ok_after + searched_after == 8);
  // The search moves the previous pose with the limb: without that the 0.5 rad correction was
  // carried on as a velocity and the arm swung 0.6 rad into the trunk (on foreground, so "ok").
  const int last = searched.raw.num_frames() - 1;
  CHECK(std::abs(searched.raw.values(1, arm) - s.motion.position.values(1, arm)) < 0.15);
  CHECK(std::abs(searched.raw.values(last, arm) - s.motion.position.values(last, arm)) <
        10 * M_PI / 180);
}

TEST_CASE("tracker/options_not_as_calibrated_names_each_option_that_changes_a_track", "[tracker]") {
  CHECK(OptionsNotAsCalibrated(TrackerOptions()).empty());
  TrackerOptions options;
  options.backend = options.backend == GlBackend::kEgl ? GlBackend::kOsMesa : GlBackend::kEgl;
  options.max_reacquisitions = 0;
  CHECK(OptionsNotAsCalibrated(options).empty());  // the same pixels; a re-acquired track is weak
  options.region_weight = 4;
  options.fixed_dofs[*DofIndex("r_lower_leg.ry")] = true;
  options.SetShadingOrderOrOff(2);
  options.smoother.strength = 2;
  const std::vector<std::string> differ = OptionsNotAsCalibrated(options);
  const std::vector<std::string> expected = {"region_weight 4", "shading 2",
                                             "fixed_dofs r_lower_leg.ry", "smoother.strength 2"};
  CHECK(differ == expected);
}

TEST_CASE("tracker/rechecking_occlusion_drops_points_a_crossing_leg_hides", "[tracker]") {
  // The knob skier sym4 (scenarios/knobs/symmetry: the left leg lags by 1.2 rad with 40% more
  // amplitude) crosses its lower legs in the image once a period; at 30 fps the left lower leg
  // passes behind the right one around frame 23.
  Scenario scenario = DefaultScenario();
  scenario.asymmetry.phase_lag_rad = 1.2;
  scenario.asymmetry.amplitude_mismatch = 0.4;
  const Short s = RenderShort("crossing", 30, RenderOptions(), 1, scenario);
  const int knee = *DofIndex("l_lower_leg.ry");
  auto track = [&](bool recheck, int* occluded_frames) {
    TrackerOptions options;
    options.recheck_occlusion = recheck;
    auto source = OpenFramesFolder(s.dir.string());
    const TrackResult result =
        TrackFrames(DefaultModelForTests(), source.get(), s.motion.initial_pose, options);
    REQUIRE_FALSE(result.lost);
    *occluded_frames = 0;
    for (const FrameSummary& frame : result.frames) *occluded_frames += frame.occluded_points > 0;
    double worst = 0;  // the left knee's largest error over the crossing, rad
    for (int i = 18; i < 29; ++i)
      worst =
          std::max(worst, std::abs(result.raw.values(i, knee) - s.motion.position.values(i, knee)));
    return worst;
  };
  int off_frames = 0, on_frames = 0;
  const double off = track(false, &off_frames);
  const double on = track(true, &on_frames);
  std::printf(
      "crossing: worst left knee error %.4f rad without the recheck, %.4f with (%d frames)\n", off,
      on, on_frames);
  CHECK(off_frames == 0);   // off, nothing is dropped
  CHECK(on_frames >= 3);    // the crossing hides points on several frames
  CHECK(on < off - 0.004);  // measured 0.035 -> 0.029 rad
}
