// Output that appears whole or not at all (DESIGN.md: no half-written output): everything is
// written into a staging path beside the target and renamed into place on success.
#pragma once

#include <filesystem>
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

// Writes a file directly: for files inside a StagedDir, which appears whole on Commit().
// Throws std::runtime_error naming the file.
void WriteFile(const std::filesystem::path& path, std::string_view bytes);

// Writes a file through a temporary name and a rename. Throws std::runtime_error naming the file
// (and leaves no temporary behind); InputError when `path` exists and is not a regular file.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);
// The same with the bytes streamed by `write` (a large file need not be built in memory first).
void WriteFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& write);

}  // namespace vwc::sim
