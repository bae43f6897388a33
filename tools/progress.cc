#include "tools/progress.h"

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
  const double elapsed_s = std::chrono::duration<double>(now - job.stage_start).count();
  const bool finished = done >= total;
  const double since_print_s = std::chrono::duration<double>(now - job.last_print).count();
  if (!finished && since_print_s < (terminal_ ? 0.2 : 5.0)) return;
  job.last_print = now;
  const double left_s = done > 0 ? elapsed_s * (total - done) / done : 0.0;
  char line[256];
  std::snprintf(line, sizeof(line), "%-14s %-8s frame %4d/%-4d  %6.1f s%s", label.c_str(),
                stage.c_str(), done, total, finished ? elapsed_s : left_s,
                finished ? " taken" : " left ");
  if (terminal_) {
    std::fprintf(stderr, "\r%s%s", line, finished ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

void ProgressReporter::Message(const std::string& text) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(stderr, "%s%s\n", terminal_ ? "\r" : "", text.c_str());
  std::fflush(stderr);
}

}  // namespace skiskill
