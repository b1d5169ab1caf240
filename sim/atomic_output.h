// Output that appears whole or not at all (DESIGN.md: no half-written output): everything is
// written into a staging path beside the target and renamed into place on success.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace vwc::sim {

// A folder filled in a staging folder `<dir>.partial-<pid>`; Commit() puts it in place of `dir`
// (replacing an earlier output), destruction without Commit() removes the staging folder.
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
// (and leaves no temporary behind).
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);
// The same with the bytes streamed by `write` (a large file need not be built in memory first).
void WriteFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& write);

}  // namespace vwc::sim
