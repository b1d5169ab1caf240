// The message of a input::InputError, and where a text stands in a file, for the tests of bad
// input.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/input/input_checks.h"

namespace vwc {

// The message of the InputError `f` throws, or "" when it throws none.
template <typename F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const input::InputError& e) {
    return e.what();
  }
  return "";
}

// "LINE:COL" (1-based) of the byte `skip` after where `marker` starts in `text`, counted here (an
// oracle apart from the reader's own locator); `marker` must stand there once.
inline std::string PositionOf(const std::string& text, const std::string& marker,
                              std::size_t skip = 0) {
  const std::size_t offset = text.find(marker) + skip;
  EXPECT_NE(text.find(marker), std::string::npos) << marker;
  EXPECT_EQ(text.rfind(marker) + skip, offset) << marker << " is not unique";
  const std::size_t line_start = text.rfind('\n', offset) + 1;  // npos + 1 = 0 on line 1
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n');
  return std::to_string(line) + ":" + std::to_string(offset - line_start + 1);
}

}  // namespace vwc
