// Progress on the terminal for anything longer than a few seconds: which skier, which stage,
// which frame, and the time left. Thread-safe; on a terminal one line is rewritten, otherwise a
// line is printed every few seconds and at the end of each stage.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace skiskill {

class ProgressReporter {
 public:
  // quiet: print nothing (tests, --quiet).
  explicit ProgressReporter(bool quiet = false);
  // `label` names the job (a skier), `stage` what it is doing ("render", "track").
  void Update(const std::string& label, const std::string& stage, int done, int total);
  // A whole line of its own (a stage's summary).
  void Message(const std::string& text);

 private:
  struct Job {
    std::string stage;
    std::chrono::steady_clock::time_point stage_start;
    std::chrono::steady_clock::time_point last_print;
    int done = 0, total = 0;  // total <= 0: unknown (a video)
    bool finished = false;
  };
  bool quiet_;
  bool terminal_;
  std::mutex mutex_;
  std::map<std::string, Job> jobs_;
};

}  // namespace skiskill
