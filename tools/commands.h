// The subcommands' command-line definitions. Each adds its options to a CLI11 subcommand and
// returns the action to run once parsed (the exit status). The work itself is in the pipeline
// (pipeline/): each action fills a Request and calls its Run* function.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace skiskill {

std::function<int()> DefineRunCommand(CLI::App* app);
std::function<int()> DefineRenderCommand(CLI::App* app);
std::function<int()> DefineTrackCommand(CLI::App* app);
std::function<int()> DefineEvaluateCommand(CLI::App* app);
std::function<int()> DefineSweepCommand(CLI::App* app);
std::function<int()> DefineCameraCommand(CLI::App* app);  // tools/camera_command.cc
std::function<int()> DefineFitCommand(CLI::App* app);     // tools/fit_command.cc

// Shared by track and fit.
inline constexpr const char* kShadowRatioHelp =
    "cast shadows: a pixel darker than the background by a factor in [this, 1) is background, "
    "not foreground (0: off; 0.7 for daylight footage with soft shadows; docs/tracker.md)";

}  // namespace skiskill
