#include "sim/atomic_output.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <string>

namespace vwc::sim {

namespace fs = std::filesystem;

namespace {

fs::path WithSuffix(const fs::path& p, const std::string& tag) {
  fs::path clean = p;
  if (!clean.has_filename()) clean = clean.parent_path();  // "out/" -> "out"
  return clean.parent_path() /
         (clean.filename().string() + "." + tag + "-" + std::to_string(::getpid()));
}

}  // namespace

StagedDir::StagedDir(fs::path final_dir)
    : final_(final_dir.has_filename() ? final_dir : final_dir.parent_path()),
      staging_(WithSuffix(final_dir, "partial")) {
  std::error_code ec;
  if (!final_.parent_path().empty()) fs::create_directories(final_.parent_path(), ec);
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec) || ec)
    throw std::runtime_error(final_.string() + ": cannot create output folder: " + ec.message());
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDir::Commit() {
  std::error_code ec;
  // move an earlier output aside, put the new one in place, then drop the old one
  const fs::path old = WithSuffix(final_, "old");
  const bool had_old = fs::exists(final_);
  if (had_old) fs::rename(final_, old, ec);
  if (ec) throw std::runtime_error(final_.string() + ": cannot replace: " + ec.message());
  fs::rename(staging_, final_, ec);
  if (ec) throw std::runtime_error(final_.string() + ": cannot write: " + ec.message());
  committed_ = true;
  if (had_old) fs::remove_all(old, ec);
}

void WriteFile(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

void WriteFileAtomic(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  const fs::path tmp = WithSuffix(path, "tmp");
  std::error_code ec;
  try {
    // the whole file under the temporary name
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
    write(out);
    out.close();
    if (!out) throw std::runtime_error(path.string() + ": write failed");
    // then in place
    fs::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path.string() + ": cannot write: " + ec.message());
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
