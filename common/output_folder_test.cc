#include "common/output_folder.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "common/error.h"
#include "common/files.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// Writes `files` through a staged folder into `out` and commits.
void WriteOutput(const fs::path& out, const std::vector<std::string>& files,
                 const std::string& content, bool force = false) {
  StagedDirectory staged(out, {"render", {}, force});
  for (const std::string& file : files) WriteTestFile(staged.path() / file, content);
  staged.Commit();
}

// The message of the InputError that `f` throws ("" when it throws none).
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool NoStagingLeft(const fs::path& parent) {
  for (const auto& entry : fs::directory_iterator(parent)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".partial-") != std::string::npos || name.find(".old-") != std::string::npos)
      return false;
  }
  return true;
}

// A PID that no process has now: a child that has exited and been reaped.
long DeadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

// Forks a child that stages an output of `files` files in `out`, tells the parent it has, and
// then runs `then` (and exits). Returns the child's PID once the staging folder is written.
template <typename Then>
pid_t ForkStaging(const fs::path& out, int files, Then then) {
  int ready[2];
  if (pipe(ready) != 0) throw std::runtime_error("pipe failed");
  const pid_t child = fork();
  if (child == 0) {
    close(ready[0]);
    StagedDirectory staged(out, {"render", {}, false});
    // In folders of 10, many entries beside the marker, so that it is not the last in the
    // folder's order.
    for (int file = 0; file < files; ++file) {
      WriteTestFile(staged.path() / ("f" + std::to_string(file / 10)) / std::to_string(file % 10),
                    "x");
    }
    if (write(ready[1], "r", 1) != 1) _exit(3);
    then(staged.path());
    _exit(0);
  }
  close(ready[1]);
  char byte = 0;
  const bool told = read(ready[0], &byte, 1) == 1;
  close(ready[0]);
  if (!told) throw std::runtime_error("the child died before it staged its output");
  return child;
}

}  // namespace

TEST_CASE("a new output appears only when committed, with a marker listing its files", "[common]") {
  const fs::path dir = FreshTestDir("new");
  const fs::path out = dir / "out";
  try {
    StagedDirectory staged(out, {"render", {}, false});
    WriteTestFile(staged.path() / "a.txt", "half");
    throw std::runtime_error("failure mid-way");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(out));
  CHECK(NoStagingLeft(dir));
  WriteOutput(out, {"a.txt", "frames/000000.png"}, "whole");
  CHECK(ReadFileOrThrow(out / "a.txt") == "whole");
  const std::optional<OutputMarker> marker = ReadOutputMarker(out);
  REQUIRE(marker);
  CHECK(marker->command == "render");
  CHECK(marker->complete);
  CHECK(marker->version == SkiskillVersion());
  CHECK(marker->files == std::vector<std::string>{"a.txt", "frames/000000.png"});
  CHECK(NoStagingLeft(dir));
  fs::remove_all(dir);
}

TEST_CASE("common/the_build_id_is_the_running_binary's_gnu_build_id", "[common]") {
  // What readelf reads from the file of this test program, which links this code statically.
  const std::string id = SkiskillBuildId();
  INFO(id);
  REQUIRE(id.size() == 40);  // --build-id=sha1
  CHECK(id.find_first_not_of("0123456789abcdef") == std::string::npos);
  const std::string command =
      "readelf -n /proc/" + std::to_string(getpid()) + "/exe 2>/dev/null";  // not readelf's own
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string notes;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) notes.append(buffer, n);
  pclose(pipe);
  if (notes.empty()) {
    WARN("readelf is not installed (binutils): the ID's format alone was checked");
  } else {
    CHECK(notes.find("Build ID: " + id) != std::string::npos);
  }
  CHECK(&SkiskillBuildId() == &SkiskillBuildId());  // computed once
}

TEST_CASE("rerunning into skiskill's own output replaces it whole, with no flag", "[common]") {
  const fs::path dir = FreshTestDir("rerun");
  const fs::path out = dir / "out";
  WriteOutput(out, {"a.txt", "old_only.txt", "frames/000001.png"}, "old");
  WriteOutput(out, {"a.txt", "frames/000000.png"}, "new");
  CHECK(ReadFileOrThrow(out / "a.txt") == "new");
  CHECK_FALSE(fs::exists(out / "old_only.txt"));
  CHECK_FALSE(fs::exists(out / "frames/000001.png"));
  CHECK(ReadOutputMarker(out)->files == std::vector<std::string>{"a.txt", "frames/000000.png"});
  CHECK(NoStagingLeft(dir));
  fs::remove_all(dir);
}

TEST_CASE("a folder that holds other files is refused untouched, and --force keeps them",
          "[common]") {
  const fs::path dir = FreshTestDir("foreign");
  const fs::path out = dir / "out";
  WriteTestFile(out / "notes.txt", "mine");
  const std::string message = InputErrorOf([&] { WriteOutput(out, {"a.txt"}, "x"); });
  CHECK(message.find("not a skiskill output folder") != std::string::npos);
  CHECK(message.find("notes.txt") != std::string::npos);
  CHECK(message.find("--force") != std::string::npos);
  CHECK(ReadFileOrThrow(out / "notes.txt") == "mine");
  CHECK_FALSE(fs::exists(out / "a.txt"));

  WriteOutput(out, {"a.txt", "b/c.txt"}, "ours", /*force=*/true);
  CHECK(ReadFileOrThrow(out / "notes.txt") == "mine");
  CHECK(ReadFileOrThrow(out / "b/c.txt") == "ours");
  CHECK(ReadOutputMarker(out)->files == std::vector<std::string>{"a.txt", "b/c.txt"});

  // Marked now, but still holding a file that is not skiskill's: refused again without --force.
  CHECK(InputErrorOf([&] { WriteOutput(out, {"a.txt"}, "x"); }).find("notes.txt") !=
        std::string::npos);
  // With --force, skiskill's earlier files that it does not write again go; the user's stay.
  WriteOutput(out, {"a.txt"}, "again", true);
  CHECK(ReadFileOrThrow(out / "a.txt") == "again");
  CHECK_FALSE(fs::exists(out / "b/c.txt"));
  CHECK(ReadFileOrThrow(out / "notes.txt") == "mine");
  CHECK(NoStagingLeft(dir));
  fs::remove_all(dir);
}

TEST_CASE("common/force_never_writes_through_a_link_inside_the_folder", "[common]") {
  const fs::path dir = FreshTestDir("force_link");
  const fs::path out = dir / "out", elsewhere = dir / "elsewhere";
  WriteTestFile(out / "notes.txt", "mine");
  WriteTestFile(elsewhere / "000000.png", "theirs");
  fs::create_directory_symlink("../elsewhere", out / "frames");
  const std::string message =
      InputErrorOf([&] { WriteOutput(out, {"frames/000000.png"}, "ours", /*force=*/true); });
  INFO(message);
  CHECK(message.find("symbolic link") != std::string::npos);
  CHECK(message.find("frames") != std::string::npos);
  CHECK(ReadFileOrThrow(elsewhere / "000000.png") == "theirs");
  CHECK(ReadFileOrThrow(out / "notes.txt") == "mine");
  CHECK(NoStagingLeft(dir));
  fs::remove_all(dir);
}

TEST_CASE("a file added to a skiskill output is never removed", "[common]") {
  const fs::path dir = FreshTestDir("added");
  const fs::path out = dir / "out";
  WriteOutput(out, {"a.txt"}, "ours");
  WriteTestFile(out / "frames" / "my_note.txt", "mine");
  CHECK(InputErrorOf([&] { WriteOutput(out, {"a.txt"}, "x"); }).find("frames/my_note.txt") !=
        std::string::npos);
  CHECK(ReadFileOrThrow(out / "frames" / "my_note.txt") == "mine");
  CHECK(ReadFileOrThrow(out / "a.txt") == "ours");
  fs::remove_all(dir);
}

TEST_CASE("paths that must never be replaced are refused", "[common]") {
  const fs::path dir = FreshTestDir("refused");
  WriteTestFile(dir / "a_file", "precious");
  WriteTestFile(dir / "inputs" / "scenario.yaml", "name: x\n");
  fs::create_directories(dir / "work" / "sub");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir / "work" / "sub");
  struct Case {
    fs::path out;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {dir / "a_file", "is a file"},
      {".", "current folder"},
      {"..", "current folder"},
      {"../..", "current folder"},
      {"/", "root folder"},
      {dir / "inputs", "contains the input"},
      {dir, "current folder"},
      {dir / "inputs" / "scenario.yaml" / "out", "lies inside the input"},
      {"", "required"},
  };
  for (const Case& c : cases) {
    INFO(c.out);
    const std::string message =
        InputErrorOf([&] { CheckOutputPath(c.out, {dir / "inputs" / "scenario.yaml"}); });
    CHECK(message.find(c.fragment) != std::string::npos);
  }
  // A folder that lies inside an input folder (tracking a clip into the clip).
  CHECK(InputErrorOf([&] {
          CheckOutputPath(dir / "inputs" / "out", {dir / "inputs"});
        }).find("lies inside the input") != std::string::npos);
  // The home folder.
  const char* home = std::getenv("HOME");
  const std::string saved_home = home ? home : "";
  setenv("HOME", (dir / "work").c_str(), 1);
  CHECK(InputErrorOf([&] { CheckOutputPath(dir / "work", {}); }).find("current folder") !=
        std::string::npos);
  setenv("HOME", (dir / "inputs").c_str(), 1);
  CHECK(InputErrorOf([&] { CheckOutputPath(dir / "inputs", {}); }).find("home folder") !=
        std::string::npos);
  if (home)
    setenv("HOME", saved_home.c_str(), 1);
  else
    unsetenv("HOME");
  // A symbolic link to the current folder is the current folder.
  fs::create_directory_symlink(dir / "work" / "sub", dir / "link_to_cwd");
  CHECK(InputErrorOf([&] { CheckOutputPath(dir / "link_to_cwd", {}); }).find("current folder") !=
        std::string::npos);
  // A fine new folder beside them passes.
  CHECK(InputErrorOf([&] { CheckOutputPath("out", {dir / "inputs"}); }).empty());
  fs::current_path(cwd);
  CHECK(ReadFileOrThrow(dir / "a_file") == "precious");
  fs::remove_all(dir);
}

TEST_CASE("stale staging folders of dead processes are cleaned, and an old output restored",
          "[common]") {
  const fs::path dir = FreshTestDir("stale");
  const long dead = DeadPid();
  // A staging folder skiskill left (its marker names this machine).
  WriteOutput(dir / "template", {"x.txt"}, "t");
  OutputMarker partial = *ReadOutputMarker(dir / "template");
  partial.complete = false;
  partial.pid = dead;
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  partial.host = host;
  const fs::path stale = dir / (".out.partial-" + std::to_string(dead));
  fs::create_directories(stale);
  WriteOutputMarker(stale, partial);
  // A folder with the same pattern that is not skiskill's: never touched.
  const fs::path not_ours = dir / (".data.partial-" + std::to_string(dead));
  WriteTestFile(not_ours / "important.txt", "keep");
  // An old output moved aside by a swap that was interrupted: put back.
  const fs::path aside = dir / (".kept.old-" + std::to_string(dead));
  fs::rename(dir / "template", aside);
  // One of a live process (this one's parent): left alone.
  const fs::path live = dir / (".live.partial-" + std::to_string(getppid()));
  fs::create_directories(live);
  partial.pid = getppid();
  WriteOutputMarker(live, partial);

  CHECK(CleanStaleStaging(dir) == 2);
  CHECK_FALSE(fs::exists(stale));
  CHECK(ReadFileOrThrow(not_ours / "important.txt") == "keep");
  CHECK(ReadFileOrThrow(dir / "kept" / "x.txt") == "t");
  CHECK(fs::exists(live));
  fs::remove_all(dir);
}

TEST_CASE("a store (sweep) is created whole, resumed, and not taken over by another command",
          "[common]") {
  const fs::path dir = FreshTestDir("store");
  const fs::path out = dir / "study";
  {
    OutputStore store(out, {"sweep", {}, false});
    WriteTestFile(store.path() / "cells" / "c000" / "cell.json", "{}");
    store.UpdateMarker();
  }
  CHECK(ReadOutputMarker(out)->files == std::vector<std::string>{"cells/c000/cell.json"});
  {
    OutputStore again(out, {"sweep", {}, false});  // resume
    CHECK(fs::exists(again.path() / "cells" / "c000" / "cell.json"));
  }
  // A staged command does not replace hours of sweep results, nor a sweep a render's output.
  CHECK(InputErrorOf([&] { WriteOutput(out, {"a.txt"}, "x"); }).find("'skiskill sweep'") !=
        std::string::npos);
  WriteOutput(dir / "frames", {"a.txt"}, "x");
  CHECK(InputErrorOf([&] {
          OutputStore store(dir / "frames", {"sweep", {}, false});
        }).find("'skiskill render'") != std::string::npos);
  // A folder that is not skiskill's.
  WriteTestFile(dir / "mine" / "notes.txt", "mine");
  CHECK_FALSE(InputErrorOf([&] { OutputStore store(dir / "mine", {"sweep", {}, false}); }).empty());
  CHECK(ReadFileOrThrow(dir / "mine" / "notes.txt") == "mine");
  fs::remove_all(dir);
}

TEST_CASE("a store whose writer was killed mid-write resumes, and still refuses the user's files",
          "[common]") {
  const fs::path dir = FreshTestDir("store_killed");
  const fs::path out = dir / "study";
  { OutputStore store(out, {"sweep", {}, false}); }
  // A child writes as a sweep does and dies before it lists what it wrote (as SIGKILL would
  // leave it): a cell folder half written, a result file, and a temporary not yet renamed.
  const pid_t child = fork();
  if (child == 0) {
    OutputStore store(out, {"sweep", {}, false});
    store.BeginWriting({"cells/c001/", "sweep.csv"});
    WriteTestFile(out / "cells" / "c001" / "track.csv", "t");
    WriteTestFile(out / "sweep.csv", "s");
    WriteTestFile(out / (".summary.json.tmp-" + std::to_string(getpid())), "{");
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  REQUIRE(ReadOutputMarker(out)->writing == std::vector<std::string>{"cells/c001/", "sweep.csv"});
  {
    OutputStore again(out, {"sweep", {}, false});  // no refusal, no --force
    const OutputMarker marker = *ReadOutputMarker(out);
    CHECK(marker.files == std::vector<std::string>{"cells/c001/track.csv", "sweep.csv"});
    CHECK(marker.writing.empty());
    CHECK_FALSE(fs::exists(out / (".summary.json.tmp-" + std::to_string(child))));
  }
  // A file of the user's, beside what a killed writer left, is still refused, and kept.
  {
    const pid_t second = fork();
    if (second == 0) {
      OutputStore store(out, {"sweep", {}, false});
      store.BeginWriting({"cells/c002/"});
      WriteTestFile(out / "cells" / "c002" / "cell.json", "{}");
      _exit(0);
    }
    waitpid(second, &status, 0);
  }
  WriteTestFile(out / "notes.txt", "mine");
  WriteTestFile(out / "cells" / "notes.txt", "mine");
  const std::string refused = InputErrorOf([&] { OutputStore store(out, {"sweep", {}, false}); });
  CHECK(refused.find("notes.txt") != std::string::npos);
  CHECK(refused.find("c002") == std::string::npos);
  CHECK(ReadFileOrThrow(out / "notes.txt") == "mine");
  fs::remove_all(dir);
}

TEST_CASE("a malformed marker is reported, never trusted", "[common]") {
  const fs::path dir = FreshTestDir("bad_marker");
  WriteTestFile(dir / "out" / kOutputMarkerName, "{\"command\": \"render\"}");
  CHECK(InputErrorOf([&] { ReadOutputMarker(dir / "out"); }).find("not a skiskill output marker") !=
        std::string::npos);
  WriteTestFile(
      dir / "out" / kOutputMarkerName,
      "{\"command\": \"render\", \"version\": \"0\", \"complete\": true, \"files\": [\"../x\"]}");
  CHECK(InputErrorOf([&] { ReadOutputMarker(dir / "out"); }).find("not a path inside") !=
        std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("common/a_folder_killed_while_it_is_removed_still_reads_as_skiskill's", "[common]") {
  const fs::path dir = FreshTestDir("killed_removal");
  // A child stages an output of many files, then removes it; it is killed at moments spread over
  // the removal. What it leaves must carry the marker, or hold nothing: the next command removes
  // it (a folder that lost its marker first and kept files would stay for ever).
  int landed_inside = 0;
  for (int delay_us : {0, 200, 500, 1000, 2000, 4000, 8000, 16000, 32000, 64000, 128000}) {
    // (A plain remove_all, marker wherever the folder's order puts it, fails this here at 64 ms.)
    const pid_t child = ForkStaging(dir / "out", 2000, [](const fs::path& staging) {
      std::error_code error;
      RemoveOutputFolder(staging, error);
    });
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    const fs::path left = dir / (".out.partial-" + std::to_string(child));
    INFO("killed " << delay_us << " us into the removal");
    if (fs::exists(left)) {
      const bool marked = fs::exists(left / kOutputMarkerName);
      CHECK((marked || fs::is_empty(left)));
      const auto entries = std::distance(fs::directory_iterator(left), fs::directory_iterator());
      const bool partly = entries < 201;  // 200 folders and the marker
      if (marked && partly) ++landed_inside;
    }
    CleanStaleStaging(dir);
    CHECK(NoStagingLeft(dir));
  }
  // The kills are meant to land inside the removal; if none did, the test proved nothing.
  CHECK(landed_inside > 0);
  fs::remove_all(dir);
}

TEST_CASE(
    "common/a_staging_folder_without_a_marker_is_removed_only_when_it_holds_nothing_of_anyone's",
    "[common]") {
  const fs::path dir = FreshTestDir("unmarked");
  const long dead = DeadPid();
  const std::string tag = ".partial-" + std::to_string(dead);
  // A process killed just after it made the folder, before (or while) it wrote the marker.
  fs::create_directories(dir / (".empty" + tag));
  WriteTestFile(dir / (".writing" + tag) /
                    ("." + std::string(kOutputMarkerName) + ".tmp-" + std::to_string(dead)),
                "{\"comm");
  // Not skiskill's, or not that process's: never touched.
  WriteTestFile(dir / (".data" + tag) / "thesis.tex", "years of work");
  WriteTestFile(dir / (".other" + tag) / (".x.tmp-" + std::to_string(dead + 1)), "?");
  fs::create_directories(dir / (".live.partial-" + std::to_string(getppid())));

  CHECK(CleanStaleStaging(dir) == 2);
  CHECK_FALSE(fs::exists(dir / (".empty" + tag)));
  CHECK_FALSE(fs::exists(dir / (".writing" + tag)));
  CHECK(ReadFileOrThrow(dir / (".data" + tag) / "thesis.tex") == "years of work");
  CHECK(fs::exists(dir / (".other" + tag)));
  CHECK(fs::exists(dir / (".live.partial-" + std::to_string(getppid()))));
  fs::remove_all(dir);
}

TEST_CASE("common/a_staging_folder_whose_pid_was_given_to_another_process_is_stale", "[common]") {
  const fs::path dir = FreshTestDir("pid_reused");
  // A live child stages an output and waits: its folder is left alone.
  const pid_t child = ForkStaging(dir / "out", 0, [](const fs::path&) { pause(); });
  const fs::path staging = dir / (".out.partial-" + std::to_string(child));
  OutputMarker marker = *ReadOutputMarker(staging);
  CHECK(marker.pid == child);
  CHECK(marker.started > 0);
  CHECK(CleanStaleStaging(dir) == 0);
  CHECK(fs::exists(staging));
  // The same PID, but a process that started at another time: the one that wrote the folder is
  // gone, and the PID was given to another since.
  marker.started += 1;
  WriteOutputMarker(staging, marker);
  CHECK(CleanStaleStaging(dir) == 1);
  CHECK_FALSE(fs::exists(staging));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  fs::remove_all(dir);
}
