// Ctrl-C and kill without losing data: on SIGINT, SIGTERM or SIGHUP the staging folders of the
// outputs being written are removed and the process exits with 128 + the signal, never in the
// middle of swapping an output into place (StagedDirectory::Commit holds the same lock).
#pragma once

#include <filesystem>
#include <mutex>

namespace skiskill {

// Call first in main, before any thread starts: blocks the three signals in every thread and
// starts one thread that waits for them. Without it the signals keep their default action (the
// staging folders are then removed by the next command that writes beside them).
void InstallInterruptCleanup();

// The lock held while an output is swapped into place and while the cleanup runs.
std::mutex& InterruptCleanupMutex();

// Folders removed on an interrupt.
void RegisterForInterruptCleanup(const std::filesystem::path& staging_dir);
void UnregisterForInterruptCleanup(const std::filesystem::path& staging_dir);
// The same, with InterruptCleanupMutex() already held.
void UnregisterForInterruptCleanupLocked(const std::filesystem::path& staging_dir);

}  // namespace skiskill
