#include "common/output_folder.h"

#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>

#include "common/error.h"
#include "common/files.h"
#include "common/interrupt.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

// Commands whose output is replaced whole; a sweep's folder is a store updated in place.
bool IsStagedCommand(const std::string& command) { return command != "sweep"; }

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "";
  return name;
}

// `path` made absolute with every symbolic link of its existing part resolved.
fs::path Resolved(const fs::path& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  fs::path resolved = fs::weakly_canonical(absolute, error);
  if (error) return absolute.lexically_normal();
  // weakly_canonical keeps a trailing separator ("out/" -> "out/"): drop it.
  if (resolved.has_parent_path() && resolved.filename().empty()) resolved = resolved.parent_path();
  return resolved;
}

// True when `inner` is `outer` or lies below it (both resolved).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// The start time of process `pid`, in clock ticks after boot (field 22 of /proc/PID/stat); 0 when
// it cannot be read (no such process, or no /proc).
unsigned long long ProcessStartTime(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return 0;
  const size_t name_end = stat.rfind(')');  // the command name, field 2, may hold spaces
  if (name_end == std::string::npos) return 0;
  std::istringstream fields(stat.substr(name_end + 1));
  std::string field;
  for (int number = 3; number <= 22; ++number) {
    if (!(fields >> field)) return 0;
  }
  if (field.empty() ||
      !std::all_of(field.begin(), field.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return 0;
  }
  return std::stoull(field);
}

// Whether process `pid` runs now. When `started` (its start time, as ProcessStartTime) is known, a
// process that was given the same PID since is not taken for it: PIDs are reused, and soon (32768
// of them by default, threads included).
bool ProcessIsRunning(long pid, unsigned long long started = 0) {
  if (pid <= 0) return false;
  const bool exists = kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
  if (!exists || started == 0) return exists;
  const unsigned long long now = ProcessStartTime(pid);
  return now == 0 || now == started;  // unreadable: assume it is the same process
}

// Parses ".NAME.partial-PID" / ".NAME.old-PID": the PID, or -1.
long StagingPid(const std::string& file_name, const char* kind) {
  const std::string tag = std::string(".") + kind + "-";
  if (file_name.size() < 2 || file_name[0] != '.') return -1;
  const size_t at = file_name.rfind(tag);
  if (at == std::string::npos || at == 0) return -1;
  const std::string digits = file_name.substr(at + tag.size());
  if (digits.empty() || digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return -1;
  }
  return std::stol(digits);
}

// Whether `dir` holds nothing but regular files named as process `pid`'s temporaries
// (`.NAME.tmp-PID`, WriteFileAtomically): true for an empty folder.
bool HoldsOnlyTemporariesOf(const fs::path& dir, long pid) {
  std::error_code error;
  fs::directory_iterator it(dir, error), end;
  for (; !error && it != end; it.increment(error)) {
    if (StagingPid(it->path().filename().string(), "tmp") != pid ||
        !fs::is_regular_file(it->symlink_status(error))) {
      return false;
    }
  }
  return !error;
}

// The destination `.NAME` of a staging folder ".NAME.kind-PID".
std::string StagedName(const std::string& file_name, const char* kind) {
  const size_t at = file_name.rfind(std::string(".") + kind + "-");
  return file_name.substr(1, at - 1);
}

std::string Quoted(const fs::path& path) { return "'" + path.string() + "'"; }

std::string FirstFew(const std::vector<std::string>& names) {
  std::string list;
  for (size_t i = 0; i < names.size() && i < 5; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 5) list += " and " + std::to_string(names.size() - 5) + " more";
  return list;
}

// What is in a destination folder, against the contract.
struct Destination {
  bool exists = false;
  std::optional<OutputMarker> marker;
  std::vector<std::string> foreign;  // entries that are not skiskill's
};

// The first folder between `root` and `root / relative` that is a symbolic link ("" when none);
// the entry itself is not looked at (a rename replaces a link, and removing one removes the link).
fs::path LinkOnTheWay(const fs::path& root, const std::string& relative) {
  const fs::path rel(relative);
  fs::path at = root;
  for (auto it = rel.begin(); it != rel.end() && std::next(it) != rel.end(); ++it) {
    at /= *it;
    std::error_code error;
    if (fs::is_symlink(fs::symlink_status(at, error))) return at;
  }
  return {};
}

// Every entry in `dir` that the marker does not list (a listed file's folders are listed too, and
// whatever lies in a folder it was writing).
std::vector<std::string> ForeignEntries(const fs::path& dir, const OutputMarker* marker) {
  std::set<std::string> own;
  std::vector<std::string> own_folders;
  if (marker) {
    for (const std::vector<std::string>* list : {&marker->files, &marker->writing}) {
      for (const std::string& file : *list) {
        own.insert(file);
        for (size_t slash = file.find('/'); slash != std::string::npos;
             slash = file.find('/', slash + 1)) {
          own.insert(file.substr(0, slash + 1));
        }
      }
    }
    for (const std::string& path : marker->writing) {
      if (path.back() == '/') own_folders.push_back(path);
    }
  }
  std::vector<std::string> foreign;
  for (const std::string& entry : ListOutputFiles(dir)) {
    const bool in_own_folder =
        std::any_of(own_folders.begin(), own_folders.end(),
                    [&](const std::string& folder) { return entry.starts_with(folder); });
    if (!own.count(entry) && !in_own_folder) foreign.push_back(entry);
  }
  return foreign;
}

// Removes the temporaries (`.NAME.tmp-PID`, left by WriteFileAtomically) that processes on this
// machine left anywhere under the store `dir` and that are no longer running. `writer_host` is
// the host the store's marker names ("" when it names none).
void RemoveStaleTemporaries(const fs::path& dir, const std::string& writer_host) {
  if (!writer_host.empty() && writer_host != HostName()) return;
  std::error_code error;
  std::vector<fs::path> stale;
  fs::recursive_directory_iterator it(dir, fs::directory_options::none, error), end;
  for (; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    const long pid = StagingPid(name, "tmp");
    if (pid > 0 && pid != getpid() && !ProcessIsRunning(pid) &&
        fs::is_regular_file(it->symlink_status(error))) {
      stale.push_back(it->path());
    }
  }
  for (const fs::path& path : stale) fs::remove(path, error);
}

Destination Inspect(const fs::path& dir) {
  Destination destination;
  std::error_code error;
  const fs::file_status status = fs::symlink_status(dir, error);
  if (!fs::exists(status)) return destination;
  destination.exists = true;
  if (!fs::is_directory(status)) {
    throw InputError(dir.string(), "--out", "is a file, not a folder: refusing to replace it");
  }
  destination.marker = ReadOutputMarker(dir);
  destination.foreign = ForeignEntries(dir, destination.marker ? &*destination.marker : nullptr);
  return destination;
}

// Throws InputError when `destination` may not be written by `policy`'s command.
void CheckDestination(const fs::path& dir, const Destination& destination,
                      const OutputPolicy& policy) {
  if (!destination.exists) return;
  if (destination.marker && destination.marker->complete &&
      IsStagedCommand(destination.marker->command) != IsStagedCommand(policy.command)) {
    throw InputError(dir.string(), "--out",
                     "holds the output of 'skiskill " + destination.marker->command +
                         "'; 'skiskill " + policy.command +
                         "' will not replace it: choose another folder, or remove it yourself");
  }
  if (destination.foreign.empty() || policy.force) return;
  const std::string what =
      destination.marker
          ? "holds files that skiskill did not write (" + FirstFew(destination.foreign) + ")"
          : "is not empty and is not a skiskill output folder (no " +
                std::string(kOutputMarkerName) + "; it holds " + FirstFew(destination.foreign) +
                ")";
  throw InputError(dir.string(), "--out",
                   what +
                       ": choose another folder, or give --force to write skiskill's files "
                       "into it and keep everything else");
}

// Renames `from` onto `to` atomically exchanging the two; false when the file system cannot.
bool ExchangeAtomically(const fs::path& from, const fs::path& to) {
  return renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0;
}

OutputMarker NewMarker(const std::string& command, bool complete) {
  OutputMarker marker;
  marker.command = command;
  marker.version = SkiskillVersion();
  marker.complete = complete;
  marker.pid = getpid();
  marker.started = ProcessStartTime(getpid());
  marker.host = HostName();
  return marker;
}

}  // namespace

const char* SkiskillVersion() { return SKISKILL_VERSION; }

namespace {

// The NT_GNU_BUILD_ID note of the loaded object whose PT_LOAD segments hold `address`.
struct BuildIdSearch {
  std::uintptr_t address = 0;
  std::string id;
};

int FindBuildId(dl_phdr_info* info, size_t, void* data) {
  auto* search = static_cast<BuildIdSearch*>(data);
  bool holds = false;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& segment = info->dlpi_phdr[i];
    const std::uintptr_t start = info->dlpi_addr + segment.p_vaddr;
    if (segment.p_type == PT_LOAD && search->address >= start &&
        search->address < start + segment.p_memsz) {
      holds = true;
    }
  }
  if (!holds) return 0;  // go on to the next object
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& segment = info->dlpi_phdr[i];
    if (segment.p_type != PT_NOTE) continue;
    const char* note = reinterpret_cast<const char*>(info->dlpi_addr + segment.p_vaddr);
    const char* end = note + segment.p_memsz;
    while (note + sizeof(ElfW(Nhdr)) <= end) {
      ElfW(Nhdr) header;
      std::memcpy(&header, note, sizeof header);
      const char* name = note + sizeof header;
      const char* description = name + ((header.n_namesz + 3) & ~3u);
      if (description + header.n_descsz > end) break;
      if (header.n_type == NT_GNU_BUILD_ID && header.n_namesz == 4 &&
          std::memcmp(name, "GNU", 4) == 0) {
        static const char kHex[] = "0123456789abcdef";
        for (unsigned k = 0; k < header.n_descsz; ++k) {
          const auto byte = static_cast<unsigned char>(description[k]);
          search->id += kHex[byte >> 4];
          search->id += kHex[byte & 15];
        }
        return 1;
      }
      note = description + ((header.n_descsz + 3) & ~3u);
    }
  }
  return 1;  // the object holding the code, without a build ID
}

}  // namespace

const std::string& SkiskillBuildId() {
  static const std::string id = [] {
    BuildIdSearch search;
    search.address = reinterpret_cast<std::uintptr_t>(&FindBuildId);
    dl_iterate_phdr(FindBuildId, &search);
    return search.id;
  }();
  return id;
}

void CheckOutputPath(const fs::path& out, const std::vector<fs::path>& inputs) {
  if (out.empty()) throw InputError("", "--out", "an output folder is required");
  const fs::path target = Resolved(out);
  const std::string name = out.string();
  std::error_code error;
  if (fs::exists(target, error) && !fs::is_directory(target, error)) {
    throw InputError(name, "--out", "is a file, not a folder: refusing to replace it");
  }
  if (target == target.root_path()) {
    throw InputError(name, "--out", "is the root folder: refusing to write there");
  }
  const fs::path cwd = Resolved(fs::current_path(error));
  if (!error && IsWithin(cwd, target)) {
    throw InputError(name, "--out",
                     "is the current folder or one of its parents: refusing to replace it (give "
                     "a new folder, for example --out out)");
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    if (Resolved(home) == target) {
      throw InputError(name, "--out", "is the home folder: refusing to replace it");
    }
  }
  for (const fs::path& input : inputs) {
    if (input.empty()) continue;
    const fs::path resolved = Resolved(input);
    if (IsWithin(resolved, target)) {
      throw InputError(name, "--out",
                       "contains the input " + Quoted(input) + ": refusing to replace it");
    }
    if (IsWithin(target, resolved)) {
      throw InputError(name, "--out",
                       "lies inside the input " + Quoted(input) + ": write the output elsewhere");
    }
  }
}

std::optional<OutputMarker> ReadOutputMarker(const fs::path& dir) {
  const fs::path path = dir / kOutputMarkerName;
  std::error_code error;
  if (!fs::exists(fs::symlink_status(path, error))) return std::nullopt;
  if (!fs::is_regular_file(fs::symlink_status(path, error))) {
    throw InputError(path.string(), "", "is not a regular file");
  }
  OutputMarker marker;
  try {
    const nlohmann::json json = nlohmann::json::parse(ReadFileOrThrow(path));
    marker.command = json.at("command").get<std::string>();
    marker.version = json.at("version").get<std::string>();
    marker.complete = json.at("complete").get<bool>();
    marker.pid = json.value("pid", 0L);
    marker.started = json.value("started", 0ULL);
    marker.host = json.value("host", std::string());
    marker.files = json.at("files").get<std::vector<std::string>>();
    marker.writing = json.value("writing", std::vector<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "",
                     std::string("is not a skiskill output marker (") + e.what() +
                         "): remove it only if you know the folder is not in use");
  }
  std::vector<std::string> paths = marker.files;
  paths.insert(paths.end(), marker.writing.begin(), marker.writing.end());
  for (const std::string& file : paths) {
    const fs::path relative(file);
    bool escapes = relative.is_absolute() || file.empty();
    for (const fs::path& part : relative) escapes = escapes || part == "..";
    if (escapes) {
      throw InputError(path.string(), "field files",
                       "lists '" + file + "', which is not a path inside the folder");
    }
  }
  return marker;
}

void WriteOutputMarker(const fs::path& dir, const OutputMarker& marker) {
  nlohmann::ordered_json json;
  json["written_by"] = "skiskill";
  json["command"] = marker.command;
  json["version"] = marker.version;
  json["complete"] = marker.complete;
  if (!marker.complete || !marker.writing.empty()) {
    json["pid"] = marker.pid;
    if (marker.started != 0) json["started"] = marker.started;
    json["host"] = marker.host;
  }
  json["files"] = marker.files;
  if (!marker.writing.empty()) json["writing"] = marker.writing;
  WriteFileAtomically(dir / kOutputMarkerName, json.dump(1) + "\n");
}

std::vector<std::string> ListOutputFiles(const fs::path& dir) {
  std::vector<std::string> files;
  std::error_code error;
  fs::recursive_directory_iterator it(dir, fs::directory_options::none, error), end;
  if (error) throw RunError("cannot list " + dir.string() + ": " + error.message());
  for (; it != end; it.increment(error)) {
    if (error) break;
    const fs::path relative = it->path().lexically_relative(dir);
    const std::string name = relative.generic_string();
    if (name == kOutputMarkerName) continue;
    const fs::file_status status = it->symlink_status(error);
    if (error) break;
    if (fs::is_directory(status)) {
      files.push_back(name + "/");
    } else {
      files.push_back(name);
    }
  }
  if (error) throw RunError("cannot list " + dir.string() + ": " + error.message());
  // A folder that holds anything is implied by its files: keep only empty folders.
  std::sort(files.begin(), files.end());
  std::vector<std::string> kept;
  for (size_t i = 0; i < files.size(); ++i) {
    const bool folder = files[i].back() == '/';
    const bool has_children = i + 1 < files.size() && files[i + 1].starts_with(files[i]);
    if (!(folder && has_children)) kept.push_back(files[i]);
  }
  return kept;
}

int CleanStaleStaging(const fs::path& parent) {
  std::error_code error;
  fs::directory_iterator it(parent.empty() ? fs::path(".") : parent, error), end;
  if (error) return 0;
  const std::string host = HostName();
  int cleaned = 0;
  std::vector<fs::path> candidates;
  for (; it != end; it.increment(error)) {
    if (error) break;
    candidates.push_back(it->path());
  }
  for (const fs::path& path : candidates) {
    const std::string name = path.filename().string();
    const bool partial = StagingPid(name, "partial") > 0;
    const bool old = !partial && StagingPid(name, "old") > 0;
    if (!partial && !old) continue;
    const long pid = StagingPid(name, partial ? "partial" : "old");
    if (pid == getpid() || !fs::is_directory(fs::symlink_status(path, error))) continue;
    std::optional<OutputMarker> marker;
    try {
      marker = ReadOutputMarker(path);
    } catch (const InputError&) {
      continue;  // not ours, or damaged: leave it
    }
    if (!marker) {
      // Made by a process killed before it wrote the marker, or killed after it removed the
      // marker (RemoveOutputFolder): then it holds at most that process's temporaries, and
      // nothing of anyone's. Anything else without a marker is not skiskill's: never touched.
      if (!ProcessIsRunning(pid) && HoldsOnlyTemporariesOf(path, pid)) {
        RemoveOutputFolder(path, error);
        if (!error) ++cleaned;
      }
      continue;
    }
    // A staging folder names its process and machine; an old output moved aside keeps its own
    // (complete) marker, and is judged by the PID in its name.
    if (!marker->complete && marker->host != host) continue;
    if (ProcessIsRunning(pid, marker->complete ? 0 : marker->started)) continue;
    const fs::path destination = path.parent_path() / StagedName(name, partial ? "partial" : "old");
    if (old && !fs::exists(fs::symlink_status(destination, error))) {
      fs::rename(path, destination, error);  // the old output, put back where it was
      if (!error) ++cleaned;
      continue;
    }
    RemoveOutputFolder(path, error);
    if (!error) ++cleaned;
  }
  return cleaned;
}

bool RemoveOutputFolder(const fs::path& dir, std::error_code& error) {
  error.clear();
  const fs::file_status status = fs::symlink_status(dir, error);
  if (!fs::exists(status)) {
    error.clear();
    return true;
  }
  if (error) return false;
  if (!fs::is_directory(status)) return fs::remove(dir, error), !error;
  std::vector<fs::path> entries;
  fs::directory_iterator it(dir, error), end;
  for (; !error && it != end; it.increment(error)) {
    if (it->path().filename() != kOutputMarkerName) entries.push_back(it->path());
  }
  if (error) return false;
  for (const fs::path& entry : entries) {
    fs::remove_all(entry, error);
    if (error) return false;
  }
  fs::remove(dir / kOutputMarkerName, error);
  if (!error) fs::remove(dir, error);
  return !error;
}

StagedDirectory::StagedDirectory(fs::path final_path, OutputPolicy policy)
    : policy_(std::move(policy)) {
  const std::string as_given = final_path.string();
  CheckOutputPath(final_path, policy_.inputs);
  final_path_ = Resolved(final_path);
  fs::path parent = final_path_.parent_path();
  std::error_code error;
  fs::create_directories(parent, error);
  if (error) throw RunError("cannot create " + parent.string() + ": " + error.message());
  CleanStaleStaging(parent);
  CheckDestination(final_path_, Inspect(final_path_), policy_);
  staging_path_ =
      parent / ("." + final_path_.filename().string() + ".partial-" + std::to_string(getpid()));
  RemoveOutputFolder(staging_path_, error);
  if (!fs::create_directory(staging_path_, error) || error) {
    throw RunError("cannot create the output folder " + staging_path_.string() +
                   (error ? ": " + error.message() : ""));
  }
  RegisterForInterruptCleanup(staging_path_);
  try {
    WriteOutputMarker(staging_path_, NewMarker(policy_.command, false));
  } catch (...) {
    UnregisterForInterruptCleanup(staging_path_);
    RemoveOutputFolder(staging_path_, error);
    throw;
  }
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::lock_guard<std::mutex> lock(InterruptCleanupMutex());
    std::error_code ignored;
    RemoveOutputFolder(staging_path_, ignored);
    UnregisterForInterruptCleanupLocked(staging_path_);
  }
}

void StagedDirectory::Commit() {
  OutputMarker marker = NewMarker(policy_.command, true);
  marker.files = ListOutputFiles(staging_path_);
  WriteOutputMarker(staging_path_, marker);
  // The destination is looked at again: it may have changed while the command ran.
  const Destination destination = Inspect(final_path_);
  CheckDestination(final_path_, destination, policy_);

  std::lock_guard<std::mutex> lock(InterruptCleanupMutex());
  std::error_code error;
  if (!destination.exists) {
    fs::rename(staging_path_, final_path_, error);
    if (error) {
      throw RunError("cannot move the output into " + final_path_.string() + ": " +
                     error.message());
    }
  } else if (destination.foreign.empty()) {
    // Skiskill's own output (or an empty folder): swapped whole, in one step.
    if (ExchangeAtomically(staging_path_, final_path_)) {
      RemoveOutputFolder(staging_path_, error);  // now the old output
    } else {
      // No RENAME_EXCHANGE on this file system: the old output is moved aside first, and put back
      // by the next command here (CleanStaleStaging) if this one dies between the two renames.
      const fs::path aside = final_path_.parent_path() / ("." + final_path_.filename().string() +
                                                          ".old-" + std::to_string(getpid()));
      fs::rename(final_path_, aside, error);
      if (error) {
        throw RunError("cannot move the old output " + final_path_.string() +
                       " aside: " + error.message());
      }
      fs::rename(staging_path_, final_path_, error);
      if (error) {
        std::error_code ignored;
        fs::rename(aside, final_path_, ignored);
        throw RunError("cannot move the output into " + final_path_.string() + ": " +
                       error.message());
      }
      RemoveOutputFolder(aside, error);
    }
  } else {
    // --force into a folder that holds other files: skiskill's files are moved in one by one,
    // replacing only same-named files; the files of an earlier skiskill output that this one does
    // not write again are removed; everything else is kept. Never through a link: the files
    // behind it are not in the folder given.
    std::vector<std::string> touched = marker.files;
    if (destination.marker)
      touched.insert(touched.end(), destination.marker->files.begin(),
                     destination.marker->files.end());
    for (const std::string& file : touched) {
      const fs::path link = LinkOnTheWay(final_path_, file);
      if (!link.empty()) {
        throw InputError(final_path_.string(), "--out",
                         "holds a symbolic link, " + link.string() +
                             ", where skiskill would write: --force never writes through links "
                             "(what they point to is outside the folder); remove it or choose "
                             "another folder");
      }
    }
    for (const std::string& file : marker.files) {
      const fs::path target = final_path_ / file;
      if (file.back() == '/') {
        fs::create_directories(target, error);
      } else {
        fs::create_directories(target.parent_path(), error);
        if (!error && fs::is_directory(fs::symlink_status(target)))
          throw RunError("cannot write " + target.string() + ": a folder is in the way");
        if (!error) fs::rename(staging_path_ / file, target, error);
      }
      if (error) throw RunError("cannot write " + target.string() + ": " + error.message());
    }
    if (destination.marker) {
      const std::set<std::string> now(marker.files.begin(), marker.files.end());
      for (const std::string& file : destination.marker->files) {
        if (!now.count(file)) fs::remove(final_path_ / file, error);
      }
    }
    WriteOutputMarker(final_path_, marker);
    RemoveOutputFolder(staging_path_, error);
  }
  UnregisterForInterruptCleanupLocked(staging_path_);
  committed_ = true;
}

OutputStore::OutputStore(fs::path path, OutputPolicy policy) : policy_(std::move(policy)) {
  CheckOutputPath(path, policy_.inputs);
  path_ = Resolved(path);
  std::error_code error;
  fs::create_directories(path_.parent_path(), error);
  if (error)
    throw RunError("cannot create " + path_.parent_path().string() + ": " + error.message());
  CleanStaleStaging(path_.parent_path());
  if (fs::is_directory(fs::symlink_status(path_, error))) {
    // What a killed run of this command left in its own store.
    const std::optional<OutputMarker> marker = ReadOutputMarker(path_);
    if (marker && marker->command == policy_.command) RemoveStaleTemporaries(path_, marker->host);
  }
  const Destination destination = Inspect(path_);
  CheckDestination(path_, destination, policy_);
  if (destination.marker && destination.marker->command != policy_.command) {
    throw InputError(path.string(), "--out",
                     "holds the output of 'skiskill " + destination.marker->command +
                         "', not of 'skiskill " + policy_.command + "': choose another folder");
  }
  foreign_ = destination.foreign;
  if (!destination.exists) {
    // Created whole, with its marker, so that a half-made folder is never taken for a store.
    StagedDirectory staged(path_, policy_);
    staged.Commit();
  } else {
    UpdateMarker();
  }
}

void OutputStore::BeginWriting(std::vector<std::string> paths) {
  writing_ = std::move(paths);
  WriteMarker();
}

void OutputStore::UpdateMarker() {
  writing_.clear();
  WriteMarker();
}

void OutputStore::WriteMarker() {
  OutputMarker marker = NewMarker(policy_.command, true);
  const std::set<std::string> foreign(foreign_.begin(), foreign_.end());
  for (const std::string& file : ListOutputFiles(path_)) {
    if (!foreign.count(file) && file.find("/.") == std::string::npos && file[0] != '.')
      marker.files.push_back(file);
  }
  marker.writing = writing_;
  WriteOutputMarker(path_, marker);
}

}  // namespace skiskill
