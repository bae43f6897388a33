// One rule for every error, walked over every subcommand: bad input is exit 2 with a message that
// names the file (or the option) and the line or field, and leaves no output folder; the work is
// never started. A table: adding a case is one line.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/dof.h"
#include "common/files.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

std::string TrajectoryText(int rows) {
  std::string text = "t";
  for (std::string_view name : kDofNames) text += "," + std::string(name);
  text += "\n";
  for (int i = 0; i < rows; ++i) {
    std::ostringstream row;
    row.precision(17);
    row << i / 30.0;
    for (int d = 0; d < kNumDofs; ++d) {
      double v = 0;
      if (kDofNames[d] == "trunk.tz") v = 0.85;
      if (kDofNames[d].ends_with("lower_leg.ry")) v = 0.3;
      row << "," << v;
    }
    text += row.str() + "\n";
  }
  return text;
}

// `text` with the value at data row `row`, column `name` replaced by `value`.
std::string WithValue(std::string text, int row, std::string_view name, const std::string& value) {
  size_t at = 0;
  for (int i = 0; i <= row; ++i) at = text.find('\n', at) + 1;
  for (int c = 0; c < 1 + DofIndexOrDie(name); ++c) at = text.find(',', at) + 1;
  return text.replace(at, text.find_first_of(",\n", at) - at, value);
}

const std::string kLadderPath = std::string(SKISKILL_SOURCE_DIR) + "/scenarios/paper/ladder.yaml";

struct Case {
  const char* name;
  std::map<std::string, std::string> files;  // written into the case's folder first
  std::string arguments;                     // run in the case's folder; OUT is the output path
  std::vector<std::string> fragments;        // each must be in stderr
  int status = 2;
};

std::vector<Case> Cases() {
  const std::string good = TrajectoryText(40);
  const std::string camera =
      R"({"width": 640, "height": 480, "fx": 1600, "fy": 1600, "cx": 319.5, "cy": 239.5, "fps": 30,
 "world_from_cam": {"rotation": [[0, 0, -1], [1, 0, 0], [0, -1, 0]], "translation": [15, 0, 0.9]}})";
  auto camera_with = [&](const std::string& from, const std::string& to) {
    std::string text = camera;
    return text.replace(text.find(from), from.size(), to);
  };
  return {
      // render
      {"render: no input", {}, "render --out OUT", {"SCENARIO.yaml or --trajectory"}},
      {"render: both inputs",
       {{"s.yaml", "name: s\n"}, {"t.csv", good}},
       "render s.yaml --trajectory t.csv --out OUT",
       {"one of them"}},
      {"render: missing scenario", {}, "render nowhere.yaml --out OUT", {"nowhere.yaml"}},
      {"render: YAML syntax",
       {{"s.yaml", "fps: [1\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "line 2", "not valid YAML"}},
      {"render: unknown key",
       {{"s.yaml", "name: s\nfsp: 30\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "line 2", "fsp"}},
      {"render: duplicate key",
       {{"s.yaml", "fps: 30\nname: s\nfps: 60\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "line 3", "duplicate key 'fps'"}},
      {"render: two documents",
       {{"s.yaml", "name: s\n---\nname: t\n"}},
       "render s.yaml --out OUT",
       {"s.yaml"}},
      {"render: fps out of range",
       {{"s.yaml", "fps: 0\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "field fps"}},
      {"render: frame_step 0",
       {{"s.yaml", "degrade: {frame_step: 0}\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "frame_step"}},
      {"render: a number that is a list",
       {{"s.yaml", "duration_s: [1, 2]\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "duration_s"}},
      {"render: camera at its target",
       {{"s.yaml", "render: {camera_position_m: [1, 2, 3], camera_look_at_m: [1, 2, 3]}\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "camera"}},
      {"render: tremor above Nyquist",
       {{"s.yaml", "fps: 30\njerkiness:\n  tremor: {rms_rad: 0.01, low_hz: 10, high_hz: 20}\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "high_hz"}},
      {"render: a name with a newline",
       {{"s.yaml", "name: \"a\\nfps: 60\"\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "field name", "control character"}},
      {"render: past the work budget",
       {{"s.yaml", "duration_s: 600\nfps: 1000\nrender: {width: 8192, height: 8192}\n"}},
       "render s.yaml --out OUT",
       {"s.yaml", "--force"}},
      {"render: trajectory column missing",
       {{"t.csv", "t,trunk.tx\n0,0\n0.1,0\n"}},
       "render --trajectory t.csv --out OUT",
       {"t.csv", "missing column"}},
      {"render: trajectory NaN",
       {{"t.csv", WithValue(good, 3, "trunk.tz", "nan")}},
       "render --trajectory t.csv --out OUT",
       {"t.csv", "line 5", "trunk.tz"}},
      {"render: trajectory 1e200",
       {{"t.csv", WithValue(good, 3, "trunk.rz", "1e200")}},
       "render --trajectory t.csv --out OUT",
       {"t.csv", "line 5", "trunk.rz"}},
      {"render: a good trajectory (the control)",
       {{"t.csv", WithValue(good, 3, "trunk.tx", "0")}},
       "render --trajectory t.csv --out OUT --no-ground-truth",
       {},
       0},
      {"render: trajectory t not increasing",
       {{"t.csv", good.substr(0, good.find('\n', good.find('\n') + 1) + 1) +
                      good.substr(good.find('\n') + 1)}},
       "render --trajectory t.csv --out OUT",
       {"t.csv", "line 3"}},
      {"render: camera width 1e10",
       {{"t.csv", good}, {"c.json", camera_with("\"width\": 640", "\"width\": 1e10")}},
       "render --trajectory t.csv --camera c.json --out OUT",
       {"c.json", "width"}},
      {"render: camera fx 1e300",
       {{"t.csv", good}, {"c.json", camera_with("\"fx\": 1600", "\"fx\": 1e300")}},
       "render --trajectory t.csv --camera c.json --out OUT",
       {"c.json", "fx"}},
      {"render: camera duplicate key",
       {{"t.csv", good}, {"c.json", camera_with("\"fx\": 1600", "\"fx\": 1600, \"fx\": 1000")}},
       "render --trajectory t.csv --camera c.json --out OUT",
       {"c.json", "duplicate"}},
      {"render: camera not orthonormal",
       {{"t.csv", good}, {"c.json", camera_with("[0, 0, -1]", "[0, 0, -2]")}},
       "render --trajectory t.csv --camera c.json --out OUT",
       {"c.json", "rotation"}},
      {"render: a trajectory past the work budget",
       {{"t.csv", TrajectoryText(1600)},
        {"c.json",
         camera_with("\"width\": 640, \"height\": 480", "\"width\": 8192, \"height\": 8192")}},
       "render --trajectory t.csv --camera c.json --out OUT",
       {"t.csv", "--force"}},
      {"render: bad overlay step",
       {{"s.yaml", "name: s\n"}},
       "render s.yaml --out OUT --overlay-every -1",
       {"--overlay-every"}},
      {"render: unknown GL backend",
       {{"s.yaml", "name: s\n"}},
       "render s.yaml --out OUT --backend vulkan",
       {"vulkan"}},
      // track
      {"track: no input", {}, "track nowhere --out OUT", {"nowhere"}},
      {"track: folder without camera.json",
       {{"clip/frames/000000.png", "x"}},
       "track clip --out OUT",
       {"clip", "camera.json"}},
      {"track: missing camera file",
       {{"clip.avi", "not a video"}},
       "track clip.avi --camera /nonexistent/camera.json --out OUT",
       {"/nonexistent/camera.json"}},
      {"track: a file that is not a video",
       {{"clip.avi", "not a video"}, {"camera.json", camera}},
       "track clip.avi --camera camera.json --out OUT",
       {"clip.avi", "cannot open the video"}},
      {"track: unpadded frame names",
       {{"clip/camera.json", camera}, {"clip/frames/0.png", "x"}, {"clip/frames/1.png", "x"}},
       "track clip --out OUT",
       {"clip/frames"}},
      {"track: bad init",
       {{"clip/camera.json", camera}, {"clip/frames/000000.png", "x"}, {"init.csv", "t\n0\n"}},
       "track clip --init init.csv --out OUT",
       {"init.csv"}},
      // Options that would be ignored are refused, naming them.
      {"track: --camera with a frames folder",
       {{"clip/camera.json", camera}, {"clip/frames/000000.png", "x"}, {"other.json", camera}},
       "track clip --camera other.json --out OUT",
       {"other.json", "--camera", "is for a video"}},
      {"track: --init-perturb with --init",
       {{"clip/camera.json", camera}, {"clip/frames/000000.png", "x"}, {"init.csv", good}},
       "track clip --init init.csv --init-perturb 0.1 --out OUT",
       {"--init-perturb", "--init"}},
      {"fit: --port without --serve",
       {{"clip/camera.json", camera}, {"clip/frames/000000.png", "x"}},
       "fit clip --rough 0,0,0 --port 8080 --out OUT",
       {"--port", "--serve"}},
      {"fit: --no-refine with --serve",
       {{"clip/camera.json", camera}, {"clip/frames/000000.png", "x"}},
       "fit clip --rough 0,0,0 --serve --no-refine --out OUT",
       {"--no-refine", "--serve"}},
      {"fit: --stance without --rough",
       {{"clip/camera.json", camera}, {"clip/frames/000000.png", "x"}, {"init.csv", good}},
       "fit clip --init init.csv --stance upright --out OUT",
       {"--stance", "--rough"}},
      {"fit: --camera with a frames folder",
       {{"clip/camera.json", camera}, {"clip/frames/000000.png", "x"}, {"other.json", camera}},
       "fit clip --camera other.json --rough 0,0,0 --out OUT",
       {"other.json", "is for a video"}},
      // evaluate
      {"evaluate: missing velocity file", {}, "evaluate --velocity nowhere.csv", {"nowhere.csv"}},
      {"evaluate: --name first", {}, "evaluate --name a", {"--name"}},
      {"evaluate: absurd position",
       {{"t.csv", WithValue(good, 20, "r_upper_leg.rx", "1e200")}},
       "evaluate --trajectory t.csv",
       {"t.csv", "r_upper_leg.rx"}},
      {"evaluate: bad period", {}, "evaluate --ladder " + kLadderPath + " --period -1", {"period"}},
      {"evaluate: NaN period",
       {},
       "evaluate --ladder " + kLadderPath + " --period nan",
       {"period"}},
      {"evaluate: huge period",
       {},
       "evaluate --ladder " + kLadderPath + " --period 1e9",
       {"period", "86400"}},
      {"evaluate: unknown preset",
       {},
       "evaluate --ladder " + kLadderPath + " --preset best",
       {"best"}},
      {"evaluate: weights file not YAML",
       {{"w.yaml", "alpha: [\n"}},
       "evaluate --ladder " + kLadderPath + " --weights w.yaml",
       {"w.yaml"}},
      // sweep
      {"sweep: a ladder path longer than the system allows",
       {{"s.yaml", "name: s\nladder: " + std::string(300, 'K') + ".yaml\ncells:\n  - {fps: 30}\n"}},
       "sweep s.yaml --out OUT",
       {"s.yaml", "field ladder", "File name too long"}},
      // run
      {"run: missing ladder", {}, "run nowhere.yaml --out OUT", {"nowhere.yaml"}},
      {"run: ladder without skiers",
       {{"l.yaml", "name: x\n"}},
       "run l.yaml --out OUT",
       {"l.yaml", "skiers"}},
      {"run: ladder skier file missing",
       {{"l.yaml", "skiers:\n  - {name: a, scenario: no.yaml}\n"}},
       "run l.yaml --out OUT",
       {"l.yaml", "line 2", "no such file"}},
      {"run: skier name is a path",
       {{"l.yaml", "skiers:\n  - {name: ../x, scenario: s.yaml}\n"}, {"s.yaml", "name: s\n"}},
       "run l.yaml --out OUT",
       {"l.yaml", "line 2", "not allowed"}},
      {"run: expected order item is a map",
       {{"l.yaml", "expected_order: [{a: 1}]\nskiers:\n  - {name: a, scenario: s.yaml}\n"},
        {"s.yaml", "name: s\n"}},
       "run l.yaml --out OUT",
       {"l.yaml", "expected_order"}},
      {"run: unknown check preset",
       {{"l.yaml", "check: [best]\nskiers:\n  - {name: a, scenario: s.yaml}\n"},
        {"s.yaml", "name: s\n"}},
       "run l.yaml --out OUT",
       {"l.yaml", "best"}},
      {"run: unknown tracker setting",
       {{"l.yaml", "tracker: {smooth: true}\nskiers:\n  - {name: a, scenario: s.yaml}\n"},
        {"s.yaml", "name: s\n"}},
       "run l.yaml --out OUT",
       {"l.yaml", "smooth"}},
      {"run: tracker setting not a boolean",
       {{"l.yaml", "tracker: {brightness: 2}\nskiers:\n  - {name: a, scenario: s.yaml}\n"},
        {"s.yaml", "name: s\n"}},
       "run l.yaml --out OUT",
       {"l.yaml", "brightness"}},
      {"run: negative jobs", {}, "run --jobs -3 --out OUT", {"--jobs"}},
      {"run: out is the ladder's folder",
       {{"l.yaml", "skiers:\n  - {name: a, scenario: s.yaml}\n"}, {"s.yaml", "name: s\n"}},
       "run l.yaml --out .",
       {"current folder"}},
      // sweep
      {"sweep: no out",
       {{"w.yaml", "ladder: " + kLadderPath + "\ngrid: {fps: [30]}\n"}},
       "sweep w.yaml",
       {"--out"}},
      {"sweep: unknown factor",
       {{"w.yaml", "ladder: " + kLadderPath + "\ngrid: {noise: [1]}\n"}},
       "sweep w.yaml --out OUT",
       {"w.yaml", "noise_sigma_grey"}},
      {"sweep: factor out of range",
       {{"w.yaml", "ladder: " + kLadderPath + "\ngrid: {jpeg_quality: [1000]}\n"}},
       "sweep w.yaml --out OUT",
       {"w.yaml", "jpeg_quality"}},
      {"sweep: duplicate factor",
       {{"w.yaml", "ladder: " + kLadderPath + "\ngrid:\n  fps: [30]\n  fps: [15]\n"}},
       "sweep w.yaml --out OUT",
       {"w.yaml", "duplicate key 'fps'"}},
      {"sweep: ladder is a sweep",
       {{"w.yaml", "ladder: w.yaml\ngrid: {fps: [30]}\n"}},
       "sweep w.yaml --out OUT",
       {"w.yaml", "not a usable ladder"}},
      {"sweep: shard with trailing text",
       {{"w.yaml", "ladder: " + kLadderPath + "\ngrid: {fps: [30]}\n"}},
       "sweep w.yaml --out OUT --shard 1x/2",
       {"--shard", "1x/2"}},
      {"sweep: shard index past count",
       {{"w.yaml", "ladder: " + kLadderPath + "\ngrid: {fps: [30]}\n"}},
       "sweep w.yaml --out OUT --shard 2/2",
       {"--shard"}},
      {"sweep merge: not a shard",
       {{"w.yaml", "ladder: " + kLadderPath + "\ngrid: {fps: [30]}\n"}, {"shard/x.txt", "x"}},
       "sweep merge w.yaml shard --out OUT",
       {"shard", "not the output folder"}},
      // the program
      {"no subcommand", {}, "", {"subcommand"}},
      {"unknown subcommand", {}, "fly --out OUT", {"subcommand"}},
  };
}

}  // namespace

TEST_CASE("every subcommand answers bad input with exit 2, a message naming it, and no output",
          "[cli]") {
  const fs::path root =
      fs::temp_directory_path() / ("skiskill_bad_input_" + std::to_string(getpid()));
  fs::remove_all(root);
  int tried = 0;
  for (const Case& c : Cases()) {
    const fs::path dir = root / std::to_string(tried++);
    fs::create_directories(dir);
    for (const auto& [name, text] : c.files) {
      fs::create_directories((dir / name).parent_path());
      std::ofstream(dir / name) << text;
    }
    std::string arguments = c.arguments;
    for (size_t at; (at = arguments.find("OUT")) != std::string::npos;)
      arguments.replace(at, 3, "out");
    const std::string command = "cd '" + dir.string() + "' && " + SKISKILL_EXE + " " + arguments +
                                " >stdout.txt 2>stderr.txt";
    const int raw = std::system(command.c_str());
    const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    const std::string err = ReadFileOrThrow(dir / "stderr.txt");
    INFO(c.name << "\n  skiskill " << arguments << "\n  " << err);
    if (c.status == 0) {
      CHECK(status == 0);
      continue;
    }
    CHECK(status == c.status);
    for (const std::string& fragment : c.fragments) CHECK(err.find(fragment) != std::string::npos);
    CHECK(err.find("internal error") == std::string::npos);
    // skiskill's message alone: no library's own log lines before it (OpenCV's video backends
    // each log their failure to open a file that is not a video).
    CHECK(err.find("[ERROR:") == std::string::npos);
    CHECK(err.find("[ WARN:") == std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  WARN(tried << " bad inputs tried across every subcommand");
  fs::remove_all(root);
}
