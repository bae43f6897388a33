// Whole-or-nothing output (DESIGN.md: every file a command writes is written whole or not at all).
#pragma once

#include <filesystem>
#include <string>

namespace skiskill {

// Writes bytes to `path` through a temporary file in the same folder and a rename. Throws RunError
// when the folder cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);

// `path` as written in `file` (a ladder, a sweep, a scenario): absolute as it is, relative to the
// folder holding `file` otherwise.
std::string ResolveRelativeTo(const std::string& file, const std::string& path);

// Reads a whole file; throws InputError naming the file when it cannot be read.
std::string ReadFileOrThrow(const std::filesystem::path& path);

// An output folder built in a hidden sibling (`.NAME.partial-PID`) and moved into place by
// Commit(). If the object dies uncommitted (an exception, a failed run), the partial folder is
// removed, so a failed command leaves no output folder behind. Commit() replaces an existing
// folder of the same name.
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path final_path);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Where to write now.
  const std::filesystem::path& path() const { return staging_path_; }
  const std::filesystem::path& final_path() const { return final_path_; }
  void Commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path staging_path_;
  bool committed_ = false;
};

}  // namespace skiskill
