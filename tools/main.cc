// skiskill: one program, a table of subcommands, each a thin layer over a tested Run* function.
// Exit status: 0 done, 1 the work failed, 2 bad usage or bad input, 3 (run, sweep) the pipeline
// ran but a ranking disagreed with the expected order.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>

#include "common/error.h"
#include "common/interrupt.h"
#include "tools/commands.h"

namespace {

struct Command {
  const char* name;
  const char* help;
  std::function<std::function<int()>(CLI::App*)> define;  // adds options, returns the action
};

}  // namespace

int main(int argc, char** argv) {
  // Before any thread starts: Ctrl-C removes partial output instead of leaving it (interrupt.h).
  skiskill::InstallInterruptCleanup();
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
  };
  std::map<CLI::App*, std::function<int()>> actions;
  for (const Command& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    actions[sub] = command.define(sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  for (auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    try {
      return action();
    } catch (const skiskill::InputError& e) {
      std::fprintf(stderr, "skiskill %s: error: %s\n", sub->get_name().c_str(), e.what());
      return 2;
    } catch (const skiskill::RunError& e) {
      std::fprintf(stderr, "skiskill %s: failed: %s\n", sub->get_name().c_str(), e.what());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "skiskill %s: failed: %s\n", sub->get_name().c_str(), e.what());
      return 1;
    }
  }
  return 2;
}
