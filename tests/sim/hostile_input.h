// What the hostile-input suites of `vwc` share (issues 13 and 24): writing a file of given bytes,
// the check every refused input must pass, and a fixture with a temporary folder per test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/sim/vwc_process.h"

namespace vwc::sim {

// `bytes` written to `file`, as they are; returns `file`.
inline std::filesystem::path WriteFile(const std::filesystem::path& file,
                                       const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
  return file;
}

// The checks every bad input must pass: exit 1, exactly this one line, and no output (`out`,
// when given, does not exist).
inline void ExpectRefused(const Result& r, const std::string& expected,
                          const std::filesystem::path& out = {}) {
  EXPECT_EQ(r.status, 1) << r.output;  // DESIGN.md: 1 bad input
  EXPECT_EQ(r.output, "vwc: " + expected + "\n");
  if (!out.empty()) {
    EXPECT_FALSE(std::filesystem::exists(out)) << out;
  }
}

// A folder `dir`/frames written by `vwc render` (`frames` frames of empty_room), its frames.json
// edited by `edit`.
inline std::filesystem::path EditedFrames(const std::filesystem::path& dir,
                                          const std::function<void(nlohmann::json&)>& edit,
                                          int frames = 2) {
  const std::filesystem::path out = dir / "frames";
  EXPECT_EQ(
      RunVwc("render empty_room --frames " + std::to_string(frames) + " --out " + out.string())
          .status,
      0);
  nlohmann::json j = nlohmann::json::parse(ReadAll(out / "frames.json"));
  edit(j);
  WriteFile(out / "frames.json", j.dump());
  return out;
}

// A fixture with a fresh temporary folder `dir_` per test, removed after it.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace vwc::sim
