// Whole-or-nothing output (docs/contracts.md: every file a command writes is written whole or not
// at all).
#pragma once

#include <filesystem>
#include <mutex>
#include <string>

namespace skiskill {

// Writes bytes to `path` through a temporary file in the same folder and a rename. Throws RunError
// when the folder cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);

// `path` as written in `file` (a ladder, a sweep, a scenario): absolute as it is, relative to the
// folder holding `file` otherwise.
std::string ResolveRelativeTo(const std::string& file, const std::string& path);

// Why `path` is not a regular file that can be opened: "" when it is one; else kNoSuchFile,
// "not a regular file", or the system's reason ("File name too long", "Permission denied"). Never
// throws (std::filesystem::is_regular_file(path) throws on the system's reasons).
inline constexpr const char* kNoSuchFile = "no such file";
std::string RegularFileProblem(const std::filesystem::path& path);

// Reads a whole file; throws InputError naming the file when it cannot be read.
std::string ReadFileOrThrow(const std::filesystem::path& path);

// Creates `dir` and its missing parents; RunError naming it when it cannot. Every folder inside an
// output is made through this, not std::filesystem::create_directories: the interrupt cleanup
// (common/interrupt.h) takes DirectoryCreationMutex() before it removes the staging folders and
// holds it until the process exits, so a writer thread cannot make a staging folder again after
// the cleanup moved it away (it would have no marker, and no later command removes such a folder).
void CreateDirectories(const std::filesystem::path& dir);
std::mutex& DirectoryCreationMutex();

}  // namespace skiskill
