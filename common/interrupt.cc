#include "common/interrupt.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

#include "common/files.h"
#include "common/output_folder.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

std::vector<fs::path>& Registered() {
  static std::vector<fs::path> folders;
  return folders;
}

sigset_t InterruptSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  return signals;
}

[[noreturn]] void WaitForInterrupt(sigset_t signals) {
  int signal_number = 0;
  while (sigwait(&signals, &signal_number) != 0) {
  }
  std::lock_guard<std::mutex> lock(InterruptCleanupMutex());
  // Held until the exit: no writer thread makes a folder from here on (CreateDirectories), so
  // none makes a staging folder again once it is moved away below.
  DirectoryCreationMutex().lock();
  for (const fs::path& folder : Registered()) {
    // Moved out of the writers' way first: a thread still writing into the folder would otherwise
    // add a file while remove_all empties it, and the folder would stay. The new name still reads
    // as a staging folder of this process, for the next command to remove if anything is left.
    std::error_code error;
    const fs::path doomed = folder.parent_path() / (".interrupted" + folder.filename().string());
    fs::rename(folder, doomed, error);
    const fs::path& target = error ? folder : doomed;
    // Its marker last (RemoveOutputFolder): a SIGKILL in the middle leaves a folder the next
    // command still knows as skiskill's.
    for (int attempt = 0; attempt < 5 && fs::exists(target, error); ++attempt) {
      RemoveOutputFolder(target, error);
    }
  }
  std::fprintf(stderr,
               "\nskiskill: interrupted (signal %d): partial output removed, the previous "
               "output is as it was\n",
               signal_number);
  std::fflush(stderr);
  _exit(128 + signal_number);
}

}  // namespace

void InstallInterruptCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    const sigset_t signals = InterruptSignals();
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    std::thread(WaitForInterrupt, signals).detach();
  });
}

std::mutex& InterruptCleanupMutex() {
  static std::mutex mutex;
  return mutex;
}

void RegisterForInterruptCleanup(const fs::path& staging_dir) {
  std::lock_guard<std::mutex> lock(InterruptCleanupMutex());
  Registered().push_back(staging_dir);
}

void UnregisterForInterruptCleanup(const fs::path& staging_dir) {
  std::lock_guard<std::mutex> lock(InterruptCleanupMutex());
  UnregisterForInterruptCleanupLocked(staging_dir);
}

void UnregisterForInterruptCleanupLocked(const fs::path& staging_dir) {
  auto& folders = Registered();
  folders.erase(std::remove(folders.begin(), folders.end(), staging_dir), folders.end());
}

}  // namespace skiskill
