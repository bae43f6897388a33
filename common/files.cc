#include "common/files.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <system_error>

#include "common/error.h"

namespace fs = std::filesystem;

namespace skiskill {

void WriteFileAtomically(const fs::path& path, const std::string& bytes) {
  const fs::path temporary =
      path.parent_path() / ("." + path.filename().string() + ".tmp-" + std::to_string(getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw RunError("cannot write " + temporary.string());
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw RunError("cannot write " + temporary.string());
    }
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove(temporary, error);
    throw RunError("cannot move " + temporary.string() + " to " + path.string());
  }
}

std::string ResolveRelativeTo(const std::string& file, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(file).parent_path() / path).lexically_normal().string();
}

std::string RegularFileProblem(const fs::path& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found) return kNoSuchFile;
  if (error) return error.message();
  if (!fs::is_regular_file(status)) return "not a regular file";
  return "";
}

std::string ReadFileOrThrow(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::mutex& DirectoryCreationMutex() {
  static std::mutex mutex;
  return mutex;
}

void CreateDirectories(const std::filesystem::path& dir) {
  std::lock_guard<std::mutex> lock(DirectoryCreationMutex());
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw RunError("cannot create " + dir.string() + ": " + error.message());
}

}  // namespace skiskill
