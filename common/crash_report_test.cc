#include "common/crash_report.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/temp_folder.h"

namespace skiskill {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

TEST_CASE("crash report headline names the signal and the address", "[common]") {
  CHECK(CrashReportHeadline(SIGSEGV, reinterpret_cast<const void*>(0x10)) ==
        "skiskill: crashed: signal 11 (SIGSEGV) at address 0x10");
  CHECK(CrashReportHeadline(SIGFPE, reinterpret_cast<const void*>(0xdeadbeef)) ==
        "skiskill: crashed: signal 8 (SIGFPE) at address 0xdeadbeef");
  CHECK(CrashReportHeadline(SIGSEGV, nullptr) == "skiskill: crashed: signal 11 (SIGSEGV)");
  CHECK(CrashReportHeadline(SIGABRT, nullptr) == "skiskill: crashed: signal 6 (SIGABRT)");
}

TEST_CASE("a crash writes its report and a backtrace, then dies of the same signal", "[common]") {
  const std::string report = (FreshTestDir("crash_report") / "stderr.txt").string();
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::FILE* err = std::freopen(report.c_str(), "w", stderr);
    if (!err || !InstallCrashReport()) _exit(77);  // 77: not installed (a sanitizer build)
    raise(SIGSEGV);
    _exit(0);  // not reached
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  if (kSanitized) {  // the sanitizer's own report stands instead
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 77));
    return;
  }
  REQUIRE(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGSEGV);
  std::ifstream in(report);
  std::stringstream text;
  text << in.rdbuf();
  CHECK_THAT(text.str(), Catch::Contains("skiskill: crashed: signal 11 (SIGSEGV), sent by a "
                                         "process (kill or raise), not a fault"));
  CHECK_THAT(text.str(), Catch::Contains("backtrace"));
  CHECK_THAT(text.str(), Catch::Contains("This is a bug in skiskill"));
}

}  // namespace
}  // namespace skiskill
