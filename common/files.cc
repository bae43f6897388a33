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

std::string ReadFileOrThrow(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

StagedDirectory::StagedDirectory(fs::path final_path) : final_path_(std::move(final_path)) {
  if (final_path_.filename().empty()) final_path_ = final_path_.parent_path();
  fs::path parent = final_path_.parent_path();
  if (parent.empty()) parent = ".";
  std::error_code error;
  fs::create_directories(parent, error);
  staging_path_ =
      parent / ("." + final_path_.filename().string() + ".partial-" + std::to_string(getpid()));
  fs::remove_all(staging_path_, error);
  if (!fs::create_directories(staging_path_, error) || error) {
    throw RunError("cannot create the output folder " + staging_path_.string());
  }
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_path_, ignored);
  }
}

void StagedDirectory::Commit() {
  std::error_code error;
  if (fs::exists(final_path_)) fs::remove_all(final_path_, error);
  if (error) throw RunError("cannot replace " + final_path_.string() + ": " + error.message());
  fs::rename(staging_path_, final_path_, error);
  if (error)
    throw RunError("cannot move output into " + final_path_.string() + ": " + error.message());
  committed_ = true;
}

}  // namespace skiskill
