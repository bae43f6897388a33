// The output contract end to end (docs/output.md): for every command that writes a folder,
// `--out` pointing at an unrelated folder, the current folder, the input, a file or a full disk
// never loses a byte of what was there, and an interrupt (SIGINT, SIGKILL) at any moment leaves
// the complete old output or the complete new one.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "common/files.h"
#include "common/output_folder.h"
#include "tests/skiskill_process.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// Runs skiskill in `cwd` with a shell fragment of arguments, quietly.
ProcessResult Skiskill(const fs::path& cwd, const std::string& arguments) {
  return RunSkiskill(arguments + " --quiet", cwd);
}

// Every file under `dir` with its bytes.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file())
      files[entry.path().lexically_relative(dir).generic_string()] = ReadFileOrThrow(entry.path());
  }
  return files;
}

// A folder holding a whole skiskill output: a complete marker, every file it lists, nothing else.
bool IsWholeOutput(const fs::path& dir) {
  const std::optional<OutputMarker> marker = ReadOutputMarker(dir);
  return marker && marker->complete && ListOutputFiles(dir) == marker->files;
}

// The staging folders left in `parent` ("" when none), each with what it holds and its marker, so
// that a failure says which state a command left behind.
std::string StagingLeft(const fs::path& parent) {
  std::string left;
  for (const auto& entry : fs::directory_iterator(parent)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".partial-") == std::string::npos && name.find(".old-") == std::string::npos)
      continue;
    left += name + " holds:";
    int shown = 0;
    for (const auto& inside : fs::recursive_directory_iterator(entry.path())) {
      if (++shown > 12) {
        left += " ...";
        break;
      }
      left += " " + inside.path().lexically_relative(entry.path()).string();
    }
    const fs::path marker = entry.path() / kOutputMarkerName;
    left += fs::exists(marker) ? "; marker: " + ReadFileOrThrow(marker) : "; no marker\n";
  }
  return left;
}

// A study folder with a scenario, a two-skier ladder and a sweep over it.
fs::path MakeStudy(const fs::path& root) {
  const fs::path study = root / "study";
  WriteTestFile(study / "short.yaml", "name: short\nduration_s: 0.2\nfps: 15\n");
  WriteTestFile(study / "long.yaml", "name: long\nduration_s: 3.0\nfps: 30\n");
  WriteTestFile(study / "smooth.yaml", "name: smooth\nduration_s: 2.0\nfps: 15\n");
  WriteTestFile(study / "jerky.yaml",
                "name: jerky\nduration_s: 2.0\nfps: 15\njerkiness:\n  hesitation: {depth: 0.8}\n"
                "  extra_harmonics: [{order: 5, amplitude: 0.2}]\n");
  WriteTestFile(study / "ladder.yaml",
                "skiers:\n  - {name: smooth, scenario: smooth.yaml}\n  - {name: jerky, scenario: "
                "jerky.yaml}\n");
  WriteTestFile(study / "sweep.yaml", "ladder: ladder.yaml\ngrid:\n  noise_sigma_grey: [0]\n");
  return study;
}

// Each command, as `skiskill ARGS --out OUT`, reading from the study folder.
struct Command {
  const char* name;
  std::string arguments;
};

std::vector<Command> Commands(const fs::path& study) {
  return {{"render", "render '" + (study / "short.yaml").string() + "'"},
          {"track", "track '" + (study / "clip").string() + "'"},
          {"run", "run '" + (study / "ladder.yaml").string() + "' --no-figures --jobs 1"},
          {"sweep", "sweep '" + (study / "sweep.yaml").string() + "' --no-figures --jobs 1"}};
}

}  // namespace

TEST_CASE(
    "no command writes into a folder that is not its own, the current folder, its input or "
    "a file",
    "[safety]") {
  const fs::path root = FreshTestDir("refusals");
  const fs::path study = MakeStudy(root);
  REQUIRE(
      Skiskill(root, "render '" + (study / "short.yaml").string() + "' --out study/clip").status ==
      0);
  WriteTestFile(root / "unrelated" / "thesis.tex", "years of work");
  WriteTestFile(root / "a_file.txt", "precious");
  fs::create_directories(root / "cwd");
  WriteTestFile(root / "cwd" / "notes.txt", "mine");
  const auto before = Snapshot(root);
  for (const Command& command : Commands(study)) {
    const struct {
      std::string out;
      const char* fragment;
    } outs[] = {
        {"'" + (root / "unrelated").string() + "'", "not a skiskill output folder"},
        {".", "current folder"},
        {"..", "current folder"},
        {"'" + (root / "a_file.txt").string() + "'", "is a file"},
        {"'" + study.string() + "'", "contains the input"},
        {"'" + (study / "clip" / "sub").string() + "'", "lies inside the input"},
    };
    for (const auto& out : outs) {
      // `render` reads short.yaml, not the clip: the clip's sub-folder is an ordinary new folder.
      if (std::string(command.name) != "track" && out.out.find("/clip/sub") != std::string::npos)
        continue;
      const ProcessResult r = Skiskill(root / "cwd", command.arguments + " --out " + out.out);
      INFO(command.name << " --out " << out.out << ": " << r.err);
      CHECK(r.status == 2);
      CHECK(r.err.find(out.fragment) != std::string::npos);
    }
  }
  CHECK(Snapshot(root) == before);
  CHECK(StagingLeft(root) == "");
  CHECK(StagingLeft(study) == "");
  fs::remove_all(root);
}

TEST_CASE("a skier's name is a name, never a path", "[safety]") {
  const fs::path root = FreshTestDir("names");
  const fs::path study = MakeStudy(root);
  WriteTestFile(root / "victim" / "keep.txt", "keep");
  for (const std::string& name : {"/" + (root / "victim").string(), std::string("../../victim"),
                                  std::string(".."), std::string("a b"), std::string("")}) {
    WriteTestFile(study / "bad_ladder.yaml",
                  "skiers:\n  - {name: '" + name + "', scenario: smooth.yaml}\n");
    const ProcessResult r = Skiskill(root, "run study/bad_ladder.yaml --out out --no-figures");
    INFO(name << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find("bad_ladder.yaml") != std::string::npos);
    CHECK(r.err.find("line 2") != std::string::npos);
    CHECK_FALSE(fs::exists(root / "out"));
  }
  CHECK(ReadFileOrThrow(root / "victim" / "keep.txt") == "keep");
  fs::remove_all(root);
}

TEST_CASE("rerunning into its own output is a one-liner, and --force keeps other files",
          "[safety]") {
  const fs::path root = FreshTestDir("rerun");
  const fs::path study = MakeStudy(root);
  const std::string render = "render study/short.yaml --no-ground-truth";
  REQUIRE(Skiskill(root, render + " --out frames").status == 0);
  CHECK(IsWholeOutput(root / "frames"));
  REQUIRE(Skiskill(root, render + " --out frames").status == 0);
  CHECK(IsWholeOutput(root / "frames"));
  WriteTestFile(root / "frames" / "README.txt", "my notes");
  const ProcessResult refused = Skiskill(root, render + " --out frames");
  CHECK(refused.status == 2);
  CHECK(refused.err.find("README.txt") != std::string::npos);
  REQUIRE(Skiskill(root, render + " --out frames --force").status == 0);
  CHECK(ReadFileOrThrow(root / "frames" / "README.txt") == "my notes");
  CHECK(fs::exists(root / "frames" / "frames" / "000000.png"));
  CHECK(StagingLeft(root) == "");
  fs::remove_all(root);
}

TEST_CASE("a full disk fails the command naming the file and keeps the previous output",
          "[safety]") {
  const fs::path root = FreshTestDir("full_disk");
  const fs::path study = MakeStudy(root);
  // A 1 MiB file system of its own, in a private mount namespace (root in CI and here).
  const fs::path disk = root / "disk";
  fs::create_directories(disk);
  const fs::path log = root / "log.txt";
  const std::string exe = SKISKILL_EXE;
  const std::string script =
      "mount -t tmpfs -o size=1m tmpfs '" + disk.string() + "' || exit 77; cd '" + root.string() +
      "'; " + exe +
      " render study/short.yaml --no-ground-truth --quiet --out disk/out 2>/dev/null"
      " || exit 78; cp -r disk/out old_copy; " +
      exe +
      " render study/long.yaml --quiet --out disk/out 2>disk_err.txt; echo \\$? > status.txt; "
      "cp -r disk/out new_copy; ls -a disk > listing.txt";
  const int raw =
      std::system(("unshare -m sh -c \"" + script + "\" >'" + log.string() + "' 2>&1").c_str());
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  if (status == 77 || status == 1) {
    WARN("no private mount namespace here (" << ReadFileOrThrow(log)
                                             << "): the full-disk case is not checked");
    fs::remove_all(root);
    return;
  }
  REQUIRE(status == 0);
  CHECK(ReadFileOrThrow(root / "status.txt") == "1\n");
  const std::string err = ReadFileOrThrow(root / "disk_err.txt");
  INFO(err);
  CHECK(err.find("cannot write") != std::string::npos);
  CHECK(err.find("disk/") != std::string::npos);
  CHECK(Snapshot(root / "new_copy") == Snapshot(root / "old_copy"));
  CHECK(IsWholeOutput(root / "new_copy"));
  CHECK(ReadFileOrThrow(root / "listing.txt") == ".\n..\nout\n");
  fs::remove_all(root);
}

TEST_CASE("an interrupt at any moment leaves the old output or the new one, whole", "[safety]") {
  const fs::path root = FreshTestDir("interrupt");
  const fs::path study = MakeStudy(root);
  REQUIRE(Skiskill(root, "render study/short.yaml --out study/clip").status == 0);
  const struct {
    const char* name;
    std::string first, second;  // the old output, then the new one that is interrupted
  } commands[] = {
      {"render", "render study/short.yaml", "render study/long.yaml"},
      {"track", "track study/clip --no-smooth", "track study/clip"},
      {"run", "run study/ladder.yaml --no-figures --jobs 1 --keep-frames",
       "run study/ladder.yaml --no-figures --jobs 2"},
      {"sweep", "sweep study/sweep.yaml --no-figures", "sweep study/sweep.yaml --no-figures"},
  };
  const std::string exe = SKISKILL_EXE;
  for (const auto& command : commands) {
    const fs::path out = root / (std::string(command.name) + "_out");
    REQUIRE(Skiskill(root, command.first + " --out '" + out.string() + "'").status == 0);
    for (int signal : {SIGINT, SIGKILL}) {
      for (int delay_ms : {30, 150, 400, 900, 1600}) {
        const pid_t child = fork();
        if (child == 0) {
          chdir(root.c_str());
          const std::string line = command.second + " --quiet --out '" + out.string() + "'";
          execl("/bin/sh", "sh", "-c", ("exec " + exe + " " + line + " 2>/dev/null").c_str(),
                static_cast<char*>(nullptr));
          _exit(127);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        kill(child, signal);
        int status = 0;
        waitpid(child, &status, 0);
        INFO(command.name << ", signal " << signal << " after " << delay_ms << " ms");
        REQUIRE(fs::is_directory(out));
        const auto now = Snapshot(out);
        (void)status;
        if (std::string(command.name) != "sweep") CHECK(IsWholeOutput(out));
        if (std::string(command.name) == "sweep") {
          CHECK(ReadOutputMarker(out)->command == "sweep");
          // A sweep's folder is updated file by file: every cell.json is whole or absent.
          for (const auto& [file, bytes] : now) {
            if (file.ends_with("cell.json")) CHECK(bytes.back() == '\n');
          }
        }
        if (signal == SIGINT) CHECK(StagingLeft(root) == "");
      }
    }
    // The next command cleans up what SIGKILL left behind, with no flag.
    const ProcessResult rerun = Skiskill(root, command.first + " --out '" + out.string() + "'");
    INFO(command.name << " after the interrupts: " << rerun.err);
    REQUIRE(rerun.status == 0);
    CHECK(StagingLeft(root) == "");
  }
  fs::remove_all(root);
}
