// Runs the skiskill binary under test (SKISKILL_EXE) as a user would, capturing its exit status,
// stdout and stderr. Each call gets its own capture files inside TestTemp().
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/files.h"
#include "tests/temp_folder.h"

namespace skiskill {

struct ProcessResult {
  int status = -1;  // the exit status; -1 when killed by a signal
  std::string out, err;
};

// `script` is a shell command line (run by /bin/sh in `cwd`), its output captured.
inline ProcessResult RunShell(const std::string& script,
                              const std::filesystem::path& cwd = TestTemp()) {
  static int counter = 0;
  const std::filesystem::path out = TestTemp() / ("stdout" + std::to_string(counter)),
                              err = TestTemp() / ("stderr" + std::to_string(counter++));
  const std::string command = "cd '" + cwd.string() + "' && { " + script + "\n} >'" + out.string() +
                              "' 2>'" + err.string() + "'";
  const int raw = std::system(command.c_str());
  ProcessResult result;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  result.out = ReadFileOrThrow(out);
  result.err = ReadFileOrThrow(err);
  return result;
}

// `arguments` is a shell fragment; the command runs in `cwd` (default: the test's own folder) with
// `environment` ("NAME=value ...", a shell fragment) set for it alone.
inline ProcessResult RunSkiskill(const std::string& arguments,
                                 const std::filesystem::path& cwd = TestTemp(),
                                 const std::string& environment = "") {
  return RunShell(environment + " " + SKISKILL_EXE + " " + arguments, cwd);
}

}  // namespace skiskill
