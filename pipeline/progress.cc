#include "pipeline/progress.h"

#include <unistd.h>

#include <cstdio>

namespace skiskill {

ProgressReporter::ProgressReporter(bool quiet)
    : quiet_(quiet), terminal_(isatty(STDERR_FILENO) != 0) {}

void ProgressReporter::Update(const std::string& label, const std::string& stage, int done,
                              int total) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  Job& job = jobs_[label];
  if (job.stage != stage) {
    job.stage = stage;
    job.stage_start = now;
    job.last_print = now - std::chrono::hours(1);
  }
  job.done = done;
  job.total = total;
  // total <= 0: a stream of unknown length (a video): frames so far, no estimate.
  const bool known = total > 0;
  const bool finished = known && done >= total;
  job.finished = finished;
  const double since_print_s = std::chrono::duration<double>(now - job.last_print).count();
  if (!finished && since_print_s < (terminal_ ? 0.2 : 5.0)) return;
  job.last_print = now;
  auto describe = [&](const std::string& name, const Job& j) {
    const double taken_s = std::chrono::duration<double>(now - j.stage_start).count();
    char text[256];
    if (j.total > 0) {
      const bool over = j.done >= j.total;
      const double left_s = j.done > 0 ? taken_s * (j.total - j.done) / j.done : 0.0;
      std::snprintf(text, sizeof(text), "%-14s %-8s frame %4d/%-4d  %6.1f s%s", name.c_str(),
                    j.stage.c_str(), j.done, j.total, over ? taken_s : left_s,
                    over ? " taken" : " left ");
    } else {
      std::snprintf(text, sizeof(text), "%-14s %-8s frame %4d       %6.1f s so far", name.c_str(),
                    j.stage.c_str(), j.done, taken_s);
    }
    return std::string(text);
  };
  if (!terminal_) {
    std::fprintf(stderr, "%s\n", describe(label, job).c_str());
  } else if (finished) {
    // A finished stage keeps a line of its own; the jobs still running are redrawn below it.
    std::fprintf(stderr, "\r\033[K%s\n", describe(label, job).c_str());
  } else {
    // One line for every job still running, so parallel skiers do not overwrite each other.
    std::string line;
    for (const auto& [name, other] : jobs_) {
      if (other.finished || other.stage.empty()) continue;
      if (!line.empty()) line += " | ";
      line += jobs_.size() == 1 ? describe(name, other)
                                : name + " " + other.stage + " " + std::to_string(other.done) +
                                      (other.total > 0 ? "/" + std::to_string(other.total) : "");
    }
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
  }
  std::fflush(stderr);
}

void ProgressReporter::Message(const std::string& text) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(stderr, "%s%s\n", terminal_ ? "\r\033[K" : "", text.c_str());
  std::fflush(stderr);
}

}  // namespace skiskill
