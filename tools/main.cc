// skiskill: one program, a table of subcommands, each a thin layer over a tested Run* function.
// Exit status: 0 done, 1 the work failed, 2 bad usage or bad input, 3 (run, sweep) the pipeline
// ran but a ranking disagreed with the expected order.
//
// Every exception ends here as a message and a status: InputError -> "skiskill CMD: error: ..."
// (2), RunError -> "skiskill CMD: failed: ..." (1), anything else -> "skiskill CMD: internal
// error: ..." (1). std::terminate is never reached: defining the commands (whose option structs
// read SKISKILL_GL_BACKEND in their default member initialisers) runs inside the same guard.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <map>
#include <string>

#include "common/crash_report.h"
#include "common/error.h"
#include "common/interrupt.h"
#include "tools/commands.h"

namespace {

struct Command {
  const char* name;
  const char* help;
  std::function<std::function<int()>(CLI::App*)> define;  // adds options, returns the action
};

// Runs `body`, turning any exception into a message on stderr and an exit status. `name` is the
// subcommand ("" before one is known).
int Guarded(const std::string& name, const std::function<int()>& body) {
  const std::string prefix = name.empty() ? "skiskill" : "skiskill " + name;
  try {
    return body();
  } catch (const skiskill::InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", prefix.c_str(), e.what());
    return 2;
  } catch (const skiskill::RunError& e) {
    std::fprintf(stderr, "%s: failed: %s\n", prefix.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", prefix.c_str(), e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "%s: internal error: an exception that is not a std::exception\n",
                 prefix.c_str());
    return 1;
  }
}

int Main(int argc, char** argv) {
  CLI::App app{
      "skiskill: judges skill in skiing from video (Kondo et al. 1996), and proves it on synthetic "
      "skiers"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "skiskill 0.1.0");
  const Command commands[] = {
      {"run", "the whole pipeline for every skier of a ladder, then ranks them",
       skiskill::DefineRunCommand},
      {"render", "frames and ground truth from a scenario or a trajectory",
       skiskill::DefineRenderCommand},
      {"track", "track.csv and velocity.csv from a frames folder or a video file",
       skiskill::DefineTrackCommand},
      {"evaluate", "scores and ranking as JSON on stdout", skiskill::DefineEvaluateCommand},
      {"sweep", "a sensitivity study over a grid of options", skiskill::DefineSweepCommand},
      {"camera", "camera.json from a focal length and a pose, or from slalom markers",
       skiskill::DefineCameraCommand},
      {"fit", "the hand fit of the first pose: a local web page, or headless",
       skiskill::DefineFitCommand},
  };
  std::map<CLI::App*, std::function<int()>> actions;
  for (const Command& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    const int status = Guarded("", [&] {
      actions[sub] = command.define(sub);
      return 0;
    });
    if (status != 0) return status;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  for (auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    return Guarded(sub->get_name(), action);
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  // Before any thread starts: Ctrl-C removes partial output instead of leaving it (interrupt.h).
  skiskill::InstallInterruptCleanup();
  // A crash writes where it happened before it dies (crash_report.h).
  skiskill::InstallCrashReport();
  return Guarded("", [&] { return Main(argc, argv); });
}
