// The dependency rule of DESIGN.md as a test: every #include line of a folder checked against a
// pattern of what that folder must not include.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace vwc::tests {

// Expects no line of any file below VWC_SOURCE_DIR/folder to match `forbidden`; returns the
// number of files read, so that a test can check the scan saw the folder at all.
inline int ExpectNoForbiddenIncludes(const std::string& folder, const std::regex& forbidden) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(VWC_SOURCE_DIR) + "/" + folder)) {
    if (!entry.is_regular_file()) continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
      EXPECT_FALSE(std::regex_search(line, forbidden)) << entry.path() << ":" << n << ": " << line;
  }
  return files;
}

}  // namespace vwc::tests
