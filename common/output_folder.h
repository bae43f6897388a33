// The output contract (docs/output.md): skiskill writes only into folders that are its own, and
// replaces an output folder whole or not at all.
//
// Every output folder carries a marker, `.skiskill-output.json`: the command and version that
// wrote it and every file it wrote. A command
//   - writes into a folder that does not exist yet, or is empty, or carries the marker and holds
//     nothing but the files the marker lists (rerunning into its own previous output needs no
//     flag);
//   - refuses (InputError, exit 2) a folder that holds anything else, unless `force` is set; even
//     then only the files it writes now are replaced, and everything else in the folder is kept;
//   - always refuses a path that is a file, `/`, the home folder, the current folder or one of its
//     parents, and a folder that contains, or lies inside, one of the command's inputs.
//
// A staged output (render, track, run) is written in a hidden sibling, `.NAME.partial-PID`, and
// swapped into place with one atomic rename (Linux RENAME_EXCHANGE), so an interruption at any
// moment leaves either the complete old output or the complete new one. The stale staging folders
// of dead processes are removed by the next command that writes beside them.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

namespace skiskill {

// The marker's file name, in the output folder itself.
inline constexpr const char* kOutputMarkerName = ".skiskill-output.json";

// What a command will write, and what it reads.
struct OutputPolicy {
  std::string command;                        // "render", "track", "run", "sweep"
  std::vector<std::filesystem::path> inputs;  // every file and folder the command reads
  bool force = false;  // --force: write into a folder that holds other files, keeping them
};

// A marker, read back.
struct OutputMarker {
  std::string command;             // the subcommand that wrote the folder
  std::string version;             // skiskill's version
  bool complete = false;           // false while the folder is being staged
  long pid = 0;                    // the writing process (staging only)
  // That process's start time, in clock ticks after boot (staging only; 0: unknown), so that
  // another process given the same PID later is not taken for it.
  unsigned long long started = 0;
  std::string host;                // the machine it ran on (staging only)
  std::vector<std::string> files;  // every file written, relative, '/'-separated, sorted
  // A store only: what process `pid` on `host` is writing now and has not listed in `files` yet.
  // Files, and folders ending in '/' whose whole content is skiskill's. Recorded before the
  // writing starts, so that what a killed process leaves is known as skiskill's, not the user's.
  std::vector<std::string> writing;
};

// skiskill's version, as written into markers ("0.1.0").
const char* SkiskillVersion();

// The GNU build ID (hex) of the binary or shared library this code was linked into: a digest of
// its whole linked content (the build links with --build-id=sha1), so it changes with any change to
// the code and not with a rebuild of the same code. "" where the binary carries none. A sweep keys
// its cells on it beside the version, so that a changed program never reuses a cell it did not
// compute.
const std::string& SkiskillBuildId();

// Throws InputError (field --out) when `out` may never be written: empty, a file, `/`, the home
// folder, the current folder or one of its parents, or a folder that contains or lies inside one
// of `inputs`. Symbolic links are resolved first.
void CheckOutputPath(const std::filesystem::path& out,
                     const std::vector<std::filesystem::path>& inputs);

// The marker in `dir`, or nullopt when there is none. Throws InputError when it cannot be read.
std::optional<OutputMarker> ReadOutputMarker(const std::filesystem::path& dir);

// Writes `dir`'s marker (atomically).
void WriteOutputMarker(const std::filesystem::path& dir, const OutputMarker& marker);

// Every regular file and symbolic link under `dir`, relative, '/'-separated and sorted, without
// the marker; empty folders are listed with a trailing '/'. Throws RunError when `dir` cannot be
// walked.
std::vector<std::string> ListOutputFiles(const std::filesystem::path& dir);

// Removes the staging folders (`.NAME.partial-PID`, `.NAME.old-PID`) that skiskill processes on
// this machine left in `parent` and that are no longer running. A `.old` folder is moved back
// into place when its destination is missing (an interrupted swap). A staging folder without a
// marker is removed only when it holds nothing but temporaries of its own dead process (what is
// left by a process killed just after it made the folder, or just before it removed it). Returns
// how many were removed or restored.
int CleanStaleStaging(const std::filesystem::path& parent);

// Removes the skiskill folder `dir` (nothing when it does not exist) so that, until the moment it
// is gone, it still reads as skiskill's: everything but the marker first, then the marker, then
// the folder, empty by then. A process killed while it removes one (SIGKILL) leaves a folder that
// CleanStaleStaging still knows. False, with `error` set, when something could not be removed.
bool RemoveOutputFolder(const std::filesystem::path& dir, std::error_code& error);

// An output folder written in a hidden sibling and moved into place by Commit(). If the object
// dies uncommitted (an exception, a failed run) the staging folder is removed, so a failed command
// leaves the previous output as it was. See the contract at the top of this file.
class StagedDirectory {
 public:
  // Checks `final_path` against the contract (throws InputError when it may not be written) and
  // creates the staging folder.
  StagedDirectory(std::filesystem::path final_path, OutputPolicy policy);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Where to write now.
  const std::filesystem::path& path() const { return staging_path_; }
  const std::filesystem::path& final_path() const { return final_path_; }
  // Writes the marker and puts the staged folder in place. Throws InputError when the
  // destination changed meanwhile into something that may not be replaced, RunError when the
  // file system refuses.
  void Commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path staging_path_;
  OutputPolicy policy_;
  bool committed_ = false;
};

// An output folder updated in place, file by file (a sweep: cells are added as they finish, and a
// rerun resumes). Open() applies the same contract as a staged folder: the folder is created
// (atomically, with its marker) when missing, reused when its marker says the same command wrote
// it, and otherwise refused unless `force` is set.
//
// A process killed while it writes (SIGKILL, the OOM killer, a power cut) leaves files the marker
// does not list yet. They are not taken for the user's: what it was writing is recorded first
// (BeginWriting), and the next Open() counts everything under those paths as skiskill's and
// removes the temporaries (`.NAME.tmp-PID`) that dead processes on this machine left.
class OutputStore {
 public:
  OutputStore(std::filesystem::path path, OutputPolicy policy);
  const std::filesystem::path& path() const { return path_; }
  // Records in the marker that `paths` (relative files, and folders ending in '/') are about to be
  // written. Call before a batch of writes; UpdateMarker() after it.
  void BeginWriting(std::vector<std::string> paths);
  // Rewrites the marker to list every file now in the folder but those that were there, not
  // skiskill's, when it was opened, and clears what BeginWriting() recorded. Call after each batch
  // of writes.
  void UpdateMarker();

 private:
  std::filesystem::path path_;
  OutputPolicy policy_;
  std::vector<std::string> foreign_;  // files that were there and are not skiskill's: kept
  std::vector<std::string> writing_;  // what BeginWriting() recorded
  void WriteMarker();
};

}  // namespace skiskill
