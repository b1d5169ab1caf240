// Output that appears whole or not at all (DESIGN.md: no half-written output): everything is
// written into a staging path beside the target and renamed into place on success.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string_view>

namespace vwc::sim {

// The file that marks a folder as vwc's output: only such a folder (or an empty one) is replaced.
inline constexpr const char* kOutputMarker = ".vwc-output";

// Throws InputError unless `dir` may become an output folder: absent, empty, or marked as one
// vwc wrote. A file, a device node or a folder of someone else's is never replaced.
void CheckReplaceableDir(const std::filesystem::path& dir);

// A folder filled in a staging folder `<dir>.partial-<pid>`; Commit() puts it in place of `dir`
// (replacing an earlier output of vwc's, atomically: concurrent writers each leave a whole
// output, the last one wins), destruction without Commit() removes the staging folder. The
// staging folders of processes that died are removed on the way.
class StagedDir {
 public:
  explicit StagedDir(std::filesystem::path final_dir);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  const std::filesystem::path& Path() const { return staging_; }
  void Commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Throws InputError unless `path` may become a file vwc writes: a file name (not empty, not a
// folder's "dir/"), absent or a regular file (never a folder, a device node or a symbolic link).
// Commands check every output this way before any work.
void CheckReplaceableFile(const std::filesystem::path& path);

// A file written under the temporary name `<path>.tmp-<pid>` beside it, opened at construction
// (an output that cannot be written fails before the work that fills it); Commit() renames it into
// place, destruction without Commit() removes it. The temporaries `<path>.tmp-<pid>` of processes
// that died (killed in the middle of a write) are removed on the way. Throws InputError when
// CheckReplaceableFile refuses `path`, std::runtime_error naming the file when it cannot be
// written.
class StagedFile {
 public:
  explicit StagedFile(std::filesystem::path path);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  std::ostream& Stream() { return out_; }
  void Write(std::string_view bytes);
  // Closes the temporary (a failed write throws) and renames it into place.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes a file directly: for files inside a StagedDir, which appears whole on Commit().
// Throws std::runtime_error naming the file.
void WriteFile(const std::filesystem::path& path, std::string_view bytes);

// Writes a file through a temporary name and a rename (a StagedFile). Throws std::runtime_error
// naming the file (and leaves no temporary behind); InputError when `path` exists and is not a
// regular file.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);
// The same with the bytes streamed by `write` (a large file need not be built in memory first).
void WriteFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& write);

}  // namespace vwc::sim
