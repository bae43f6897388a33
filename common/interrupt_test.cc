#include "common/interrupt.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "common/files.h"
#include "common/output_folder.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// What in `parent` reads as a staging folder (".NAME.partial-PID", or an interrupted one on its
// way out), with what it holds; empty when nothing.
std::string StagingLeft(const fs::path& parent) {
  std::string left;
  for (const auto& entry : fs::directory_iterator(parent)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".partial-") == std::string::npos && name.find(".old-") == std::string::npos)
      continue;
    left += name + (entry.is_directory() ? "/ (" : " (a file");
    if (entry.is_directory()) {
      for (const auto& inner : fs::recursive_directory_iterator(entry.path()))
        left += " " + inner.path().lexically_relative(entry.path()).string();
    }
    left += ") ";
  }
  return left;
}

}  // namespace

TEST_CASE("common/an_interrupt_removes_the_staging_folder_even_while_threads_write_into_it",
          "[common]") {
  // A writer thread that makes its folders as it goes (as run's skiers do, through
  // CreateDirectories) must not make the staging folder again after the cleanup moved it away:
  // without a marker, no later command would remove it (the safety test's interrupted `run
  // --jobs 2` left such a folder now and then). Each child interrupts itself while its writer is
  // busy.
  const fs::path dir = FreshTestDir("interrupt_writers");
  for (int attempt = 0; attempt < 20; ++attempt) {
    const pid_t child = fork();
    if (child == 0) {
      InstallInterruptCleanup();
      StagedDirectory staged(dir / "out", {"run", {}, false});
      const fs::path staging = staged.path();
      std::atomic<bool> started = false;
      std::thread writer([&] {
        for (int i = 0;; ++i) {
          const fs::path sub = staging / "skiers" / std::to_string(i % 7);
          CreateDirectories(sub);
          std::ofstream(sub / "frame.txt") << i;
          started = true;
        }
      });
      while (!started) std::this_thread::yield();
      std::this_thread::sleep_for(std::chrono::milliseconds(attempt % 5));
      kill(getpid(), SIGINT);
      writer.join();  // never: the cleanup ends the process
      _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    INFO("attempt " << attempt);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + SIGINT);
    const std::string left = StagingLeft(dir);
    CHECK(left == "");
    if (!left.empty()) break;
  }
  fs::remove_all(dir);
}
