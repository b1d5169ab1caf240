#include "sim/atomic_output.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "scenes/input_checks.h"

namespace vwc::sim {

namespace fs = std::filesystem;

namespace {

fs::path Clean(const fs::path& p) { return p.has_filename() ? p : p.parent_path(); }

fs::path WithSuffix(const fs::path& p, const std::string& tag, pid_t pid = ::getpid()) {
  const fs::path clean = Clean(p);  // "out/" -> "out"
  return clean.parent_path() / (clean.filename().string() + "." + tag + "-" + std::to_string(pid));
}

std::string Name(const fs::path& p) { return scenes::Printable(p.string(), 256); }

bool IsMarked(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / kOutputMarker, ec);
}

// Removes `<dir>.partial-PID` and `<dir>.old-PID` folders (ours: marked) of processes that ended.
void RemoveLeftovers(const fs::path& dir) {
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  const std::string stem = dir.filename().string() + ".";
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(stem, 0) != 0) continue;
    const std::string tail = name.substr(stem.size());
    for (const char* tag : {"partial-", "old-"}) {
      if (tail.rfind(tag, 0) != 0) continue;
      const std::string digits = tail.substr(std::strlen(tag));
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      const auto pid = static_cast<pid_t>(std::stol(digits));
      // a live process (or one of another user's) keeps its folder
      if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
      std::error_code rm;
      if (e.is_directory(rm) && IsMarked(e.path())) fs::remove_all(e.path(), rm);
    }
  }
}

}  // namespace

void CheckReplaceableDir(const fs::path& dir_in) {
  const fs::path dir = Clean(dir_in);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw scenes::InputError(Name(dir) + ": exists and is not a folder; refusing to replace it");
  if (!IsMarked(dir) && !fs::is_empty(dir, ec))
    throw scenes::InputError(Name(dir) + ": a folder vwc did not write (no " + kOutputMarker +
                             "); refusing to replace it");
}

StagedDir::StagedDir(fs::path final_dir)
    : final_(Clean(final_dir)), staging_(WithSuffix(final_dir, "partial")) {
  CheckReplaceableDir(final_);
  std::error_code ec;
  if (!final_.parent_path().empty()) fs::create_directories(final_.parent_path(), ec);
  RemoveLeftovers(final_);
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec) || ec)
    throw std::runtime_error(Name(final_) + ": cannot create output folder: " + ec.message());
  WriteFile(staging_ / kOutputMarker, "written by vwc: vwc replaces this folder whole\n");
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDir::Commit() {
  // in place at once if there was nothing; else swapped with the earlier output in one step
  // (renameat2 RENAME_EXCHANGE), which then goes: no moment without an output, no .old left
  CheckReplaceableDir(final_);
  if (::rename(staging_.c_str(), final_.c_str()) != 0) {
    if (errno != EEXIST && errno != ENOTEMPTY && errno != EISDIR)
      throw std::runtime_error(Name(final_) + ": cannot write: " + std::strerror(errno));
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0)
      throw std::runtime_error(Name(final_) + ": cannot replace: " + std::strerror(errno));
    std::error_code ec;
    fs::remove_all(staging_, ec);  // the earlier output, now under the staging name
  }
  committed_ = true;
}

void WriteFile(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(Name(path) + ": write failed");
}

void WriteFileAtomic(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  // a regular file or nothing: a device node or a folder is never replaced
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw scenes::InputError(Name(path) +
                             ": exists and is not a regular file; refusing to replace it");
  const fs::path tmp = WithSuffix(path, "tmp");
  try {
    // the whole file under the temporary name
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(Name(path) + ": cannot open for writing");
    write(out);
    out.close();
    if (!out) throw std::runtime_error(Name(path) + ": write failed");
    // then in place
    fs::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(Name(path) + ": cannot write: " + ec.message());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void WriteFileAtomic(const fs::path& path, std::string_view bytes) {
  WriteFileAtomic(path, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace vwc::sim
