#include "sim/io/atomic_output.h"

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
#include <vector>

#include "core/input/input_checks.h"

namespace vwc::sim {

namespace fs = std::filesystem;

namespace {

fs::path Clean(const fs::path& p) { return p.has_filename() ? p : p.parent_path(); }

fs::path WithSuffix(const fs::path& p, const std::string& tag, pid_t pid = ::getpid()) {
  const fs::path clean = Clean(p);  // "out/" -> "out"
  return clean.parent_path() / (clean.filename().string() + "." + tag + "-" + std::to_string(pid));
}

std::string Name(const fs::path& p) { return input::Printable(p.string(), 256); }

bool IsMarked(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / kOutputMarker, ec);
}

// Whether a process of this pid has ended (a live one, or one of another user's, keeps its files).
bool Ended(const std::string& digits) {
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return false;
  const auto pid = static_cast<pid_t>(std::stol(digits));
  return pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH;
}

// The entries `<target>.<tag>PID` beside `target` of processes that ended.
std::vector<fs::directory_entry> Leftovers(const fs::path& target,
                                           std::initializer_list<const char*> tags) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string stem = target.filename().string() + ".";
  std::vector<fs::directory_entry> found;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(stem, 0) != 0) continue;
    const std::string tail = name.substr(stem.size());
    for (const char* tag : tags)
      if (tail.rfind(tag, 0) == 0 && Ended(tail.substr(std::strlen(tag)))) found.push_back(e);
  }
  return found;
}

// Removes `<dir>.partial-PID` and `<dir>.old-PID` folders (ours: marked) of processes that ended.
void RemoveLeftovers(const fs::path& dir) {
  for (const fs::directory_entry& e : Leftovers(dir, {"partial-", "old-"})) {
    std::error_code rm;
    if (e.is_directory(rm) && IsMarked(e.path())) fs::remove_all(e.path(), rm);
  }
}

// Removes the `<file>.tmp-PID` files of processes that ended (killed while writing `file`).
void RemoveStaleTemporaries(const fs::path& file) {
  for (const fs::directory_entry& e : Leftovers(file, {"tmp-"})) {
    std::error_code rm;
    if (e.is_regular_file(rm) && !e.is_symlink(rm)) fs::remove(e.path(), rm);
  }
}

}  // namespace

void CheckReplaceableDir(const fs::path& dir_in) {
  const fs::path dir = Clean(dir_in);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw input::InputError(Name(dir) + ": exists and is not a folder; refusing to replace it");
  if (!IsMarked(dir) && !fs::is_empty(dir, ec))
    throw input::InputError(Name(dir) + ": a folder vwc did not write (no " + kOutputMarker +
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

void CheckReplaceableFile(const fs::path& path) {
  // a file's name: not "", not "dir/", ".", ".."
  const std::string name = path.filename().string();
  if (path.empty()) throw input::InputError("'': not a file name");
  if (name.empty() || name == "." || name == "..")
    throw input::InputError(Name(path) + ": not a file name");
  // a regular file or nothing: a device node or a folder is never replaced
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw input::InputError(Name(path) +
                            ": exists and is not a regular file; refusing to replace it");
}

StagedFile::StagedFile(fs::path path) : path_(std::move(path)), tmp_(WithSuffix(path_, "tmp")) {
  CheckReplaceableFile(path_);
  RemoveStaleTemporaries(path_);
  // the whole file under the temporary name
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(Name(path_) + ": cannot open for writing");
}

StagedFile::~StagedFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_, ec);
}

void StagedFile::Write(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void StagedFile::Commit() {
  out_.close();
  if (!out_) throw std::runtime_error(Name(path_) + ": write failed");
  // then in place, unless something else took the name meanwhile
  CheckReplaceableFile(path_);
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error(Name(path_) + ": cannot write: " + ec.message());
  committed_ = true;
}

void WriteFileAtomic(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  StagedFile file(path);
  write(file.Stream());
  file.Commit();
}

void WriteFileAtomic(const fs::path& path, std::string_view bytes) {
  WriteFileAtomic(path, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace vwc::sim
