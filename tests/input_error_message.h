// The message of a scenes::InputError, for the tests of bad input.
#pragma once

#include <string>

#include "scenes/input_checks.h"

namespace vwc {

// The message of the InputError `f` throws, or "" when it throws none.
template <typename F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const scenes::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace vwc
