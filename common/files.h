// Whole-or-nothing output (docs/contracts.md: every file a command writes is written whole or not
// at all).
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

}  // namespace skiskill
